#pragma once

#include <string>

#include <Eigen/Core>
#include <QImage>
#include <QPointF>
#include <QRect>
#include <opencv2/core.hpp>

namespace heed::ui {

// The one place where OpenCV / Eigen values become Qt values and back
// (house style: conversions live in one ui file). Every QImage returned owns
// its pixels (a deep copy), so it outlives the cv::Mat it came from; a
// FrameResult snapshot may be dropped while a widget still paints the image.

// An 8-bit camera image (BGR with 3 channels, BGRA with 4, gray with 1) as a
// QImage. An empty or other-typed matrix gives a null QImage and, when
// `error` is given, says what it was.
QImage MatToQImage(const cv::Mat& image, std::string* error = nullptr);

// A motion-saliency map (CV_32F, values in [0, 1]; others are clamped) as a
// colour overlay: the colour follows the saliency (a perceptual colour map,
// dark purple to yellow) and so does the alpha, from 0 at no saliency to
// `opacity` (0..1) at full saliency, so a still scene leaves the camera
// image untouched. Premultiplied ARGB. A null QImage (and `error`) for an
// empty or non-float map.
QImage SaliencyToOverlay(const cv::Mat& saliency, double opacity, std::string* error = nullptr);

// The part of SaliencyToOverlay's overlay that shows anything: the same
// pixels over the bounding box of the map's non-zero values, two pixels
// wider on each side where the map allows (transparent, so the part drawn
// scaled blends at its edges as the whole overlay does), and in `*region`
// where that box lies in the map. Motion covers a small part of the view,
// so this is what a view draws. A still scene: a null QImage and an empty
// region; a bad map: the same, and `error` as SaliencyToOverlay says it.
QImage SaliencyOverlayPart(const cv::Mat& saliency, double opacity, QRect* region,
                           std::string* error = nullptr);

// A QImage as an 8-bit BGR cv::Mat (deep copy): for headless output and
// tests that read back what was painted. Empty for a null image.
cv::Mat QImageToBgrMat(const QImage& image);

inline QPointF ToQPointF(const Eigen::Vector2d& p) { return QPointF(p.x(), p.y()); }
inline QPointF ToQPointF(const cv::Point2f& p) { return QPointF(p.x, p.y); }

}  // namespace heed::ui
