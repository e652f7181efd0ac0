#pragma once

#include <functional>
#include <string>

#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sight_monitor.h"

namespace heed {

// Called after every frame with everything the stages produced; return
// false to stop early (the summary then covers the frames seen).
using FrameCallback = std::function<bool(const FrameResult&)>;

// Drives a pipeline over a whole frame source and returns the recognised
// demonstration. Throws std::runtime_error with the source's message when
// it fails (a camera gone, a file that does not decode); a clean end of
// stream just ends the run. With `sight`, every frame also goes to it
// (before on_frame sees the frame, so a callback can report its new
// warnings) and it is finished at the end.
RecognitionSummary RecognizeSource(FrameSource* source, const DeskLayout& layout,
                                   const PipelineOptions& options, const FrameCallback& on_frame = {},
                                   SightMonitor* sight = nullptr);

}  // namespace heed
