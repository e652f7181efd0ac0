#pragma once

#include <nlohmann/json.hpp>

#include "engine/hammer/hammer.h"

namespace heed {

// One recognised action as JSON, the one writer of these keys: name, args,
// begin, end, lead, confidence (eq. 2 peak), conf_ratio (eq. 3), runner_up,
// margin, implied. `heed recognize --json` (RecognitionSummaryToJson) and the
// review journal (engine/task) both write actions with it.
nlohmann::json RecognizedActionToJson(const RecognizedAction& action);

}  // namespace heed
