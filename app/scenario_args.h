#pragma once

#include <string>
#include <vector>

namespace heed::app {

// A scenario argument on the command line: a file stands for itself, a
// folder for every .json file in it (sorted by name). Throws
// std::invalid_argument naming a path that is neither.
std::vector<std::string> ExpandScenarioArgument(const std::string& path);

}  // namespace heed::app
