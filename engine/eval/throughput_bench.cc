#include "engine/eval/throughput_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/core/cpu_clock.h"
#include "engine/core/options_check.h"
#include "engine/perception/tag_detector.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"

namespace heed {

bool ThroughputBenchOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (frames < 0) return *error = "frames must be >= 0", false;
  if (threads < 1 || threads > 64) return *error = "threads must be from 1 to 64", false;
  return true;
}

Scenario ResizedScenario(const Scenario& scenario, int width_px, int height_px) {
  Scenario out = scenario;
  for (auto& camera : out.cameras) {
    const double scale = height_px / static_cast<double>(camera.intrinsics.height_px);
    camera.intrinsics.fx *= scale;
    camera.intrinsics.fy *= scale;
    camera.intrinsics.cx =
        camera.intrinsics.cx * scale + 0.5 * (width_px - camera.intrinsics.width_px * scale);
    camera.intrinsics.cy *= scale;
    camera.intrinsics.width_px = width_px;
    camera.intrinsics.height_px = height_px;
  }
  return out;
}

namespace {

// The baseline of issue 11: what a straightforward implementation does per
// frame pair, full-frame tag detection and dense flow in both images.
class PlainApproach {
 public:
  PlainApproach() {
    for (int c = 0; c < 2; ++c) {
      detectors_[c] = std::make_unique<TagDetector>(TagDetectorOptions{});  // quad_decimate 1
      flows_[c] = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_FAST);
    }
  }

  // Both cameras; per camera the CPU seconds of detection and of flow.
  void Process(const StereoFrame& frame, bool parallel, std::array<double, 2>* detect_s,
               std::array<double, 2>* flow_s) {
    auto camera = [&](int c) {
      const double start_s = ThreadCpuSeconds();
      tags_[c] = detectors_[c]->Detect(frame.image[c]);
      const double flow_start_s = ThreadCpuSeconds();
      cv::cvtColor(frame.image[c], gray_[c], cv::COLOR_BGR2GRAY);
      if (!previous_[c].empty()) flows_[c]->calc(previous_[c], gray_[c], flow_[c]);
      std::swap(previous_[c], gray_[c]);
      (*detect_s)[c] = flow_start_s - start_s;
      (*flow_s)[c] = ThreadCpuSeconds() - flow_start_s;
    };
    if (parallel) {
      std::thread right(camera, 1);
      camera(0);
      right.join();
    } else {
      camera(0);
      camera(1);
    }
  }

 private:
  std::array<std::unique_ptr<TagDetector>, 2> detectors_;
  std::array<cv::Ptr<cv::DISOpticalFlow>, 2> flows_;
  std::array<std::vector<TagDetection>, 2> tags_;
  std::array<cv::Mat, 2> gray_, previous_, flow_;
};

