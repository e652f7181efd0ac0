#include "engine/eval/perception_error.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/sim/demonstrator.h"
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

struct PerceptionErrorMeter::Impl {
  Truth truth;
  std::set<int> touched;  // held or bumped at some frame
  std::vector<double> untouched_mm;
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
}

PerceptionErrorMeter::~PerceptionErrorMeter() = default;

void PerceptionErrorMeter::Add(const WorldState& world) {
  if (world.frame < 0 || world.frame >= static_cast<int>(impl_->truth.frames.size())) return;
  const TruthFrame& truth = impl_->truth.frames[static_cast<size_t>(world.frame)];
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
    if (impl_->touched.count(b.id) == 0) impl_->untouched_mm.push_back(mm);
    if (it->held || it->bumped) impl_->moving_mm.push_back(mm);
  }
}

PerceptionError PerceptionErrorMeter::Result() const {
  PerceptionError e;
  e.untouched = GroupOf(impl_->untouched_mm);
  e.moving = GroupOf(impl_->moving_mm);
  e.all = GroupOf(impl_->all_mm);
  e.current_fraction =
      impl_->known == 0 ? 0.0 : static_cast<double>(impl_->current) / static_cast<double>(impl_->known);
  return e;
}

nlohmann::json PerceptionErrorToJson(const PerceptionError& error) {
  return {{"untouched", GroupToJson(error.untouched)},
          {"moving", GroupToJson(error.moving)},
          {"all", GroupToJson(error.all)},
          {"current_fraction", error.current_fraction}};
}

}  // namespace heed
