#include "engine/pipeline/lagged_recognizer.h"

#include <algorithm>

#include "engine/core/cpu_clock.h"

namespace heed {

LaggedRecognizer::LaggedRecognizer(const StaleGapBridgeOptions& gap_bridge, const HammerOptions& hammer)
    : gap_bridge_(gap_bridge), hammer_(hammer) {}

HammerFrame LaggedRecognizer::UpdateOldest(const WorldState& lagged) {
  std::set<int> ahead;
  for (const auto& [id, count] : relevant_ahead_counts_) {
    if (count > 0) ahead.insert(id);
  }
  HammerFrame out = hammer_.Update(lagged, lagged_relevance_.front(), ahead);
  evidence_.Add(lagged, lagged_relevance_.front());
  for (int id : lagged_relevance_.front().relevant) --relevant_ahead_counts_[id];
  lagged_relevance_.pop_front();
  return out;
}

HammerFrame LaggedRecognizer::Push(const WorldState& world, const RelevanceFrame& relevance) {
  lagged_relevance_.push_back(relevance);
  for (int id : relevance.relevant) ++relevant_ahead_counts_[id];
  for (const auto& [id, trv] : relevance.trv) peak_trv_[id] = std::max(peak_trv_[id], trv);
  const double start_s = ThreadCpuSeconds();
  std::optional<WorldState> lagged = gap_bridge_.Push(world);
  const double hammer_start_s = ThreadCpuSeconds();
  last_bridge_cpu_s_ = hammer_start_s - start_s;
  last_hammer_cpu_s_ = 0;
  if (!lagged) {
    HammerFrame filling;
    filling.frame = -1;
    return filling;
  }
  HammerFrame out = UpdateOldest(*lagged);
  last_hammer_cpu_s_ = ThreadCpuSeconds() - hammer_start_s;
  return out;
}

void LaggedRecognizer::Finish() {
  if (finished_) return;
  for (const WorldState& lagged : gap_bridge_.Flush()) {
    flushed_.push_back(UpdateOldest(lagged));
  }
  hammer_.Finish();
  finished_ = true;
}

}  // namespace heed
