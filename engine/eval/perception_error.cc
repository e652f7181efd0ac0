#include "engine/eval/perception_error.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/sim/demonstrator.h"
#include "engine/sim/scene_events.h"
#include "engine/sim/truth_writer.h"

namespace heed {

namespace {

PerceptionErrorGroup GroupOf(std::vector<double> errors_mm) {
  PerceptionErrorGroup g;
  g.samples = static_cast<int>(errors_mm.size());
  if (errors_mm.empty()) return g;
  std::sort(errors_mm.begin(), errors_mm.end());
  // Nearest-rank quantiles: a figure that is one of the measured errors.
  auto quantile = [&](double q) {
    const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(errors_mm.size())));
    return errors_mm[std::min(errors_mm.size() - 1, rank == 0 ? 0 : rank - 1)];
  };
  g.median_mm = quantile(0.5);
  g.p95_mm = quantile(0.95);
  g.max_mm = errors_mm.back();
  return g;
}

nlohmann::json GroupToJson(const PerceptionErrorGroup& g) {
  return {{"samples", g.samples}, {"median_mm", g.median_mm}, {"p95_mm", g.p95_mm}, {"max_mm", g.max_mm}};
}

}  // namespace

// The second after a knock ends in which a camera may still be settling and
// re-registering; outside it a knocked camera must not move the blocks.
constexpr double kAfterKnockS = 1.0;

struct PerceptionErrorMeter::Impl {
  Truth truth;
  std::set<int> touched;  // held or bumped at some frame
  std::vector<CameraKnockSeen> knocks;
  std::vector<double> untouched_mm;
  std::vector<double> untouched_outside_knocks_mm;
  std::vector<double> moving_mm;
  std::vector<double> all_mm;
  long long known = 0;    // block-frames after the block was first seen
  long long current = 0;  // of those, with a current estimate
};

PerceptionErrorMeter::PerceptionErrorMeter(const Scenario& scenario) : impl_(std::make_unique<Impl>()) {
  const Demonstrator demonstrator(scenario);
  impl_->truth = MakeTruth(scenario, demonstrator);
  for (const TruthFrame& f : impl_->truth.frames) {
    for (const TruthBlock& b : f.blocks) {
      if (b.held || b.bumped) impl_->touched.insert(b.id);
    }
  }
  // The events' "at" counts from the script's first motion, as the
  // simulator's webcam rig places them.
  const auto& steps = demonstrator.step_timings();
  const SceneEvents events(scenario, steps.empty() ? 0.0 : steps.front().begin_s);
  for (const SceneEvents::Window& w : events.windows()) {
    if (w.kind != EventSpec::Kind::kCameraBump) continue;
    CameraKnockSeen k;
    k.camera = w.camera;
    k.begin_s = w.begin_s;
    k.end_s = w.end_s;
    impl_->knocks.push_back(k);
  }
}

PerceptionErrorMeter::~PerceptionErrorMeter() = default;

void PerceptionErrorMeter::Add(const WorldState& world) {
  if (world.frame < 0 || world.frame >= static_cast<int>(impl_->truth.frames.size())) return;
  const TruthFrame& truth = impl_->truth.frames[static_cast<size_t>(world.frame)];
  bool near_knock = false;
  for (CameraKnockSeen& k : impl_->knocks) {
    if (truth.t_s < k.begin_s) continue;
    near_knock = near_knock || truth.t_s <= k.end_s + kAfterKnockS;
    const size_t c = static_cast<size_t>(k.camera);
    if (k.seen_moving_s < 0 && world.camera_moving[c]) k.seen_moving_s = truth.t_s;
    if (k.reregistered_s < 0 && world.camera_reregistered[c]) k.reregistered_s = truth.t_s;
  }
  for (const TrackedBlock& b : world.blocks) {
    if (!b.ever_seen) continue;
    const auto it = std::find_if(truth.blocks.begin(), truth.blocks.end(),
                                 [&](const TruthBlock& t) { return t.id == b.id; });
    if (it == truth.blocks.end()) continue;
    ++impl_->known;
    if (b.stale) continue;
    ++impl_->current;
    const double mm = (b.position_in_world - it->position_in_world).norm() * 1e3;
    impl_->all_mm.push_back(mm);
    if (impl_->touched.count(b.id) == 0) {
      impl_->untouched_mm.push_back(mm);
      if (!near_knock) impl_->untouched_outside_knocks_mm.push_back(mm);
    }
    if (it->held || it->bumped) impl_->moving_mm.push_back(mm);
  }
}

PerceptionError PerceptionErrorMeter::Result() const {
  PerceptionError e;
  e.untouched = GroupOf(impl_->untouched_mm);
  e.untouched_outside_knocks = GroupOf(impl_->untouched_outside_knocks_mm);
  e.moving = GroupOf(impl_->moving_mm);
  e.all = GroupOf(impl_->all_mm);
  e.current_fraction =
      impl_->known == 0 ? 0.0 : static_cast<double>(impl_->current) / static_cast<double>(impl_->known);
  e.knocks = impl_->knocks;
  return e;
}

nlohmann::json PerceptionErrorToJson(const PerceptionError& error) {
  nlohmann::json j = {{"untouched", GroupToJson(error.untouched)},
                      {"moving", GroupToJson(error.moving)},
                      {"all", GroupToJson(error.all)},
                      {"current_fraction", error.current_fraction}};
  if (!error.knocks.empty()) {
    j["untouched_outside_knocks"] = GroupToJson(error.untouched_outside_knocks);
    j["knocks"] = nlohmann::json::array();
    for (const CameraKnockSeen& k : error.knocks) {
      nlohmann::json e = {{"camera", k.camera}, {"begin_s", k.begin_s}, {"end_s", k.end_s}};
      // null: perception never saw the camera move, or never re-registered it.
      e["seen_moving_s"] = k.seen_moving_s < 0 ? nlohmann::json(nullptr) : nlohmann::json(k.seen_moving_s);
      e["reregistered_s"] = k.reregistered_s < 0 ? nlohmann::json(nullptr) : nlohmann::json(k.reregistered_s);
      j["knocks"].push_back(e);
    }
  }
  return j;
}

}  // namespace heed
