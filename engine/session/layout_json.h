#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/perception/desk_layout.h"

namespace heed {

// The whole desk layout a session was recorded with, intrinsics included,
// so a replay needs nothing outside the session folder:
//   {"markers": [{"tag", "center": [x, y], "size"}], "blocks": [{"id", "size",
//    "tags": [{"tag", "face", "size"}]}], "cameras": [{"name", "width",
//    "height", "fx", "fy", "cx", "cy", "distortion": [5]}] x2}
// Numbers round-trip exactly (nlohmann_json writes shortest exact doubles).
nlohmann::json DeskLayoutToJson(const DeskLayout& layout);
// Reads it back and validates; the message names `source` and the key.
Status DeskLayoutFromJson(const nlohmann::json& j, const std::string& source, DeskLayout* layout);

}  // namespace heed
