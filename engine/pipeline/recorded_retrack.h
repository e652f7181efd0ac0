#pragma once

#include <vector>

#include "engine/perception/block_tracker.h"
#include "engine/pipeline/session_trace.h"

namespace heed {

// The recorded frames with each frame's blocks tracked again, by a
// BlockTracker with `options`, from the measurements the recording gave its
// tracker (one estimate per block seen: fused from both cameras, or one
// camera's with its line). Everything before the tracker (tag detection,
// pose, fusion) and everything beside it (the relevance stage, which read
// the recorded blocks' image regions) is kept as recorded, so a change of
// the tracker can be measured on recorded demonstrations in seconds instead
// of rendering them again. With the recording's own options the blocks are
// the recorded ones exactly. Blocks keep the order of the first frame.
std::vector<RecordedFrame> RetrackRecorded(const std::vector<RecordedFrame>& frames,
                                           const BlockTrackerOptions& options);

}  // namespace heed
