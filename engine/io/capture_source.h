#pragma once

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "engine/io/frame_source.h"

namespace heed {

// Two cv::VideoCapture streams read in lock step: both are grabbed first,
// then decoded, so the two exposures of a live pair are as close as the
// drivers allow. Both sides ending together is a clean end of stream; one
// side ending before the other is up to the kind of source (SideStopped),
// never a half-empty frame.
class CapturePairSource : public FrameSource {
 public:
  bool Next(StereoFrame* frame) override;
  SourceStatus status() const override { return status_; }
  std::string description() const override { return description_; }
  double fps() const override { return fps_; }

  // Frames of the current gap of side c (0 while it delivers).
  int missing_frames(int c) const { return missing_frames_[c]; }

 protected:
  CapturePairSource() = default;
  // Opens both captures; on failure sets an error naming the camera.
  void Open(const std::array<std::string, 2>& labels);
  // Grabs and decodes side c's next frame (the cv::VideoCapture's; a test
  // overrides them to be a fake pair of cameras).
  virtual bool Grab(int c) { return capture_[c].grab(); }
  virtual bool Retrieve(int c, cv::Mat* image) { return capture_[c].retrieve(*image); }
  // Capture time of the frame just grabbed (or tried) on side c.
  virtual double GrabTime(int c) = 0;
  // What a side that stops giving frames means for this kind of source.
  virtual SourceStatus SideStopped(int c, const std::string& what) const = 0;
  // True when a side that stops after the first pair while the other goes
  // on is a gap (the pair is delivered with that side missing and its last
  // image held, StereoFrame::missing) rather than the end: live cameras.
  virtual bool HoldsAStoppedSide() const { return false; }

  std::array<cv::VideoCapture, 2> capture_;
  std::array<std::string, 2> label_;  // "left video left.avi", "right camera /dev/video2"
  std::string description_;
  double fps_ = 0;
  int next_index_ = 0;
  SourceStatus status_;
  // The last image each side delivered (held through its gaps).
  std::array<cv::Mat, 2> last_image_;
  std::array<int, 2> missing_frames_{0, 0};
};

// The capture time of frame `index` of a recorded file from the time its
// container gives (`pos_ms`, CAP_PROP_POS_MSEC): a file without timestamps
// gives 0 (or no later time than the frame before, `previous_s`) for every
// frame after the first, and then the frame is taken at index / fps and
// *fell_back is set.
double RecordedFrameTime(double pos_ms, int index, double fps, double previous_s, bool* fell_back);

// Two recorded video files (any container/codec the installed OpenCV
// backends decode). Capture times come from each file's own timestamps
// (CAP_PROP_POS_MSEC) and fall back to index / fps when a file has none,
// with a warning naming the file. Two files at different frame rates are
// refused when opened (a pair read in lock step would drift apart); two of
// different lengths are warned about when opened, and the shorter one ending
// is an error naming that file and the frame it lacks (the recordings
// disagree), not a clean end.
class VideoFileSource : public CapturePairSource {
 public:
  VideoFileSource(const std::string& left_path, const std::string& right_path);
  int frame_count() const override { return frame_count_; }
  std::vector<std::string> warnings() const override { return warnings_; }

 private:
  double GrabTime(int c) override;
  SourceStatus SideStopped(int c, const std::string& what) const override;
  int frame_count_ = -1;
  std::array<double, 2> last_time_s_{0, 0};
  std::array<bool, 2> untimed_{false, false};
  std::vector<std::string> warnings_;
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
// or gives no first frame is an error naming the camera and the reason. One
// camera that stops mid-stream (unplugged) is a gap: the pairs go on with
// that side missing (StereoFrame::missing, its last image held) and the
// device is opened again about once a second until it delivers again; both
// stopping at once is an error (a live camera has no end).
class CameraSource : public CapturePairSource {
 public:
  CameraSource(const std::string& left_device, const std::string& right_device,
               CameraSourceOptions options = {});

 private:
  bool Grab(int c) override;
  double GrabTime(int c) override;
  SourceStatus SideStopped(int c, const std::string& what) const override;
  bool HoldsAStoppedSide() const override { return true; }
  // Opens device c as the constructor does (requested size and rate).
  bool OpenDevice(int c);
  std::array<std::string, 2> devices_;
  CameraSourceOptions options_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace heed
