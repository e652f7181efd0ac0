#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"

namespace heed {

// The development set: both tasks of the paper (section IV-A) performed by
// five demonstrator personas that differ the way people do, five
// repetitions each, on desks that vary in layout, tag ids, block sizes,
// camera poses and noise, with mirrored desks and desks with extra blocks
// that are never touched. Deterministic from `seed`: the same seed gives the
// same files, byte for byte.
struct DevsetOptions {
  // Base seed; every scenario's own seed and variation derive from it.
  long long seed = 2009;
  // Repetitions per (task, persona); the paper had five per person.
  int repetitions = 5;
  bool Check(std::string* error) const;
};

struct DevsetScenario {
  std::string file_name;  // e.g. "task1-fast-r1.json"
  nlohmann::json scenario;  // a heed-scenario/1 document
};

// The five personas, by name, in generation order.
const std::vector<std::string>& DevsetPersonaNames();

std::vector<DevsetScenario> GenerateDevset(const DevsetOptions& options);

// Writes every scenario of the set into `dir` (created if missing), each file
// written whole or not at all.
Status WriteDevset(const std::vector<DevsetScenario>& set, const std::string& dir);

}  // namespace heed
