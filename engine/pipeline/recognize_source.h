#pragma once

#include <functional>
#include <string>

#include "engine/core/status.h"
#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sight_monitor.h"

namespace heed {

// Called after every frame with everything the stages produced; return
// false to stop early (the summary then covers the frames seen).
using FrameCallback = std::function<bool(const FrameResult&)>;

// What a run over a frame source recognised, and whether the source failed.
struct SourceRecognition {
  // Not ok when the source failed before or during the run (a camera gone,
  // a file that does not decode): the source's own message, prefixed with
  // its description. A clean end of stream, or on_frame stopping early, is ok.
  Status status;
  // The demonstration over the frames seen, up to the failure if any.
  RecognitionSummary summary;
};

// Drives a pipeline over a whole frame source and returns the recognised
// demonstration. With `sight`, every frame also goes to it (before on_frame
// sees the frame, so a callback can report its new warnings) and it is
// finished at the end.
SourceRecognition RecognizeSource(FrameSource* source, const DeskLayout& layout,
                                  const PipelineOptions& options, const FrameCallback& on_frame = {},
                                  SightMonitor* sight = nullptr);

}  // namespace heed
