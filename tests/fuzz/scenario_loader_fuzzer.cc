// libFuzzer target: the scenario loader (engine/sim/scenario_loader.cc).
// Any text must give either a validated scenario or a message; never a
// crash, an uncaught exception, a hang or undefined behaviour.

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/sim/scenario.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const heed::ScenarioLoadResult r = heed::ParseScenario(text, "fuzz.json");
  heed::fuzz::RequireMessageOnError(r.status, "ParseScenario");
  return 0;
}
