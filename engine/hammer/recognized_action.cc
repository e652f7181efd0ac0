#include "engine/hammer/recognized_action.h"

#include "engine/hammer/primitive.h"

namespace heed {

std::string RecognizedAction::ToString() const { return FormatAction(name, args); }

void SetRunnerUp(const std::map<std::string, double>& readings, RecognizedAction* a) {
  const std::string name = a->ToString();
  const auto own = readings.find(name);
  const double own_value = own == readings.end() ? 0.0 : own->second;
  a->runner_up.clear();
  double best = 0;
  for (const auto& [other, value] : readings) {
    if (other == name || value <= 0) continue;
    if (a->runner_up.empty() || value > best) {
      a->runner_up = other;
      best = value;
    }
  }
  a->margin = own_value - best;
}

}  // namespace heed
