#pragma once

#include <nlohmann/json.hpp>

#include "engine/pipeline/pipeline.h"

namespace heed {

// The result of `heed recognize --json`:
// {"script": ["moveUp(1)", ...], "actions": [{"name": "moveUp", "args": [1],
//  "begin": 12, "end": 40, "lead": 20, "confidence": 57, "conf_ratio": 1.6,
//  "runner_up": "moveLeft(1)", "margin": 41, "implied": false}, ...],
//  "registered": [4], "registrations": [{"block": 4, "frame": 30, "t": 1.0}],
//  "frames": 787}
nlohmann::json RecognitionSummaryToJson(const RecognitionSummary& summary);

}  // namespace heed
