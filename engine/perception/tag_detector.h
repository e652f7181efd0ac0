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
  // negative = sharpen: the image minus a blur of that sigma, added to
  // itself). The library blurs or sharpens the image it is given in place,
  // and decodes and refines the corners on it; the detector hands it its
  // own copy. Sharpening (-1) found 6-8 tags on defocused webcam frames
  // where 0 found 2-4, but lost a large tag on a clean frame of the
  // development set, so it is off. Default 0.
  double quad_sigma = 0.0;
  // How much the sampled bit values are sharpened before they are decoded
  // (the library's decode_sharpening). Defocus smears each bit into its
  // neighbours: on defocused frames of the webcam set 1.0 read a table
  // marker that 0.25 read with 3 bit errors (so not at all), and 1-3 more
  // tags in a frame of three; on clean frames the same tags with 2-2.5
  // times the decision margin. From pixels, though, 1.0 made a slow task-2
  // development demonstration register the block about to be grasped by a
  // shake nobody made, so the library's value stays. Default 0.25.
  double decode_sharpening = 0.25;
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
