#pragma once

#include <array>
#include <chrono>
#include <string>

#include <opencv2/videoio.hpp>

#include "engine/io/frame_source.h"

namespace heed {

// Two cv::VideoCapture streams read in lock step: both are grabbed first,
// then decoded, so the two exposures of a live pair are as close as the
// drivers allow. One side ending before the other is a clean end of stream
// whose message says which side ran out, never a half-empty frame.
class CapturePairSource : public FrameSource {
 public:
  bool Next(StereoFrame* frame) override;
  SourceStatus status() const override { return status_; }
  std::string description() const override { return description_; }
  double fps() const override { return fps_; }

 protected:
  CapturePairSource() = default;
  // Opens both captures; on failure sets an error naming the camera.
  void Open(const std::array<std::string, 2>& labels);
  // Capture time of the frame just grabbed on side c.
  virtual double GrabTime(int c) = 0;
  // What a side that stops giving frames means for this kind of source.
  virtual SourceStatus SideStopped(int c, const std::string& what) const = 0;

  std::array<cv::VideoCapture, 2> capture_;
  std::array<std::string, 2> label_;  // "left video left.avi", "right camera /dev/video2"
  std::string description_;
  double fps_ = 0;
  int next_index_ = 0;
  SourceStatus status_;
};

// Two recorded video files (any container/codec the installed OpenCV
// backends decode). Capture times come from each file's own timestamps
// (CAP_PROP_POS_MSEC) and fall back to index / fps when a file has none.
class VideoFileSource : public CapturePairSource {
 public:
  VideoFileSource(const std::string& left_path, const std::string& right_path);
  int frame_count() const override { return frame_count_; }

 private:
  double GrabTime(int c) override;
  SourceStatus SideStopped(int c, const std::string& what) const override;
  int frame_count_ = -1;
};

struct CameraSourceOptions {
  // Requested frame size in pixels; 0 keeps the driver's default. Default 0.
  int width_px = 0;
  int height_px = 0;
  // Requested frame rate in frames per second; 0 keeps the driver's default.
  // Default 0.
  double fps = 0;
  bool Check(std::string* error) const;
};

// Two live V4L2 cameras, each named by index ("0") or device path
// ("/dev/video2"). Capture times are seconds on the steady clock since the
// source opened, taken right after each grab. A camera that cannot be opened
// or gives no first frame is an error naming the camera and the reason; a
// camera that stops mid-stream is an error too (a live camera has no end).
class CameraSource : public CapturePairSource {
 public:
  CameraSource(const std::string& left_device, const std::string& right_device,
               CameraSourceOptions options = {});

 private:
  double GrabTime(int c) override;
  SourceStatus SideStopped(int c, const std::string& what) const override;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace heed
