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
  // The distraction part instead (issue 14, resources/devset-distraction):
  // the same desks, persons and scripts, each with two or three
  // distractions (shared/spec/scenario.md): bumps of untouched blocks and
  // of task blocks between steps, and a bystander's arm crossing the row of
  // blocks while the demonstrator waits. Names end in "-distract".
  bool distraction = false;
  bool Check(std::string* error) const;
};

struct DevsetScenario {
  std::string file_name;    // "task<1|2>-<persona>-r<repetition>.json"
  nlohmann::json scenario;  // a heed-scenario/1 document
};

// The five personas, by name, in generation order.
const std::vector<std::string>& DevsetPersonaNames();

// Throws std::runtime_error if a distraction cannot be placed on a desk
// (which the generator's retries make practically impossible; it would be
// a bug, not bad input).
std::vector<DevsetScenario> GenerateDevset(const DevsetOptions& options);

// Writes every scenario of the set into `dir` (created if missing), each file
// written whole or not at all.
Status WriteDevset(const std::vector<DevsetScenario>& set, const std::string& dir);

}  // namespace heed
