#pragma once

#include <string>
#include <vector>

// Entry points of the subcommands, one file each.
namespace heed::app {

int RunSimulate(const std::vector<std::string>& args);

}  // namespace heed::app
