#pragma once

#include <nlohmann/json.hpp>

#include "engine/relevance/relevance_frame.h"

namespace heed {

// The relevance output of one frame as JSON, for session logs and the eval
// report: {"frame": 12, "t_s": 0.4, "trv": {"1": 0.7, ...}, "relevant": [1, 4],
// "registered": [4], "shaking": [], "shake_start_frame": {}, "shakes_recognised": [],
// "new_registrations": [{"block": 4, "frame": 12, "t_s": 0.4}]}.
nlohmann::json RelevanceFrameToJson(const RelevanceFrame& frame);

}  // namespace heed
