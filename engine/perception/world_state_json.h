#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/perception/world_state.h"

namespace heed {

// One frame of `heed track --json`: {"frame", "t", "blocks": [{"id", "size",
// "position": [x, y, z], "seen_by", "stale"}]} plus "velocity" per block
// (position and velocity null while the block was never seen).
// Later stages add their own keys to the returned object (e.g. "relevance").
nlohmann::json WorldStateToJson(const WorldState& state);

// Writes `document` to `path` atomically: into path + ".tmp", then renamed
// over `path`, so a reader never sees half a file.
Status WriteJsonFileAtomically(const nlohmann::json& document, const std::string& path);

}  // namespace heed
