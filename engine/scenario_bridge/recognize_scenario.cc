#include "engine/scenario_bridge/recognize_scenario.h"

#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"

namespace heed {

SourceRecognition RecognizeScenario(const Scenario& scenario, const PipelineOptions& options,
                                    const FrameCallback& on_frame) {
  SimulatorSource source(scenario);
  return RecognizeSource(&source, DeskLayoutFromScenario(scenario), options, on_frame);
}

}  // namespace heed
