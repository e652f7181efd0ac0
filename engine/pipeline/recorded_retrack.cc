#include "engine/pipeline/recorded_retrack.h"

namespace heed {

std::vector<RecordedFrame> RetrackRecorded(const std::vector<RecordedFrame>& frames,
                                           const BlockTrackerOptions& options) {
  std::vector<RecordedFrame> out = frames;
  if (frames.empty()) return out;
  // The tracker needs only the blocks' ids and edges; every frame of a
  // trace lists every block of the desk.
  DeskLayout layout;
  for (const TrackedBlock& b : frames.front().world.blocks) {
    BlockLayout block;
    block.id = b.id;
    block.size_m = b.size_m;
    layout.blocks.push_back(block);
  }
  BlockTracker tracker(layout, options);
  for (RecordedFrame& f : out) {
    tracker.Update(f.world.t_s, f.measurements);
    f.world.blocks = tracker.blocks();
  }
  return out;
}

}  // namespace heed
