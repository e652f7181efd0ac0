#include "ui/qt_convert.h"

#include <algorithm>
#include <array>

#include <opencv2/imgproc.hpp>

namespace heed::ui {

namespace {

std::string TypeName(const cv::Mat& m) {
  return "type " + cv::typeToString(m.type()) + ", " + std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

void SetError(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
}

// Viridis, BGR, for each 8-bit level: ordered in lightness, so a brighter
// overlay means more motion even where the camera image below is dark.
// OpenCV builds its colour map afresh at each applyColorMap call, so it is
// asked once.
const std::array<cv::Vec3b, 256>& Viridis() {
  static const std::array<cv::Vec3b, 256> table = [] {
    std::array<cv::Vec3b, 256> out{};
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<uchar>(0, i) = static_cast<uchar>(i);
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
    for (int i = 0; i < 256; ++i) out[i] = bgr.at<cv::Vec3b>(0, i);
    return out;
  }();
  return table;
}

// The overlay's premultiplied colour of each 8-bit saliency level at
// `opacity`: the alpha follows the level up to `opacity`.
std::array<QRgb, 256> OverlayTable(double opacity) {
  std::array<QRgb, 256> table{};
  const std::array<cv::Vec3b, 256>& viridis = Viridis();
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b& c = viridis[i];
    const int a = static_cast<int>(opacity * i + 0.5);
    table[i] = qRgba(c[2] * a / 255, c[1] * a / 255, c[0] * a / 255, a);
  }
  return table;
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
    case 3: {
#if Q_BYTE_ORDER == Q_LITTLE_ENDIAN
      // As 32-bit RGB, written straight into the QImage's pixels: OpenCV's
      // BGRA bytes are Qt's RGB32 on a little-endian machine. Qt scales
      // RGB32 on its fast paths; a BGR888 image it converts pixel by pixel
      // at every scaled draw, about four times slower (the camera views
      // draw each image scaled).
      QImage out(image.cols, image.rows, QImage::Format_RGB32);
      cv::Mat pixels(image.rows, image.cols, CV_8UC4, out.bits(), static_cast<size_t>(out.bytesPerLine()));
      cv::cvtColor(image, pixels, cv::COLOR_BGR2BGRA);
      return out;
#else
      return QImage(image.data, image.cols, image.rows, step, QImage::Format_BGR888).copy();
#endif
    }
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

namespace {

// The overlay of `level` (the map as 8-bit levels) within `part`.
QImage OverlayOfLevels(const cv::Mat& level, double opacity, const cv::Rect& part) {
  // Every pixel's colour and alpha depend on its level alone: one
  // premultiplied colour per level, then a table look-up per pixel.
  const std::array<QRgb, 256> table = OverlayTable(std::clamp(opacity, 0.0, 1.0));
  QImage out(part.width, part.height, QImage::Format_ARGB32_Premultiplied);
  for (int y = 0; y < part.height; ++y) {
    const uchar* l = level.ptr<uchar>(part.y + y) + part.x;
    auto* dst = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < part.width; ++x) dst[x] = table[l[x]];
  }
  return out;
}

bool CheckSaliency(const cv::Mat& saliency, const char* who, std::string* error) {
  if (saliency.empty()) {
    SetError(error, std::string(who) + ": empty saliency map");
    return false;
  }
  if (saliency.type() != CV_32FC1) {
    SetError(error, std::string(who) + ": needs a CV_32F one-channel map, got " + TypeName(saliency));
    return false;
  }
  return true;
}

}  // namespace

QImage SaliencyToOverlay(const cv::Mat& saliency, double opacity, std::string* error) {
  if (!CheckSaliency(saliency, "SaliencyToOverlay", error)) return QImage();
  cv::Mat level;
  saliency.convertTo(level, CV_8U, 255.0);  // saturates outside [0, 1]
  return OverlayOfLevels(level, opacity, cv::Rect(0, 0, level.cols, level.rows));
}

QImage SaliencyOverlayPart(const cv::Mat& saliency, double opacity, QRect* region, std::string* error) {
  if (region != nullptr) *region = QRect();
  if (!CheckSaliency(saliency, "SaliencyOverlayPart", error)) return QImage();
  cv::Mat level;
  saliency.convertTo(level, CV_8U, 255.0);
  cv::Rect part = cv::boundingRect(level);  // of the pixels with any saliency
  if (part.empty()) return QImage();
  // Two transparent pixels around it, where the map has them: a scaled
  // draw's filter then reads at the part's edge what it reads in the whole.
  part = cv::Rect(part.x - 2, part.y - 2, part.width + 4, part.height + 4) &
         cv::Rect(0, 0, level.cols, level.rows);
  if (region != nullptr) *region = QRect(part.x, part.y, part.width, part.height);
  return OverlayOfLevels(level, opacity, part);
}

cv::Mat QImageToBgrMat(const QImage& image) {
  if (image.isNull()) return cv::Mat();
  const QImage bgr = image.convertToFormat(QImage::Format_BGR888);
  cv::Mat view(bgr.height(), bgr.width(), CV_8UC3, const_cast<uchar*>(bgr.constBits()),
               static_cast<size_t>(bgr.bytesPerLine()));
  return view.clone();
}

}  // namespace heed::ui
