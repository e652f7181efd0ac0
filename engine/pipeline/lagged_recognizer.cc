#include "engine/pipeline/lagged_recognizer.h"

#include "engine/core/cpu_clock.h"

namespace heed {

LaggedRecognizer::LaggedRecognizer(const StaleGapBridgeOptions& gap_bridge, const HammerOptions& hammer)
    : gap_bridge_(gap_bridge), hammer_(hammer) {}

HammerFrame LaggedRecognizer::Push(const WorldState& world, const RelevanceFrame& relevance) {
  lagged_relevance_.push_back(relevance);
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
  HammerFrame out = hammer_.Update(*lagged, lagged_relevance_.front());
  lagged_relevance_.pop_front();
  last_hammer_cpu_s_ = ThreadCpuSeconds() - hammer_start_s;
  return out;
}

void LaggedRecognizer::Finish() {
  if (finished_) return;
  for (const WorldState& lagged : gap_bridge_.Flush()) {
    flushed_.push_back(hammer_.Update(lagged, lagged_relevance_.front()));
    lagged_relevance_.pop_front();
  }
  hammer_.Finish();
  finished_ = true;
}

}  // namespace heed
