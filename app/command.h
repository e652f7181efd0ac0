#pragma once

#include <string>
#include <vector>

namespace heed::app {

// One subcommand of the `heed` executable. Each lives in its own file
// (app/<name>_command.cc) and parses its own arguments, so `heed --help`
// needs nothing but this table and never touches a display.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

const std::vector<Command>& Commands();

// Where the shipped resources (default scenario, shaders) are.
std::string ResourceDir();
// The built-in default demonstration: the paper's first task.
std::string DefaultScenarioPath();

}  // namespace heed::app