StageStats Stats(std::vector<double> seconds) {
  StageStats s;
  if (seconds.empty()) return s;
  std::sort(seconds.begin(), seconds.end());
  auto at = [&](double q) { return 1e3 * seconds[static_cast<size_t>(q * (seconds.size() - 1) + 0.5)]; };
  s.median_ms = at(0.5);
  s.p95_ms = at(0.95);
  double sum = 0;
  for (double v : seconds) sum += v;
  s.mean_ms = 1e3 * sum / static_cast<double>(seconds.size());
  return s;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

// One core means OpenCV's own thread pool too: DIS, resize and the blurs
// split their work over it, and the CPU clock of this thread would not see
// the other threads' part. Sequential for the bench's duration, restored
// after (also when a scenario throws).
class OpenCvThreadsFor {
 public:
  explicit OpenCvThreadsFor(bool sequential) : previous_(cv::getNumThreads()), changed_(sequential) {
    if (changed_) cv::setNumThreads(1);
  }
  ~OpenCvThreadsFor() {
    if (changed_) cv::setNumThreads(previous_);
  }
  OpenCvThreadsFor(const OpenCvThreadsFor&) = delete;
  OpenCvThreadsFor& operator=(const OpenCvThreadsFor&) = delete;

 private:
  int previous_;
  bool changed_;
};

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ResolutionBench RunThroughputBench(const std::vector<Scenario>& scenarios, int width_px, int height_px,
                                   const ThroughputBenchOptions& options) {
  CheckOptionsOrThrow(options, "ThroughputBenchOptions");
  const bool parallel = options.threads > 1;
  const OpenCvThreadsFor opencv_threads(!parallel);
  // One core: CPU time of this thread (every stage runs on it); threads:
  // wall time, the only clock that sees the other threads' work overlap.
  auto now = [parallel] { return parallel ? WallSeconds() : ThreadCpuSeconds(); };
  ResolutionBench bench;
  bench.width_px = width_px;
  bench.height_px = height_px;
  std::map<std::string, std::vector<double>> heed, plain;
  double heed_s = 0, plain_s = 0;
  PipelineOptions pipeline_options;
  pipeline_options.parallel = parallel;
  pipeline_options.perception.parallel_cameras = parallel;
  pipeline_options.keep_saliency = false;
  for (const Scenario& original : scenarios) {
    const Scenario scenario = ResizedScenario(original, width_px, height_px);
    SimulatorSource source(scenario);
    if (source.status().failed())
      throw std::runtime_error(source.description() + ": " + source.status().message);
    Pipeline pipeline(DeskLayoutFromScenario(scenario), pipeline_options);
    PlainApproach baseline;
    StereoFrame frame;
    for (int i = 0; options.frames == 0 || i < options.frames; ++i) {
      const double render_start_s = WallSeconds();
      if (!source.Next(&frame)) break;
      heed["render"].push_back(WallSeconds() - render_start_s);

      double start_s = now();
      pipeline.Process(frame);
      double took_s = now() - start_s;
      heed_s += took_s;
      heed["total"].push_back(took_s);
      const PipelineStageTimes& t = pipeline.last_stage_times();
      heed["tag_detection"].push_back(t.tag_detection_s);
      heed["pose_fusion"].push_back(t.pose_fusion_s);
      heed["tracking"].push_back(t.tracking_s);
      heed["flow"].push_back(t.flow_s);
      heed["saliency"].push_back(t.saliency_s);
      heed["trv"].push_back(t.trv_s);
      heed["bridge"].push_back(t.bridge_s);
      heed["hammer"].push_back(t.hammer_s);
      for (TagSearch search : pipeline.perception().diagnostics().tag_search)
        ++bench.tag_searches[TagSearchName(search)];

      std::array<double, 2> detect{0, 0}, flow{0, 0};
      start_s = now();
      baseline.Process(frame, parallel, &detect, &flow);
      took_s = now() - start_s;
      plain_s += took_s;
      plain["total"].push_back(took_s);
      plain["tag_detection"].push_back(detect[0] + detect[1]);
      plain["flow"].push_back(flow[0] + flow[1]);
      ++bench.pairs;
    }
    if (source.status().failed())
      throw std::runtime_error(source.description() + ": " + source.status().message);
    pipeline.Finish();
  }
  for (auto& [name, values] : heed) bench.stages[name] = Stats(values);
  for (auto& [name, values] : plain) bench.plain_stages[name] = Stats(values);
  bench.heed_pairs_per_s = heed_s > 0 ? bench.pairs / heed_s : 0;
  bench.plain_pairs_per_s = plain_s > 0 ? bench.pairs / plain_s : 0;
  bench.peak_rss_mb = PeakRssMb();
  return bench;
}

nlohmann::json ResolutionBenchToJson(const ResolutionBench& bench) {
  auto stages = [](const std::map<std::string, StageStats>& m) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, s] : m) {
      j[name] = {{"median_ms", s.median_ms}, {"p95_ms", s.p95_ms}, {"mean_ms", s.mean_ms}};
    }
    return j;
  };
  return {{"stages", stages(bench.stages)},
          {"plain_stages", stages(bench.plain_stages)},
          {"pairs_per_s", {{"heed", bench.heed_pairs_per_s}, {"plain", bench.plain_pairs_per_s}}},
          {"ratio", bench.plain_pairs_per_s > 0 ? bench.heed_pairs_per_s / bench.plain_pairs_per_s : 0.0},
          {"peak_rss_mb", bench.peak_rss_mb},
          {"pairs", bench.pairs},
          {"tag_searches", bench.tag_searches}};
}

}  // namespace heed
