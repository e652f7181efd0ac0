#pragma once

#include "engine/pipeline/recognize_source.h"
#include "engine/sim/scenario.h"

namespace heed {

// RecognizeSource for a scenario: the simulator renders it and the pipeline
// sees only the pixels and the scenario's desk layout
// (DeskLayoutFromScenario), never the simulator's truth. Throws
// std::runtime_error as RecognizeSource does (a renderer without a GL
// context names the EGL reason).
RecognitionSummary RecognizeScenario(const Scenario& scenario, const PipelineOptions& options,
                                     const FrameCallback& on_frame = {});

}  // namespace heed
