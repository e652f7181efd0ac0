#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/sim/scenario.h"

namespace heed {

// Options of `heed bench`: the whole pipeline and the plain approach on the
// same rendered frames, in one process, so their ratio holds on a shared,
// noisy machine (issue 11).
struct ThroughputBenchOptions {
  // Frame pairs run of each scenario, from its first frame (0 = all).
  // Default 300 (10 s at 30 fps: the table registration, the first reach
  // and carry).
  int frames = 300;
  // 1 runs every stage on the calling thread, OpenCV's thread pool off
  // (cv::setNumThreads(1) for the run), and the figures are CPU time of that
  // thread (one core). 2 or more run each camera on its own thread
  // (heed's default and, likewise, the plain approach's) and the figures are
  // wall-clock time. Default 1.
  int threads = 1;
  bool Check(std::string* error) const;
};

// Median and 95th percentile of one stage, milliseconds per frame pair.
struct StageStats {
  double median_ms = 0;
  double p95_ms = 0;
  // The mean sets the throughput: a rare costly frame (a whole-frame tag
  // search) barely moves the median.
  double mean_ms = 0;
};

// One resolution's figures.
struct ResolutionBench {
  int width_px = 0;
  int height_px = 0;
  int pairs = 0;
  // render, tag_detection, pose_fusion, tracking, flow, saliency, trv,
  // bridge, hammer, total (the whole Pipeline::Process); render is wall
  // time (llvmpipe draws on its own threads), the others CPU time of the
  // thread that ran them.
  std::map<std::string, StageStats> stages;
  // The plain approach: full-frame AprilTag at quad_decimate 1 and DIS FAST
  // flow on both cameras (tag_detection, flow, total).
  std::map<std::string, StageStats> plain_stages;
  // How heed searched each camera's tags, camera-frames per kind
  // (TagSearchName): what the tag_detection figures are made of.
  std::map<std::string, int> tag_searches;
  double heed_pairs_per_s = 0;
  double plain_pairs_per_s = 0;
  // Peak resident memory of the process so far, MB (getrusage).
  double peak_rss_mb = 0;
};

// A scenario with both cameras resized to width x height, the focal length
// scaled so the vertical field of view stays (the desk stays in view at
// 16:9).
Scenario ResizedScenario(const Scenario& scenario, int width_px, int height_px);

// Renders the scenarios at the given resolution and runs each frame pair
// through a heed Pipeline and through the plain approach, one after the
// other, timing both. Throws std::runtime_error when a scenario cannot be
// rendered (the EGL reason).
ResolutionBench RunThroughputBench(const std::vector<Scenario>& scenarios, int width_px, int height_px,
                                   const ThroughputBenchOptions& options);

// {"stages": {...}, "plain_stages": {...}, "pairs_per_s": {"heed", "plain"},
//  "ratio", "peak_rss_mb", "pairs", "tag_searches"}
nlohmann::json ResolutionBenchToJson(const ResolutionBench& bench);

}  // namespace heed
