#pragma once

#include <functional>
#include <string>

#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"

namespace heed {

// Called after every frame with everything the stages produced; return
// false to stop early (the summary then covers the frames seen).
using FrameCallback = std::function<bool(const FrameResult&)>;

// Drives a pipeline over a whole frame source and returns the recognised
// demonstration. Throws std::runtime_error with the source's message when
// it fails (a camera gone, a file that does not decode); a clean end of
// stream just ends the run.
RecognitionSummary RecognizeSource(FrameSource* source, const DeskLayout& layout,
                                   const PipelineOptions& options, const FrameCallback& on_frame = {});

}  // namespace heed
