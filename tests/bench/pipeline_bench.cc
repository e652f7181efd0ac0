// End-to-end frame pairs per second of the whole recognition pipeline
// (Pipeline::Process: AprilTag perception in both images, DIS flow and
// Itti-Koch motion saliency in both, TRV and shake detection, the stale-gap
// bridge and HAMMER) at the example scenario's 640x480. The frames are
// rendered once before timing: 120 consecutive frames from the middle of
// task 1 (the arm carrying block 1), fed in order, so flow, tracking and
// recognition see a real demonstration. "OneCore" runs every stage on the
// calling thread; "Parallel" is the default (one thread per camera for
// tags and for saliency).

#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "tests/bench/bench_scenario.h"

#include "engine/io/stereo_frame.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"

namespace heed {
namespace {

constexpr int kFrames = 120;

struct BenchInput {
  Scenario scenario;
  std::vector<StereoFrame> frames;
};

const BenchInput& Input() {
  static std::unique_ptr<BenchInput> input;
  if (input) return *input;
  input = std::make_unique<BenchInput>();
  input->scenario = ResizedExampleScenario(640, 480, KeepFieldOfView::kHorizontal);
  input->frames = RenderClip(input->scenario, FrameAtFraction(input->scenario, 0.125), kFrames);
  return *input;
}

void RunPipeline(benchmark::State& state, bool parallel) {
  const BenchInput& input = Input();
  PipelineOptions options;
  options.parallel = parallel;
  options.perception.parallel_cameras = parallel;
  options.keep_saliency = false;
  for (auto _ : state) {
    // One pass over the clip with a fresh pipeline, as a recording would.
    Pipeline pipeline(DeskLayoutFromScenario(input.scenario), options);
    for (const StereoFrame& f : input.frames) benchmark::DoNotOptimize(pipeline.Process(f));
    benchmark::DoNotOptimize(pipeline.Finish());
  }
  state.SetItemsProcessed(state.iterations() * kFrames);  // frame pairs
}

void BM_PipelineOneCore(benchmark::State& state) { RunPipeline(state, false); }
void BM_PipelineParallel(benchmark::State& state) { RunPipeline(state, true); }

BENCHMARK(BM_PipelineOneCore)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_PipelineParallel)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
}  // namespace heed
