#include "app/scenario_args.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace heed::app {

std::vector<std::string> ExpandScenarioArgument(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {path};
  if (!fs::is_directory(path, ec)) {
    throw std::invalid_argument(path + ": no such scenario file or folder");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(path, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path().string());
  }
  if (ec) throw std::invalid_argument(path + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument(path + ": the folder holds no .json scenario");
  return files;
}

}  // namespace heed::app
