#include "engine/perception/tag_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/options_check.h"

namespace heed {

bool TagDetectorOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(quad_decimate >= 1.0)) return *error = "quad_decimate must be >= 1", false;
  if (!(quad_sigma > -10 && quad_sigma < 10)) return *error = "quad_sigma must be in (-10, 10)", false;
  if (!(decode_sharpening >= 0 && decode_sharpening <= 10))
    return *error = "decode_sharpening must be in [0, 10]", false;
  if (nthreads < 1) return *error = "nthreads must be >= 1", false;
  if (!(min_decision_margin >= 0)) return *error = "min_decision_margin must be >= 0", false;
  if (max_hamming < 0 || max_hamming > 3) return *error = "max_hamming must be in 0..3", false;
  return true;
}

TagDetector::TagDetector(TagDetectorOptions options) : options_(options) {
  CheckOptionsOrThrow(options_, "TagDetectorOptions");
  family_ = tag36h11_create();
  detector_ = apriltag_detector_create();
  if (!family_ || !detector_) {
    if (detector_) apriltag_detector_destroy(detector_);
    if (family_) tag36h11_destroy(family_);
    throw std::runtime_error("TagDetector: the AprilTag library could not allocate a detector");
  }
  apriltag_detector_add_family_bits(detector_, family_, options_.max_hamming);
  detector_->quad_decimate = static_cast<float>(options_.quad_decimate);
  detector_->quad_sigma = static_cast<float>(options_.quad_sigma);
  detector_->nthreads = options_.nthreads;
  detector_->refine_edges = options_.refine_edges;
  detector_->decode_sharpening = options_.decode_sharpening;
}

TagDetector::~TagDetector() {
  apriltag_detector_destroy(detector_);
  tag36h11_destroy(family_);
}

void TagDetector::ToGray(const cv::Mat& image) {
  if (image.type() == CV_8UC1) {
    // The library blurs or sharpens the image in place (apriltag.c, with no
    // decimation): it must not be the caller's frame.
    if (options_.quad_sigma != 0) {
      image.copyTo(gray_);
    } else {
      gray_ = image;
    }
  } else if (image.type() == CV_8UC3) {
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
  } else if (image.type() == CV_8UC4) {
    cv::cvtColor(image, gray_, cv::COLOR_BGRA2GRAY);
  } else {
    throw std::invalid_argument("TagDetector::Detect: image must be 8-bit gray, BGR or BGRA");
  }
  if (!gray_.isContinuous()) gray_ = gray_.clone();
}

void TagDetector::DetectIn(const cv::Rect& region, std::vector<TagDetection>* out) {
  // A window is the parent image's rows from its corner, with the parent's
  // stride: the library reads it in place, no copy.
  uint8_t* origin = gray_.data + region.y * gray_.step + region.x;
  image_u8_t im{region.width, region.height, static_cast<int32_t>(gray_.step), origin};
  zarray_t* detections = apriltag_detector_detect(detector_, &im);
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    if (det->decision_margin < options_.min_decision_margin) continue;
    TagDetection d;
    d.id = det->id;
    // The AprilTag library puts pixel centres at (0.5, 0.5) (apriltag #121);
    // OpenCV, the calibration and the renderer put them at integers.
    constexpr double kApriltagPixelCentre = 0.5;
    const Eigen::Vector2d offset(region.x - kApriltagPixelCentre, region.y - kApriltagPixelCentre);
    for (int k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(det->p[k][0], det->p[k][1]) + offset;
    d.center_px = Eigen::Vector2d(det->c[0], det->c[1]) + offset;
    d.decision_margin = det->decision_margin;
    d.hamming = det->hamming;
    out->push_back(d);
  }
  apriltag_detections_destroy(detections);
}

namespace {

// The library's threshold tile, in pixels of the decimated image
// (apriltag.c, threshold(): tilesz = 4).
constexpr int kTilePx = 4;

// Sorted by id; a tag id seen twice keeps the larger decision margin.
void SortAndDeduplicate(std::vector<TagDetection>* out) {
  std::sort(out->begin(), out->end(), [](const TagDetection& a, const TagDetection& b) {
    return a.id != b.id ? a.id < b.id : a.decision_margin > b.decision_margin;
  });
  out->erase(std::unique(out->begin(), out->end(),
                         [](const TagDetection& a, const TagDetection& b) { return a.id == b.id; }),
             out->end());
}

}  // namespace

std::vector<TagDetection> TagDetector::Detect(const cv::Mat& image) {
  return Detect(image, options_.quad_decimate);
}

std::vector<TagDetection> TagDetector::Detect(const cv::Mat& image, double quad_decimate) {
  if (!(quad_decimate >= 1.0)) {
    throw std::invalid_argument("TagDetector::Detect: quad_decimate must be >= 1");
  }
  std::vector<TagDetection> out;
  if (image.empty()) return out;
  ToGray(image);
  detector_->quad_decimate = static_cast<float>(quad_decimate);
  DetectIn(cv::Rect(0, 0, gray_.cols, gray_.rows), &out);
  detector_->quad_decimate = static_cast<float>(options_.quad_decimate);
  SortAndDeduplicate(&out);
  return out;
}

std::vector<TagDetection> TagDetector::DetectInRegions(const cv::Mat& image,
                                                       const std::vector<cv::Rect>& regions) {
  std::vector<TagDetection> out;
  if (image.empty()) return out;
  ToGray(image);
  const cv::Rect whole(0, 0, gray_.cols, gray_.rows);
  // The library thresholds the (decimated) image by the min and max of
  // 4x4-pixel tiles counted from the image's corner. A window whose corner
  // is not on that grid sees other tiles, so a different binary image: it
  // then finds quads the whole frame does not (measured: a half
  // covered block face read at hamming 2, 17 mm off) and misses some it
  // finds. Windows start and end on the whole frame's tile grid, so inside
  // them the thresholds are the whole frame's.
  const int grid = kTilePx * std::max(1, static_cast<int>(std::lround(detector_->quad_decimate)));
  std::vector<cv::Rect> windows;
  for (const cv::Rect& r : regions) {
    const cv::Rect clipped = r & whole;
    if (clipped.area() <= 0) continue;
    const int x0 = clipped.x / grid * grid, y0 = clipped.y / grid * grid;
    const int x1 = (clipped.br().x + grid - 1) / grid * grid, y1 = (clipped.br().y + grid - 1) / grid * grid;
    windows.push_back(cv::Rect(x0, y0, x1 - x0, y1 - y0) & whole);
  }
  // Merge overlapping windows until none overlap (a tag in the overlap
  // would otherwise be searched, and found, twice).
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < windows.size() && !merged; ++i) {
      for (size_t j = i + 1; j < windows.size(); ++j) {
        if ((windows[i] & windows[j]).area() > 0) {
          windows[i] |= windows[j];
          windows.erase(windows.begin() + static_cast<long>(j));
          merged = true;
          break;
        }
      }
    }
  }
  for (const cv::Rect& w : windows) DetectIn(w, &out);
  SortAndDeduplicate(&out);
  return out;
}

}  // namespace heed
