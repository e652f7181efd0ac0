#include "engine/perception/stale_gap_bridge.h"

#include "engine/core/options_check.h"

namespace heed {

bool StaleGapBridgeOptions::Check(std::string* error) const {
  if (lag_frames < 2 || lag_frames > 600) {
    *error = "StaleGapBridgeOptions.lag_frames must be from 2 to 600";
    return false;
  }
  if (!(min_gap_motion_m >= 0)) {
    *error = "StaleGapBridgeOptions.min_gap_motion_m must be >= 0";
    return false;
  }
  return true;
}

StaleGapBridge::StaleGapBridge(StaleGapBridgeOptions options) : options_(options) {
  CheckOptionsOrThrow(options_, "StaleGapBridge");
}

namespace {

TrackedBlock* FindBlock(WorldState& state, int id) {
  for (auto& b : state.blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

bool Seen(const TrackedBlock& b) { return !b.stale && !b.interpolated && b.seen_by > 0; }

}  // namespace

void StaleGapBridge::BridgeGapsEndingAtNewest() {
  if (window_.size() < 3) return;
  WorldState& newest = window_.back();
  const size_t last = window_.size() - 1;
  for (const TrackedBlock& now : newest.blocks) {
    if (!Seen(now)) continue;
    // Walk back over the stale frames just before this sighting.
    size_t k = last;
    while (k > 0) {
      const TrackedBlock* b = FindBlock(window_[k - 1], now.id);
      if (b == nullptr || !b->stale) break;
      --k;
    }
    if (k == last || k == 0) continue;  // no gap, or the gap starts before the window
    const TrackedBlock* before = FindBlock(window_[k - 1], now.id);
    if (before == nullptr || !before->ever_seen || !Seen(*before)) continue;
    const Eigen::Vector3d from = before->position_in_world, to = now.position_in_world;
    if ((to - from).norm() < options_.min_gap_motion_m) continue;
    const double t0 = window_[k - 1].t_s, t1 = newest.t_s;
    for (size_t i = k; i < last; ++i) {
      TrackedBlock* b = FindBlock(window_[i], now.id);
      const double a = t1 > t0 ? (window_[i].t_s - t0) / (t1 - t0) : 0.5;
      b->position_in_world = from + a * (to - from);
      b->velocity_mps = t1 > t0 ? Eigen::Vector3d((to - from) / (t1 - t0)) : Eigen::Vector3d::Zero();
      b->stale = false;
      b->interpolated = true;
      b->seen_by = 0;
    }
  }
}

std::optional<WorldState> StaleGapBridge::Push(const WorldState& state) {
  window_.push_back(state);
  BridgeGapsEndingAtNewest();
  if (static_cast<int>(window_.size()) <= options_.lag_frames) return std::nullopt;
  WorldState oldest = std::move(window_.front());
  window_.pop_front();
  return oldest;
}

std::vector<WorldState> StaleGapBridge::Flush() {
  std::vector<WorldState> rest(window_.begin(), window_.end());
  window_.clear();
  return rest;
}

}  // namespace heed
