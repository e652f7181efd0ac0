#include "ui/qt_convert.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace heed::ui {

namespace {

std::string TypeName(const cv::Mat& m) {
  return "type " + cv::typeToString(m.type()) + ", " + std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

void SetError(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
}

}  // namespace

QImage MatToQImage(const cv::Mat& image, std::string* error) {
  if (image.empty()) {
    SetError(error, "MatToQImage: empty image");
    return QImage();
  }
  if (image.depth() != CV_8U) {
    SetError(error, "MatToQImage: needs an 8-bit image, got " + TypeName(image));
    return QImage();
  }
  // QImage's constructor over foreign memory does not copy; copy() does, so
  // the result keeps no pointer into the cv::Mat.
  const auto step = static_cast<qsizetype>(image.step);
  switch (image.channels()) {
    case 1:
      return QImage(image.data, image.cols, image.rows, step, QImage::Format_Grayscale8).copy();
    case 3:
      return QImage(image.data, image.cols, image.rows, step, QImage::Format_BGR888).copy();
    case 4: {
      // OpenCV's BGRA is Qt's ARGB32 on a little-endian machine only; a
      // conversion says what is meant on any byte order.
      cv::Mat rgba;
      cv::cvtColor(image, rgba, cv::COLOR_BGRA2RGBA);
      return QImage(rgba.data, rgba.cols, rgba.rows, static_cast<qsizetype>(rgba.step),
                    QImage::Format_RGBA8888)
          .copy();
    }
    default:
      SetError(error, "MatToQImage: needs 1, 3 or 4 channels, got " + TypeName(image));
      return QImage();
  }
}

QImage SaliencyToOverlay(const cv::Mat& saliency, double opacity, std::string* error) {
  if (saliency.empty()) {
    SetError(error, "SaliencyToOverlay: empty saliency map");
    return QImage();
  }
  if (saliency.type() != CV_32FC1) {
    SetError(error, "SaliencyToOverlay: needs a CV_32F one-channel map, got " + TypeName(saliency));
    return QImage();
  }
  opacity = std::clamp(opacity, 0.0, 1.0);
  cv::Mat level;
  saliency.convertTo(level, CV_8U, 255.0);  // saturates outside [0, 1]
  cv::Mat bgr;
  // Viridis: ordered in lightness, so a brighter overlay means more motion
  // even where the camera image below is dark.
  cv::applyColorMap(level, bgr, cv::COLORMAP_VIRIDIS);
  QImage out(saliency.cols, saliency.rows, QImage::Format_ARGB32_Premultiplied);
  for (int y = 0; y < saliency.rows; ++y) {
    const uchar* l = level.ptr<uchar>(y);
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    auto* dst = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < saliency.cols; ++x) {
      const int a = static_cast<int>(opacity * l[x] + 0.5);
      dst[x] = qRgba(c[x][2] * a / 255, c[x][1] * a / 255, c[x][0] * a / 255, a);
    }
  }
  return out;
}

cv::Mat QImageToBgrMat(const QImage& image) {
  if (image.isNull()) return cv::Mat();
  const QImage bgr = image.convertToFormat(QImage::Format_BGR888);
  cv::Mat view(bgr.height(), bgr.width(), CV_8UC3, const_cast<uchar*>(bgr.constBits()),
               static_cast<size_t>(bgr.bytesPerLine()));
  return view.clone();
}

}  // namespace heed::ui
