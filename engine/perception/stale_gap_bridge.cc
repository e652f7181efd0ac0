#include "engine/perception/stale_gap_bridge.h"

#include "engine/core/options_check.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace heed {

bool StaleGapBridgeOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (lag_frames < 2 || lag_frames > 600) {
    *error = "StaleGapBridgeOptions.lag_frames must be from 2 to 600";
    return false;
  }
  if (!(min_gap_motion_m >= 0)) {
    *error = "StaleGapBridgeOptions.min_gap_motion_m must be >= 0";
    return false;
  }
  if (!(min_depth_correction_m >= 0)) {
    *error = "StaleGapBridgeOptions.min_depth_correction_m must be >= 0";
    return false;
  }
  if (!(min_line_slope > 0 && min_line_slope <= 1)) {
    *error = "StaleGapBridgeOptions.min_line_slope must be in (0, 1]";
    return false;
  }
  if (!(min_leg_m >= 0)) {
    *error = "StaleGapBridgeOptions.min_leg_m must be >= 0";
    return false;
  }
  if (!(across_line_noise_m >= 0)) {
    *error = "StaleGapBridgeOptions.across_line_noise_m must be >= 0";
    return false;
  }
  if (!(slide_on_table_m >= 0) || !(slide_min_above_m >= 0) || !(slide_path_band_m >= 0) ||
      !(slide_margin_m >= 0)) {
    *error =
        "StaleGapBridgeOptions.slide_on_table_m, slide_min_above_m, slide_path_band_m and slide_margin_m "
        "must be >= 0";
    return false;
  }
  if (!(max_line_distance_m >= 0)) {
    *error = "StaleGapBridgeOptions.max_line_distance_m must be >= 0";
    return false;
  }
  return true;
}

StaleGapBridge::StaleGapBridge(StaleGapBridgeOptions options) : options_(options) {
  CheckOptionsOrThrow(options_, "StaleGapBridge");
}

