#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

struct apriltag_detector;
struct apriltag_family;

namespace heed {

struct TagDetectorOptions {
  // Quad detection runs on an image decimated by this factor (>= 1); corners
  // are then refined on the full image. 1 = full resolution. Default 1: the
  // block tags are 20-40 px wide at 640x480 and are lost at 2.
  double quad_decimate = 1.0;
  // Gaussian blur sigma in pixels applied before quad detection (0 = none,
  // negative = sharpen). Default 0.
  double quad_sigma = 0.0;
  // Worker threads inside the AprilTag library. Default 1: its own
  // multi-threading has open race reports (architecture.md, Threads);
  // Perception runs one detector per camera instead.
  int nthreads = 1;
  // Snap quad edges to the strongest gradient (improves corner accuracy).
  // Default true.
  bool refine_edges = true;
  // Detections whose decision margin (how far the decoded bits were from the
  // threshold, larger = surer) is below this are dropped. Default 20.
  double min_decision_margin = 20.0;
  // Bit errors corrected when decoding tag36h11 (0..3). More finds more
  // tags under blur and costs memory and false positives. Default 2.
  int max_hamming = 2;
  bool Check(std::string* error) const;
};

// One tag36h11 tag found in an image.
struct TagDetection {
  int id = -1;
  // Corners in pixels, in the library's order (counter-clockwise in the
  // image: bottom-left, bottom-right, top-right, top-left of the upright tag).
  std::array<Eigen::Vector2d, 4> corners_px;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  double decision_margin = 0;
  int hamming = 0;
};

// RAII wrapper of the AprilTag 3 detector with the tag36h11 family (paper,
// section II-B, with AprilTag in place of ARToolKitPlus). Not thread-safe:
// use one detector per thread.
class TagDetector {
 public:
  explicit TagDetector(TagDetectorOptions options = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Detections in an 8-bit gray or BGR image, sorted by id; a tag id seen
  // twice keeps the detection with the larger decision margin.
  std::vector<TagDetection> Detect(const cv::Mat& image);
  // The same with quad detection at another decimation than the options'
  // (>= 1): Perception's whole-frame passes once every block is tracked.
  std::vector<TagDetection> Detect(const cv::Mat& image, double quad_decimate);

  // The same, searching only inside `regions` (pixels; clipped to the image,
  // grown to the library's threshold tile grid of the whole image so a tag
  // inside is thresholded as in Detect(), overlapping ones merged first so
  // no area is searched twice), corners in whole-image pixels. Perception's windowed detection around the
  // blocks' predicted regions (issue 11): the cost follows the searched area.
  std::vector<TagDetection> DetectInRegions(const cv::Mat& image, const std::vector<cv::Rect>& regions);

  const TagDetectorOptions& options() const { return options_; }

 private:
  TagDetectorOptions options_;
  apriltag_detector* detector_ = nullptr;
  apriltag_family* family_ = nullptr;
  void ToGray(const cv::Mat& image);
  // Appends the detections in gray_(region) to *out.
  void DetectIn(const cv::Rect& region, std::vector<TagDetection>* out);

  cv::Mat gray_;
};

}  // namespace heed
