#pragma once

// The scenario the benchmarks render: the shared task-1 example with its
// cameras resized, the focal length scaled so one field of view stays.

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/stereo_frame.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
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

// `count` consecutive frame pairs of the scenario from frame `first`,
// rendered once before timing.
inline std::vector<StereoFrame> RenderClip(const Scenario& scenario, int first, int count) {
  Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  std::vector<StereoFrame> frames;
  for (int i = 0; i < count; ++i) {
    StereoFrame f;
    f.index = first + i;
    f.t_s = {f.index / scenario.fps, f.index / scenario.fps};
    for (int c = 0; c < 2; ++c) f.image[c] = renderer.RenderFrame(c, f.index, demonstrator);
    frames.push_back(f);
  }
  return frames;
}

// The frame `fraction` of the way through the demonstration.
inline int FrameAtFraction(const Scenario& scenario, double fraction) {
  return static_cast<int>(Demonstrator(scenario).frame_count() * fraction);
}

}  // namespace heed
