#include "engine/pipeline/lagged_recognizer.h"

namespace heed {

LaggedRecognizer::LaggedRecognizer(const StaleGapBridgeOptions& gap_bridge, const HammerOptions& hammer)
    : gap_bridge_(gap_bridge), hammer_(hammer) {}

HammerFrame LaggedRecognizer::Push(const WorldState& world, const RelevanceFrame& relevance) {
  lagged_relevance_.push_back(relevance);
  std::optional<WorldState> lagged = gap_bridge_.Push(world);
  if (!lagged) {
    HammerFrame filling;
    filling.frame = -1;
    return filling;
  }
  HammerFrame out = hammer_.Update(*lagged, lagged_relevance_.front());
  lagged_relevance_.pop_front();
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
