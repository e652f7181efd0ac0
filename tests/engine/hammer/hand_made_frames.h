#pragma once

// Hand-made perception for the unit tests of HAMMER's parts: exact block
// positions (no noise), every block seen by both cameras unless hidden,
// 30 frames a second. Not the simulator: no test of engine/hammer reads
// simulator truth.

#include <map>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {
namespace hand_made {

constexpr double kFps = 30;
constexpr double kSizeM = 0.05;
// A block's centre resting on the table.
constexpr double kRestZ = 0.5 * kSizeM;

inline TrackedBlock Block(int id, const Eigen::Vector3d& position_m, bool hidden = false) {
  TrackedBlock b;
  b.id = id;
  b.size_m = kSizeM;
  b.position_in_world = position_m;
  b.seen_by = hidden ? 0 : 2;
  b.stale = hidden;
  b.ever_seen = true;
  return b;
}

// Positions of every block, frame by frame, and the frames they make.
class Desk {
 public:
  explicit Desk(const std::map<int, Eigen::Vector3d>& blocks) : positions_(blocks) {}

  // The blocks stay where they are for `frames` frames.
  void Still(int frames) {
    for (int i = 0; i < frames; ++i) Push();
  }
  // Block `id` moves by `delta_m` at constant speed over `frames` frames.
  void Move(int id, const Eigen::Vector3d& delta_m, int frames) {
    const Eigen::Vector3d from = positions_.at(id);
    for (int i = 1; i <= frames; ++i) {
      positions_[id] = from + delta_m * (static_cast<double>(i) / frames);
      Push();
    }
  }
  // Block `id` is hidden (stale, at its last position) for `frames` frames.
  void Hide(int id, int frames) {
    hidden_.insert(id);
    Still(frames);
    hidden_.erase(id);
  }

  const std::vector<WorldState>& frames() const { return frames_; }
  const Eigen::Vector3d& position(int id) const { return positions_.at(id); }

 private:
  void Push() {
    WorldState w;
    w.frame = static_cast<int>(frames_.size());
    w.t_s = w.frame / kFps;
    for (const auto& [id, p] : positions_) w.blocks.push_back(Block(id, p, hidden_.count(id) > 0));
    frames_.push_back(w);
  }

  std::map<int, Eigen::Vector3d> positions_;
  std::set<int> hidden_;
  std::vector<WorldState> frames_;
};

// A relevance frame in which `relevant` are relevant (TRV 50).
inline RelevanceFrame Relevance(const WorldState& world, const std::vector<int>& relevant) {
  RelevanceFrame r;
  r.frame = world.frame;
  r.t_s = world.t_s;
  r.relevant = relevant;
  for (int id : relevant) r.trv[id] = 50;
  return r;
}

}  // namespace hand_made
}  // namespace heed
