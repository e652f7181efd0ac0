#pragma once

#include <array>
#include <memory>
#include <string>

#include "engine/io/frame_source.h"
#include "engine/sim/scenario.h"

namespace heed {

class DeskRenderer;
class Demonstrator;
class WebcamRig;

// Renders a scenario frame by frame, in memory (no files): the demonstrator
// moves the hand and blocks, the EGL renderer draws both cameras as webcams
// (WebcamRig: blur and noise, and the scenario's compression, rolling
// shutter, exposure, flicker, lens, time offsets, dropped frames and
// events). Each camera's capture time is index / fps plus its
// time_offset_s. A dropped frame is a missing camera of that pair
// (StereoFrame::missing, its last image held). A renderer that cannot get a
// GL context is an error with the EGL reason.
class SimulatorSource : public FrameSource {
 public:
  explicit SimulatorSource(const Scenario& scenario);
  ~SimulatorSource() override;

  bool Next(StereoFrame* frame) override;
  SourceStatus status() const override { return status_; }
  std::string description() const override;
  double fps() const override { return scenario_.fps; }
  int frame_count() const override { return frame_count_; }

 private:
  Scenario scenario_;
  std::unique_ptr<Demonstrator> demonstrator_;
  std::unique_ptr<DeskRenderer> renderer_;
  std::unique_ptr<WebcamRig> rig_;
  std::array<cv::Mat, 2> last_image_;
  int frame_count_ = 0;
  int next_index_ = 0;
  SourceStatus status_;
};

}  // namespace heed
