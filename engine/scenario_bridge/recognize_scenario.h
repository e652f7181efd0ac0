#pragma once

#include "engine/pipeline/recognize_source.h"
#include "engine/sim/scenario.h"

namespace heed {

// RecognizeSource for a scenario: the simulator renders it and the pipeline
// sees only the pixels and the scenario's desk layout
// (DeskLayoutFromScenario), never the simulator's truth. A renderer
// without a GL context is the source's failure, with the EGL reason.
SourceRecognition RecognizeScenario(const Scenario& scenario, const PipelineOptions& options,
                                    const FrameCallback& on_frame = {});

}  // namespace heed
