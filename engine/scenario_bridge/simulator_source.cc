#include "engine/scenario_bridge/simulator_source.h"

#include <exception>

#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/webcam_rig.h"

namespace heed {

SimulatorSource::SimulatorSource(const Scenario& scenario) : scenario_(scenario) {
  try {
    demonstrator_ = std::make_unique<Demonstrator>(scenario_);
    frame_count_ = demonstrator_->frame_count();
    renderer_ = std::make_unique<DeskRenderer>(scenario_);
    rig_ = std::make_unique<WebcamRig>(scenario_, *demonstrator_, renderer_.get());
  } catch (const std::exception& e) {
    status_ = {SourceState::kError, "simulator for " + scenario_.source + ": " + e.what()};
  }
}

SimulatorSource::~SimulatorSource() = default;

bool SimulatorSource::Next(StereoFrame* frame) {
  if (!status_.streaming()) return false;
  if (next_index_ >= frame_count_) {
    status_ = {SourceState::kEndOfStream,
               "simulator: demonstration over after " + std::to_string(frame_count_) + " frames"};
    return false;
  }
  StereoFrame out;
  out.index = next_index_;
  try {
    const WebcamFrame taken = rig_->Render(next_index_);
    out.t_s = taken.t_s;
    for (size_t c = 0; c < 2; ++c) {
      out.missing[c] = taken.dropped[c];
      if (!taken.dropped[c]) last_image_[c] = taken.image[c];
      out.image[c] = last_image_[c];
    }
  } catch (const std::exception& e) {
    status_ = {SourceState::kError,
               "simulator: frame " + std::to_string(next_index_) + " failed to render: " + e.what()};
    return false;
  }
  *frame = out;
  ++next_index_;
  return true;
}

std::string SimulatorSource::description() const {
  return "simulator of " + (scenario_.source.empty() ? scenario_.name : scenario_.source);
}

}  // namespace heed
