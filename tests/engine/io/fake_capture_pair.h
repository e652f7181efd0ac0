#pragma once

#include <functional>
#include <string>

#include "engine/io/capture_source.h"

namespace heed::testing {

// A pair of live cameras without hardware: CapturePairSource's own gap
// handling (as CameraSource has it) over frames a provider makes. The right
// camera gives nothing on frames [stop_at, resume_at), like a camera
// unplugged and plugged back in; from `lag_from` on, its capture times run
// `lag_s` behind the left camera's (a stalled driver), so those pairs are
// too far apart.
class FakeCapturePair : public CapturePairSource {
 public:
  // Fills the pair for frame `index`; false when the stream is over.
  using Provider = std::function<bool(int index, StereoFrame* frame)>;

  FakeCapturePair(Provider provider, int stop_at, int resume_at, double fps = 30, int lag_from = -1,
                  double lag_s = 0)
      : provider_(std::move(provider)),
        stop_at_(stop_at),
        resume_at_(resume_at),
        lag_from_(lag_from),
        lag_s_(lag_s) {
    label_ = {"left camera fake0", "right camera fake1"};
    description_ = "fake cameras fake0, fake1";
    fps_ = fps;
  }

 private:
  bool Grab(int c) override {
    if (c == 0) have_ = provider_(next_index_, &current_);
    if (!have_) return false;
    return !(c == 1 && next_index_ >= stop_at_ && next_index_ < resume_at_);
  }
  bool Retrieve(int c, cv::Mat* image) override {
    *image = current_.image[c].clone();
    return true;
  }
  double GrabTime(int c) override {
    const bool lagging = c == 1 && lag_from_ >= 0 && next_index_ >= lag_from_;
    return current_.t_s[c] + (lagging ? lag_s_ : 0.0);
  }
  SourceStatus SideStopped(int c, const std::string& what) const override {
    if (c < 0) return {SourceState::kEndOfStream, "fake cameras: " + what};
    return {SourceState::kError, "fake cameras: " + what};
  }
  bool HoldsAStoppedSide() const override { return true; }

  Provider provider_;
  int stop_at_, resume_at_, lag_from_;
  double lag_s_;
  StereoFrame current_;
  bool have_ = false;
};

}  // namespace heed::testing
