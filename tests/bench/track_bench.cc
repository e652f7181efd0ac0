// Frame pairs per second tracked by Perception (AprilTag in both images,
// table registration, block estimation, ray fusion, tracking) at the example
// scenario's 640x480 and at 1280x720. The frames are rendered once before
// timing from the middle of task 1 (arm and a block moving). "Serial" is the
// one-core figure (both cameras on the calling thread, detector nthreads 1);
// "Parallel" runs one thread per camera as Perception does by default.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "tests/bench/bench_scenario.h"

#include "engine/io/stereo_frame.h"
#include "engine/perception/perception.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

constexpr int kFrames = 16;

Scenario BenchScenario(int width_px, int height_px) {
  // Same vertical field of view as the example's 640x480 cameras, so all
  // four table markers stay in view at 16:9 too.
  return ResizedExampleScenario(width_px, height_px, KeepFieldOfView::kVertical);
}

struct BenchInput {
  Scenario scenario;
  std::vector<StereoFrame> frames;
};

const BenchInput& Input(int width_px, int height_px) {
  static std::vector<std::unique_ptr<BenchInput>> cache;
  for (const auto& c : cache) {
    if (c->scenario.cameras[0].intrinsics.width_px == width_px) return *c;
  }
  auto input = std::make_unique<BenchInput>();
  input->scenario = BenchScenario(width_px, height_px);
  input->frames = RenderClip(input->scenario, FrameAtFraction(input->scenario, 0.25), kFrames);
  cache.push_back(std::move(input));
  return *cache.back();
}

void Track(benchmark::State& state, bool parallel) {
  const BenchInput& input = Input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  PerceptionOptions options;
  options.parallel_cameras = parallel;
  Perception perception(DeskLayoutFromScenario(input.scenario), options);
  size_t i = 0;
  int fused = 0;
  for (auto _ : state) {
    const WorldState world = perception.Process(input.frames[i++ % input.frames.size()]);
    for (const auto& b : world.blocks) fused += b.seen_by == 2;
    benchmark::DoNotOptimize(world);
  }
  state.SetItemsProcessed(state.iterations());  // frame pairs
  state.counters["fused_blocks_per_pair"] =
      benchmark::Counter(static_cast<double>(fused) / state.iterations());
}

void BM_TrackFramePairSerial(benchmark::State& state) { Track(state, false); }
void BM_TrackFramePairParallel(benchmark::State& state) { Track(state, true); }

BENCHMARK(BM_TrackFramePairSerial)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TrackFramePairParallel)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace heed
