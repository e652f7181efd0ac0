#include "engine/perception/perceived_desk.h"

namespace heed {

const PerceivedBlock* PerceivedDesk::Find(int id) const {
  for (const PerceivedBlock& b : blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

void DeskWatch::Observe(const WorldState& world) {
  end_.blocks.clear();
  // world.blocks is in layout order; start_ keeps that order too, a block
  // first seen late going in beside the ones before it in the layout.
  size_t next = 0;
  for (const TrackedBlock& b : world.blocks) {
    if (!b.ever_seen) continue;
    end_.blocks.push_back({b.id, b.position_in_world, world.frame});
    if (next < start_.blocks.size() && start_.blocks[next].id == b.id) {
      ++next;
      continue;
    }
    if (b.seen_by <= 0 || b.stale || b.interpolated || start_.Find(b.id)) continue;
    start_.blocks.insert(start_.blocks.begin() + next, {b.id, b.position_in_world, world.frame});
    ++next;
  }
}

}  // namespace heed
