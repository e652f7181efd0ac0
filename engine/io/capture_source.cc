#include "engine/io/capture_source.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/core/options_check.h"

namespace heed {

namespace {

const char* SideName(int c) { return c == 0 ? "left" : "right"; }

bool IsAllDigits(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return false;
  }
  return true;
}

}  // namespace

void CapturePairSource::Open(const std::array<std::string, 2>& labels) {
  label_ = labels;
  description_ = label_[0] + ", " + label_[1];
  for (int c = 0; c < 2; ++c) {
    if (!capture_[c].isOpened()) {
      status_ = {SourceState::kError, "cannot open " + label_[c]};
      return;
    }
  }
  fps_ = capture_[0].get(cv::CAP_PROP_FPS);
  if (!(fps_ > 0) || !std::isfinite(fps_)) fps_ = 0;
}

bool CapturePairSource::Next(StereoFrame* frame) {
  if (!status_.streaming()) return false;
  std::array<bool, 2> grabbed{};
  std::array<double, 2> t_s{};
  for (int c = 0; c < 2; ++c) {
    grabbed[c] = Grab(c);
    if (grabbed[c]) t_s[c] = GrabTime(c);
  }
  // One live camera stopping is a gap, not the end: the pair goes on with
  // its last image held, so recording keeps what the other camera sees.
  const bool hold = HoldsAStoppedSide() && next_index_ > 0 && (grabbed[0] || grabbed[1]);
  if ((!grabbed[0] || !grabbed[1]) && !hold) {
    const int stopped = grabbed[0] ? 1 : 0;
    std::string what;
    if (!grabbed[0] && !grabbed[1]) {
      what = "both sides end after " + std::to_string(next_index_) + " frames";
    } else {
      what = label_[stopped] + " ends after " + std::to_string(next_index_) + " frames while " +
             label_[1 - stopped] + " still has frames";
    }
    status_ = SideStopped(grabbed[0] || grabbed[1] ? stopped : -1, what);
    return false;
  }
  std::array<cv::Mat, 2> images;
  std::array<bool, 2> missing{false, false};
  for (int c = 0; c < 2; ++c) {
    if (!grabbed[c]) {
      missing[c] = true;
      images[c] = last_image_[c];
      t_s[c] = GrabTime(c);
      continue;
    }
    if (!Retrieve(c, &images[c]) || images[c].empty()) {
      status_ = {SourceState::kError,
                 label_[c] + ": frame " + std::to_string(next_index_) + " does not decode"};
      return false;
    }
    if (images[c].type() != CV_8UC3) {
      status_ = {SourceState::kError, label_[c] + ": frames are not 8-bit 3-channel colour"};
      return false;
    }
  }
  for (int c = 0; c < 2; ++c) {
    missing_frames_[c] = missing[c] ? missing_frames_[c] + 1 : 0;
    if (!missing[c]) last_image_[c] = images[c];
  }
  frame->index = next_index_;
  frame->t_s = t_s;
  frame->image = images;
  frame->missing = missing;
  ++next_index_;
  return true;
}

VideoFileSource::VideoFileSource(const std::string& left_path, const std::string& right_path) {
  const std::array<std::string, 2> paths{left_path, right_path};
  for (int c = 0; c < 2; ++c) {
    std::error_code ec;
    if (!std::filesystem::exists(paths[c], ec)) {
      label_ = {"left video " + left_path, "right video " + right_path};
      description_ = "video files " + left_path + ", " + right_path;
      status_ = {SourceState::kError, std::string(SideName(c)) + " video " + paths[c] + ": no such file"};
      return;
    }
    capture_[c].open(paths[c], cv::CAP_ANY);
  }
  Open({"left video " + left_path, "right video " + right_path});
  description_ = "video files " + left_path + ", " + right_path;
  if (!status_.streaming()) {
    status_.message += " (not a video the installed OpenCV backends can decode)";
    return;
  }
  std::array<double, 2> rate{};
  for (int c = 0; c < 2; ++c) {
    rate[c] = capture_[c].get(cv::CAP_PROP_FPS);
    if (!(rate[c] > 0) || !std::isfinite(rate[c])) rate[c] = 0;
  }
  // One file at another rate is another recording, not the same desk seen
  // twice: frame i of one is not frame i of the other. 1 % allows the
  // 29.97 of a camera beside the 30 of its container's rounding.
  if (rate[0] > 0 && rate[1] > 0 && std::abs(rate[0] - rate[1]) > 0.01 * std::max(rate[0], rate[1])) {
    char text[160];
    std::snprintf(text, sizeof text, ": %.3g frames/s while %s is at %.3g frames/s", rate[1],
                  label_[0].c_str(), rate[0]);
    status_ = {SourceState::kError, label_[1] + text + " (both must be recorded at one rate)"};
    return;
  }
  const double n0 = capture_[0].get(cv::CAP_PROP_FRAME_COUNT);
  const double n1 = capture_[1].get(cv::CAP_PROP_FRAME_COUNT);
  if (n0 > 0 && n1 > 0) {
    frame_count_ = static_cast<int>(std::min(n0, n1));
    if (n0 != n1) {
      const int shorter = n0 < n1 ? 0 : 1;
      warnings_.push_back(label_[shorter] + " has " + std::to_string(static_cast<long>(std::min(n0, n1))) +
                          " frames and " + label_[1 - shorter] + " " +
                          std::to_string(static_cast<long>(std::max(n0, n1))) +
                          ": the demonstration is read up to the shorter one's end");
    }
  }
  if (fps_ <= 0) fps_ = 30;
}

