#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "app/command.h"
#include "app/command_list.h"
#include "app/option_values.h"
#include "app/scenario_args.h"
#include "engine/eval/throughput_bench.h"
#include "engine/perception/world_state_json.h"
#include "engine/sim/scenario.h"

namespace heed::app {
namespace {

void PrintBenchHelp() {
  std::printf(
      "usage: heed bench [SCENARIO...] [--json OUT] [--threads N] [--frames N]\n"
      "                  [--resolutions WxH,WxH]\n\n"
      "Renders the scenarios (default: the built-in examples in %s/scenarios)\n"
      "and runs every frame pair through the whole pipeline (pixels to recognised\n"
      "actions) and through the plain approach (full-frame AprilTag at\n"
      "quad_decimate 1 and DIS FAST flow on both cameras), one after the other in\n"
      "this process, so the ratio between them holds on a busy machine. Prints per\n"
      "stage the median and 95th percentile per frame pair, frame pairs per second\n"
      "of both, their ratio and the peak memory.\n\n"
      "  --json OUT        also write {\"resolutions\": {\"640x480\": {...}, ...}}\n"
      "  --threads N       1 (default): every stage on one thread, CPU time of that\n"
      "                    thread; 2 or more: each camera on its own thread, wall time\n"
      "  --frames N        frame pairs of each scenario, from its start (default 300,\n"
      "                    0 = all)\n"
      "  --resolutions L   comma-separated WxH (default 640x480,1280x720)\n"
      "Render times are wall-clock (llvmpipe draws on its own threads).\n",
      ResourceDir().c_str());
}

bool ParseResolutions(const std::string& text, std::vector<std::pair<int, int>>* out) {
  out->clear();
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(item.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 ||
        h > 8192) {
      return false;
    }
    out->emplace_back(w, h);
    start = comma + 1;
  }
  return !out->empty();
}

void PrintStages(const char* who, const std::map<std::string, StageStats>& stages) {
  static const char* kOrder[] = {"render",   "tag_detection", "pose_fusion", "tracking", "flow",
                                 "saliency", "trv",           "bridge",      "hammer",   "total"};
  std::printf("  %-6s", who);
  for (const char* name : kOrder) {
    const auto it = stages.find(name);
    if (it != stages.end()) {
      std::printf(" %s %.2f/%.2f/%.2f", name, it->second.median_ms, it->second.p95_ms, it->second.mean_ms);
    }
  }
  std::printf("  (ms median/p95/mean per pair)\n");
}

}  // namespace

int RunBench(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string json_path;
  std::vector<std::pair<int, int>> resolutions = {{640, 480}, {1280, 720}};
  ThroughputBenchOptions options;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintBenchHelp();
      return 0;
    } else if (a == "--json") {
      json_path = in.Value();
    } else if (a == "--threads") {
      options.threads = static_cast<int>(WholeNumberOption(a, in.Value(), 1, 256));
    } else if (a == "--frames") {
      options.frames = static_cast<int>(WholeNumberOption(a, in.Value(), 0, 1000000));
    } else if (a == "--resolutions") {
      const std::string text = in.Value();
      if (!ParseResolutions(text, &resolutions)) {
        std::fprintf(stderr, "heed bench: --resolutions '%s': expected WxH[,WxH...]\n", text.c_str());
        return 2;
      }
    } else if (!a.empty() && a[0] == '-') {
      return UnknownOption("bench", a);
    } else {
      for (const auto& f : ExpandScenarioArgument(a)) files.push_back(f);
    }
  }
  std::string error;
  if (!options.Check(&error)) {
    std::fprintf(stderr, "heed bench: %s\n", error.c_str());
    return 2;
  }
  if (files.empty()) files = ExpandScenarioArgument(ResourceDir() + "/scenarios");
  std::vector<Scenario> scenarios;
  for (const std::string& f : files) {
    ScenarioLoadResult loaded = LoadScenarioFile(f);
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed bench: %s\n", loaded.status.message().c_str());
      return 2;
    }
    scenarios.push_back(std::move(loaded.scenario));
  }
  if (!json_path.empty()) {
    // Checked before minutes of rendering, not after.
    const std::string probe = json_path + ".probe." + std::to_string(::getpid());
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) {
      std::fprintf(stderr, "heed bench: --json %s: cannot write there: %s\n", json_path.c_str(),
                   std::strerror(errno));
      return 2;
    }
    ::close(fd);
    ::unlink(probe.c_str());
  }
  nlohmann::json doc = {
      {"threads", options.threads}, {"frames_per_scenario", options.frames}, {"scenarios", files}};
  doc["resolutions"] = nlohmann::json::object();
  for (const auto& [w, h] : resolutions) {
    const std::string name = std::to_string(w) + "x" + std::to_string(h);
    const ResolutionBench bench = RunThroughputBench(scenarios, w, h, options);
    doc["resolutions"][name] = ResolutionBenchToJson(bench);
    std::printf(
        "%s, %d frame pairs, %d thread%s: heed %.1f pairs/s, plain %.1f pairs/s, ratio %.2f, peak RSS %.0f "
        "MB\n",
        name.c_str(), bench.pairs, options.threads, options.threads == 1 ? "" : "s", bench.heed_pairs_per_s,
        bench.plain_pairs_per_s,
        bench.plain_pairs_per_s > 0 ? bench.heed_pairs_per_s / bench.plain_pairs_per_s : 0.0,
        bench.peak_rss_mb);
    PrintStages("heed", bench.stages);
    PrintStages("plain", bench.plain_stages);
    std::printf("  heed tag searches (camera-frames):");
    for (const auto& [kind, count] : bench.tag_searches) std::printf(" %s %d", kind.c_str(), count);
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!json_path.empty()) {
    if (Status st = WriteJsonFileAtomically(doc, json_path); !st.ok()) {
      std::fprintf(stderr, "heed bench: %s\n", st.message().c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace heed::app