namespace {

const TrackedBlock* FindBlock(const WorldState& state, int id) {
  for (const auto& b : state.blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

TrackedBlock* FindBlock(WorldState& state, int id) {
  return const_cast<TrackedBlock*>(FindBlock(std::as_const(state), id));
}

bool Seen(const TrackedBlock& b) { return !b.stale && !b.interpolated && b.seen_by > 0; }

// Seen this frame by one camera, with that camera's line known.
bool SeenOnALine(const TrackedBlock& b) {
  return Seen(b) && b.seen_by == 1 && !b.single_camera_line.isZero();
}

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
    FillGap(now.id, k - 1, last);
  }
}

void StaleGapBridge::FillGap(int id, size_t before, size_t after) {
  const Eigen::Vector3d from = FindBlock(window_[before], id)->position_in_world;
  const Eigen::Vector3d to = FindBlock(window_[after], id)->position_in_world;
  const HiddenPath path = PathAcrossGap(from, to);
  const double t0 = window_[before].t_s, t1 = window_[after].t_s;
  for (size_t i = before + 1; i < after; ++i) {
    TrackedBlock* b = FindBlock(window_[i], id);
    const double a = t1 > t0 ? (window_[i].t_s - t0) / (t1 - t0) : 0.5;
    const double a_next = t1 > t0 ? std::min(1.0, (window_[i + 1].t_s - t0) / (t1 - t0)) : 1.0;
    b->position_in_world = path.At(a);
    const double dt = window_[i + 1].t_s - window_[i].t_s;
    b->velocity_mps =
        dt > 0 ? Eigen::Vector3d((path.At(a_next) - b->position_in_world) / dt) : Eigen::Vector3d::Zero();
    b->stale = false;
    b->interpolated = true;
    b->seen_by = 0;
  }
}

namespace {

// Horizontal distance from p to the line through a and b (to a when they
// are less than 1 cm apart).
double DistanceToPathLine(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d ab = (b - a).head<2>();
  const Eigen::Vector2d ap = (p - a).head<2>();
  if (ab.norm() < 0.01) return ap.norm();
  return std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / ab.norm();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

void StaleGapBridge::PutOneCameraSlidesOnTheTableEndingAtNewest() {
  if (window_.size() < 3) return;
  const size_t last = window_.size() - 1;
  for (const TrackedBlock& now : window_.back().blocks) {
    const double table_z = 0.5 * now.size_m;
    auto on_table_by_two = [&](const TrackedBlock& b) {
      return Seen(b) && b.seen_by >= 2 && b.position_in_world.z() < table_z + options_.slide_on_table_m;
    };
    if (now.size_m <= 0 || !on_table_by_two(now)) continue;
    // Back to the previous two-camera sighting; the block must have been on
    // the table there too.
    size_t first = last;
    while (first > 0) {
      const TrackedBlock* b = FindBlock(window_[first - 1], now.id);
      if (b == nullptr || !b->ever_seen) break;
      if (Seen(*b) && b->seen_by >= 2) break;
      --first;
    }
    if (first == 0 || first == last) continue;
    const size_t start = first - 1;
    const TrackedBlock& from = *FindBlock(window_[start], now.id);
    if (!on_table_by_two(from)) continue;
    const Eigen::Vector3d a = from.position_in_world, b = now.position_in_world;
    std::vector<double> off_path, off_table;
    for (size_t i = first; i < last; ++i) {
      const TrackedBlock& s = *FindBlock(window_[i], now.id);
      if (!SeenOnALine(s) || s.position_in_world.z() <= table_z + options_.slide_min_above_m) continue;
      const Eigen::Vector3d& line = s.single_camera_line;
      if (std::abs(line.z()) < options_.min_line_slope) continue;
      const Eigen::Vector3d on_table =
          s.position_in_world + (table_z - s.position_in_world.z()) / line.z() * line;
      off_path.push_back(DistanceToPathLine(s.position_in_world, a, b));
      off_table.push_back(DistanceToPathLine(on_table, a, b));
    }
    if (off_path.empty()) continue;
    const double path_m = Median(off_path), table_m = Median(off_table);
    if (table_m > options_.slide_path_band_m || path_m < table_m + options_.slide_margin_m) continue;
    // Every one-camera sighting between goes down its line onto the table,
    // also those under slide_min_above_m (they did not decide).
    for (size_t i = first; i < last; ++i) {
      TrackedBlock* s = FindBlock(window_[i], now.id);
      const Eigen::Vector3d& line = s->single_camera_line;
      if (!SeenOnALine(*s) || s->position_in_world.z() <= table_z ||
          std::abs(line.z()) < options_.min_line_slope)
        continue;
      s->position_in_world += (table_z - s->position_in_world.z()) / line.z() * line;
    }
    // The hidden frames between were filled from the raised positions.
    size_t seen_before = start;
    bool all_filled = true;  // every frame since seen_before was filled in
    for (size_t i = first; i <= last; ++i) {
      const TrackedBlock* s = FindBlock(window_[i], now.id);
      if (!Seen(*s)) {
        all_filled = all_filled && s->interpolated;
        continue;
      }
      if (i > seen_before + 1 && all_filled) FillGap(now.id, seen_before, i);
      seen_before = i;
      all_filled = true;
    }
  }
}

StaleGapBridge::HiddenPath StaleGapBridge::PathAcrossGap(const Eigen::Vector3d& from,
                                                         const Eigen::Vector3d& to) const {
  HiddenPath path{from, from, to};
  const Eigen::Vector3d delta = to - from;
  if (std::abs(delta.z()) < options_.min_leg_m || delta.head<2>().norm() < options_.min_leg_m) return path;
  if (delta.z() > 0) {
    path.corner = Eigen::Vector3d(from.x(), from.y(), to.z());  // lifted, then carried
  } else {
    path.corner = Eigen::Vector3d(to.x(), to.y(), from.z());  // carried, then set down
  }
  const double up_or_across_m = (path.corner - from).norm();
  path.corner_fraction = up_or_across_m / (up_or_across_m + (to - path.corner).norm());
  return path;
}

Eigen::Vector3d StaleGapBridge::HiddenPath::At(double a) const {
  if (corner_fraction <= 0 || corner_fraction >= 1) return from + a * (to - from);
  if (a <= corner_fraction) return from + (a / corner_fraction) * (corner - from);
  return corner + ((a - corner_fraction) / (1 - corner_fraction)) * (to - corner);
}

void StaleGapBridge::CorrectOneCameraDepthEndingAtNewest() {
  if (window_.size() < 2) return;
  const size_t last = window_.size() - 1;
  const WorldState& newest = window_.back();
  for (const TrackedBlock& now : newest.blocks) {
    if (!Seen(now) || now.seen_by < 2) continue;
    // Back over the frames without a fused sighting, to the previous one
    // (or the start of the window).
    size_t first = last;
    while (first > 0) {
      const TrackedBlock* b = FindBlock(window_[first - 1], now.id);
      if (b == nullptr || !b->ever_seen || (Seen(*b) && b->seen_by >= 2)) break;
      --first;
    }
    if (first == last) continue;
    size_t line_end = last;  // the last one-camera sighting of the stretch
    for (size_t i = last; i-- > first;) {
      const TrackedBlock* b = FindBlock(window_[i], now.id);
      if (SeenOnALine(*b)) {
        line_end = i;
        break;
      }
    }
    if (line_end == last) continue;  // hidden, not seen by one camera: a stale gap
    const TrackedBlock& end = *FindBlock(window_[line_end], now.id);
    const Eigen::Vector3d& d_end = end.single_camera_line;
    const Eigen::Vector3d offset = now.position_in_world - end.position_in_world;
    const double along_m = d_end.dot(offset);
    if (std::abs(along_m) < options_.min_depth_correction_m) continue;
    if ((offset - along_m * d_end).norm() > options_.max_line_distance_m) continue;
    // The ramp runs over the one-camera sightings (and the frames bridged
    // between them) that lead up to the last one; frames held while the
    // block was hidden before them are left as they are. It starts at the
    // frame before that run, where the depth was last taken as right.
    size_t run_begin = line_end;
    while (run_begin > first) {
      const TrackedBlock* b = FindBlock(window_[run_begin - 1], now.id);
      const bool one_camera = Seen(*b) && b->seen_by == 1;
      if (!one_camera && !b->interpolated) break;
      --run_begin;
    }
    const std::vector<double> share = DepthCorrectionShares(now.id, run_begin, line_end);
    Eigen::Vector3d line = d_end;
    for (size_t i = run_begin; i < last; ++i) {
      TrackedBlock* b = FindBlock(window_[i], now.id);
      if (SeenOnALine(*b)) line = b->single_camera_line;
      const double a = i >= line_end ? 1.0 : share[i - run_begin];
      b->position_in_world += a * along_m * line;
    }
  }
}

std::vector<double> StaleGapBridge::DepthCorrectionShares(int id, size_t run_begin, size_t line_end) const {
  // The depth along the line cannot be seen from one camera, but the motion
  // across it can: a block that stays put in the camera's image is taken to
  // stay put in depth too, and the depth changes where it moves (a block
  // set down in the line of sight and left there gets its whole descent
  // while it moved, not spread over the time it then lay on the table).
  // Each frame's share is its motion across the line beyond
  // across_line_noise_m; a run with less than min_depth_correction_m of
  // such motion in all is ramped linearly in time instead.
  const size_t n = line_end - run_begin + 1;
  std::vector<double> cumulative(n, 0.0);
  double total = 0;
  const TrackedBlock* previous = run_begin > 0 ? FindBlock(window_[run_begin - 1], id) : nullptr;
  for (size_t i = run_begin; i <= line_end; ++i) {
    const TrackedBlock* b = FindBlock(window_[i], id);
    if (previous != nullptr) {
      const Eigen::Vector3d step = b->position_in_world - previous->position_in_world;
      const Eigen::Vector3d& line = SeenOnALine(*b) ? b->single_camera_line : previous->single_camera_line;
      const double across_m = line.isZero() ? step.norm() : (step - step.dot(line) * line).norm();
      total += std::max(0.0, across_m - options_.across_line_noise_m);
    }
    cumulative[i - run_begin] = total;
    previous = b;
  }
  const double t0 = run_begin > 0 ? window_[run_begin - 1].t_s : window_[0].t_s;
  const double t1 = window_[line_end].t_s;
  for (size_t i = run_begin; i <= line_end; ++i) {
    double& a = cumulative[i - run_begin];
    if (total >= options_.min_depth_correction_m) {
      a /= total;
    } else {
      a = t1 <= t0 ? 1.0 : std::clamp((window_[i].t_s - t0) / (t1 - t0), 0.0, 1.0);
    }
  }
  return cumulative;
}

void StaleGapBridge::LiftOutOfTheTable(WorldState* state) const {
  for (TrackedBlock& b : state->blocks) {
    const Eigen::Vector3d& line = b.single_camera_line;
    const double below_m = 0.5 * b.size_m - b.position_in_world.z();
    if (!SeenOnALine(b) || below_m <= 0 || std::abs(line.z()) < options_.min_line_slope) continue;
    b.position_in_world += (below_m / line.z()) * line;
  }
}

std::optional<WorldState> StaleGapBridge::Push(const WorldState& state) {
  window_.push_back(state);
  LiftOutOfTheTable(&window_.back());
  // Slides first: the depth correction moves one-camera positions along
  // their lines towards the path, which would hide what tells a slide.
  PutOneCameraSlidesOnTheTableEndingAtNewest();
  CorrectOneCameraDepthEndingAtNewest();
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
