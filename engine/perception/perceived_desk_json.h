#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/perception/perceived_desk.h"

namespace heed {

// A perceived desk as `heed recognize --json` writes it (its "desks" field,
// engine/pipeline/recognition_json.h): [{"block": 1, "frame": 12,
// "position": [x, y, z]}, ...], metres in the table frame.
nlohmann::json PerceivedDeskToJson(const PerceivedDesk& desk);

// Reads it back; false with `*error` naming the JSON path under `path` and
// what was expected.
bool PerceivedDeskFromJson(const nlohmann::json& j, const std::string& path, PerceivedDesk* desk,
                           std::string* error);

}  // namespace heed
