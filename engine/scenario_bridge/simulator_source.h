#pragma once

#include <memory>
#include <string>

#include "engine/io/frame_source.h"
#include "engine/sim/scenario.h"

namespace heed {

class DeskRenderer;
class Demonstrator;

// Renders a scenario frame by frame, in memory (no files): the demonstrator
// moves the hand and blocks, the EGL renderer draws both cameras with blur
// and noise. Capture times are index / fps for both cameras. A renderer that
// cannot get a GL context is an error with the EGL reason.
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
  int frame_count_ = 0;
  int next_index_ = 0;
  SourceStatus status_;
};

}  // namespace heed
