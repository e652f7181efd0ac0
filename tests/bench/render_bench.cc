// Frames rendered per second per camera by the simulated desk's renderer
// (EGL, Mesa llvmpipe here), at the example scenario's 640x480 and at
// 1280x720, with the example's motion blur (6 sub-frame samples over the
// exposure) and without.

#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>

#include "tests/bench/bench_scenario.h"

#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

Scenario BenchScenario(int width_px, int height_px, bool motion_blur) {
  // Same horizontal field of view as the example's 640 px cameras.
  Scenario scenario = ResizedExampleScenario(width_px, height_px, KeepFieldOfView::kHorizontal);
  scenario.imaging.motion_blur = motion_blur;
  return scenario;
}

// One camera's frames from the middle of the demonstration, where the arm
// is moving (a still desk would let the renderer skip the blur samples).
void BM_RenderFrame(benchmark::State& state) {
  const int width_px = static_cast<int>(state.range(0));
  const int height_px = static_cast<int>(state.range(1));
  const bool blur = state.range(2) != 0;
  const Scenario scenario = BenchScenario(width_px, height_px, blur);
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  const int first = demonstrator.frame_count() / 4;
  const int span = demonstrator.frame_count() / 2;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.RenderFrame(0, first + (i++ % span), demonstrator).data);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
  state.SetLabel(renderer.gl_renderer());
}
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"width", "height", "blur"})
    ->Args({640, 480, 1})
    ->Args({640, 480, 0})
    ->Args({1280, 720, 1})
    ->Args({1280, 720, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A single clean render (no blur, no noise) of a moving desk state.
void BM_RenderState(benchmark::State& state) {
  const Scenario scenario = BenchScenario(static_cast<int>(state.range(0)),
                                          static_cast<int>(state.range(1)), false);
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  const DeskState desk = demonstrator.StateAt(0.5 * demonstrator.duration_s());
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderState(0, desk).data);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderState)
    ->ArgNames({"width", "height"})
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace heed
