#pragma once

#include <stdexcept>
#include <string>

#include "engine/sim/scenario.h"

namespace heed::testing {

// The scenario file at `path`, for a test that cannot go on without it:
// one that does not load throws with the loader's message (file, JSON path,
// what was expected), which GoogleTest reports as the test's failure.
inline Scenario LoadScenarioOrThrow(const std::string& path) {
  ScenarioLoadResult loaded = LoadScenarioFile(path);
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  return loaded.scenario;
}

}  // namespace heed::testing
