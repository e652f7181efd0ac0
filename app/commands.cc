#include <cstdlib>

#include "app/command.h"
#include "app/command_list.h"

namespace heed::app {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"simulate", "render a scenario into two camera streams and truth.json", RunSimulate},
  };
  return commands;
}

std::string ResourceDir() {
  if (const char* env = std::getenv("HEED_RESOURCE_DIR")) return env;
  return HEED_RESOURCE_DIR;
}

std::string DefaultScenarioPath() { return ResourceDir() + "/scenarios/task1-example.json"; }

}  // namespace heed::app
