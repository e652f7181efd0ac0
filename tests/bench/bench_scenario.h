#pragma once

// The scenario the benchmarks render: the shared task-1 example with its
// cameras resized, the focal length scaled so one field of view stays.

#include <stdexcept>
#include <string>

#include "engine/sim/scenario.h"

namespace heed {

enum class KeepFieldOfView { kHorizontal, kVertical };

inline Scenario ResizedExampleScenario(int width_px, int height_px, KeepFieldOfView keep) {
  const std::string path = std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json";
  ScenarioLoadResult loaded = LoadScenarioFile(path);
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  Scenario scenario = loaded.scenario;
  for (auto& camera : scenario.cameras) {
    const double scale = keep == KeepFieldOfView::kHorizontal
                             ? width_px / static_cast<double>(camera.intrinsics.width_px)
                             : height_px / static_cast<double>(camera.intrinsics.height_px);
    camera.intrinsics.fx *= scale;
    camera.intrinsics.fy *= scale;
    camera.intrinsics.width_px = width_px;
    camera.intrinsics.height_px = height_px;
    camera.intrinsics.cx = 0.5 * width_px;
    camera.intrinsics.cy = 0.5 * height_px;
  }
  return scenario;
}

}  // namespace heed