double RecordedFrameTime(double pos_ms, int index, double fps, double previous_s, bool* fell_back) {
  const double t = pos_ms / 1000.0;
  if (index > 0 && (!(t > previous_s) || !std::isfinite(t))) {
    *fell_back = true;
    return index / fps;
  }
  return index == 0 && !std::isfinite(t) ? 0.0 : t;
}

double VideoFileSource::GrabTime(int c) {
  // POS_MSEC is the time of the frame just grabbed.
  bool fell_back = untimed_[c];
  const double t = untimed_[c] ? next_index_ / fps_
                               : RecordedFrameTime(capture_[c].get(cv::CAP_PROP_POS_MSEC), next_index_, fps_,
                                                   last_time_s_[c], &fell_back);
  if (fell_back && !untimed_[c]) {
    untimed_[c] = true;
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.3g", fps_);
    warnings_.push_back(label_[c] + ": no timestamp for frame " + std::to_string(next_index_) +
                        "; its frames are taken at the nominal " + rate + " frames/s from there on");
  }
  last_time_s_[c] = t;
  return t;
}

SourceStatus VideoFileSource::SideStopped(int c, const std::string& what) const {
  if (next_index_ == 0) {
    return {SourceState::kError,
            (c < 0 ? std::string("video files ") + label_[0] + ", " + label_[1] : label_[c]) +
                ": no frame could be read"};
  }
  if (c < 0) return {SourceState::kEndOfStream, "video files: " + what};
  // Not a clean end: the two recordings disagree (a copy cut short, a
  // camera that stopped), and a run that stopped here would be scored as if
  // the demonstration were over (like ImageFolderSource).
  return {SourceState::kError, label_[c] + ": ends at frame " + std::to_string(next_index_) +
                                   " (it has no frame " + std::to_string(next_index_) + ") while " +
                                   label_[1 - c] + " still has frames"};
}

bool CameraSourceOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (width_px < 0) return *error = "width_px must be >= 0", false;
  if (height_px < 0) return *error = "height_px must be >= 0", false;
  if (!(fps >= 0)) return *error = "fps must be >= 0", false;
  return true;
}

CameraSource::CameraSource(const std::string& left_device, const std::string& right_device,
                           CameraSourceOptions options) {
  CheckOptionsOrThrow(options, "CameraSourceOptions");
  devices_ = {left_device, right_device};
  options_ = options;
  const std::array<std::string, 2>& devices = devices_;
  std::array<std::string, 2> labels;
  for (int c = 0; c < 2; ++c) labels[c] = std::string(SideName(c)) + " camera " + devices[c];
  description_ = "cameras " + left_device + ", " + right_device;
  for (int c = 0; c < 2; ++c) {
    std::error_code ec;
    if (!IsAllDigits(devices[c]) && !std::filesystem::exists(devices[c], ec)) {
      label_ = labels;
      status_ = {SourceState::kError, "cannot open " + labels[c] + ": no such device"};
      return;
    }
    if (!OpenDevice(c)) {
      label_ = labels;
      status_ = {SourceState::kError, "cannot open " + labels[c] +
                                          ": V4L2 refused it (not a capture device, busy, or no permission)"};
      return;
    }
  }
  Open(labels);
  description_ = "cameras " + left_device + ", " + right_device;
  start_ = std::chrono::steady_clock::now();
}

bool CameraSource::OpenDevice(int c) {
  if (IsAllDigits(devices_[c])) {
    capture_[c].open(std::stoi(devices_[c]), cv::CAP_V4L2);
  } else {
    capture_[c].open(devices_[c], cv::CAP_V4L2);
  }
  if (!capture_[c].isOpened()) return false;
  if (options_.width_px > 0) capture_[c].set(cv::CAP_PROP_FRAME_WIDTH, options_.width_px);
  if (options_.height_px > 0) capture_[c].set(cv::CAP_PROP_FRAME_HEIGHT, options_.height_px);
  if (options_.fps > 0) capture_[c].set(cv::CAP_PROP_FPS, options_.fps);
  return true;
}

bool CameraSource::Grab(int c) {
  if (capture_[c].isOpened() && capture_[c].grab()) return true;
  // An unplugged camera never grabs again on its old handle: open the
  // device again about once a second of its gap (at the nominal rate),
  // so a camera plugged back in resumes.
  const int every = fps_ > 0 ? static_cast<int>(fps_) : 30;
  if (next_index_ > 0 && missing_frames_[c] > 0 && missing_frames_[c] % every == 0) {
    capture_[c].release();
    if (OpenDevice(c)) return capture_[c].grab();
  }
  return false;
}

double CameraSource::GrabTime(int) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

SourceStatus CameraSource::SideStopped(int c, const std::string& what) const {
  if (next_index_ == 0) {
    return {SourceState::kError, (c < 0 ? label_[0] + " and " + label_[1] : label_[c]) + " gives no frames"};
  }
  return {SourceState::kError, "cameras stopped: " + what};
}

}  // namespace heed
