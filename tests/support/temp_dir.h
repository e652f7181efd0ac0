#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace heed::testing {

// A fresh, empty directory of this test process, <temp>/heed_NAME_<pid>:
// whatever a previous run left there is removed first. Tests running in
// parallel (ctest -j) are separate processes, so they never share one.
inline std::string FreshTempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("heed_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace heed::testing
