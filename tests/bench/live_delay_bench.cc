// Measurement, not a test (issue 10, "Live, not 10 s late"): on simulated
// demonstrations (default: the two shared examples), the delay from each
// block's set-down to its moveDown and place action appearing in
// FrameResult::live, provisional (the zero-lag HAMMER), and confirmed (the
// lagged recogniser, gap_bridge.lag_frames behind). The set-down comes from
// the simulator's truth, which is evaluation here: the recogniser never
// sees it.
//
//   live_delay_bench [SCENARIO.json ...]
//   live_delay_bench --trace TRACE.json SCENARIO.json
// The second form replays the recorded perception and relevance of a
// session trace (`heed recognize --trace`) through the same recognisers
// Pipeline runs (lagged, zero-lag, reconciler) instead of rendering: the
// same live list for the same perception, in seconds instead of minutes.

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/pipeline/lagged_recognizer.h"
#include "engine/pipeline/live_reconciler.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/pipeline/session_trace.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"
#include "engine/sim/truth_writer.h"

namespace heed {
namespace {

// One set-down of a carried block: the frame it came to rest on the table
// in the hand (the position stays within 1 mm until the release), and the
// frame the hand let go.
struct SetDown {
  int block = -1;
  int held_from = 0;
  int frame = 0;
  int release = 0;
};

std::vector<SetDown> SetDowns(const Truth& truth) {
  std::vector<SetDown> out;
  if (truth.frames.empty()) return out;
  const size_t blocks = truth.frames[0].blocks.size();
  for (size_t b = 0; b < blocks; ++b) {
    size_t f = 0;
    while (f < truth.frames.size()) {
      if (!truth.frames[f].blocks[b].held) {
        ++f;
        continue;
      }
      const size_t from = f;
      while (f < truth.frames.size() && truth.frames[f].blocks[b].held) ++f;
      const size_t last = f - 1;  // last held frame
      const Eigen::Vector3d start = truth.frames[from].blocks[b].position_in_world;
      const Eigen::Vector3d end = truth.frames[last].blocks[b].position_in_world;
      if ((end - start).norm() < 0.04) continue;  // a shake or a nudge, not a carry
      size_t rest = last;
      while (rest > from && (truth.frames[rest - 1].blocks[b].position_in_world - end).norm() < 0.001) {
        --rest;
      }
      out.push_back({truth.frames[from].blocks[b].id, static_cast<int>(from), static_cast<int>(rest),
                     static_cast<int>(last)});
    }
  }
  std::sort(out.begin(), out.end(), [](const SetDown& a, const SetDown& b) { return a.frame < b.frame; });
  return out;
}

bool IsPlace(const std::string& name) { return name == "placeLeftOf" || name == "placeRightOf"; }

struct Seen {
  std::optional<int> provisional, confirmed;
  std::string action;
};

int Run(const std::string& path, const std::string& trace_path) {
  const ScenarioLoadResult loaded = LoadScenarioFile(path);
  if (!loaded.status.ok()) {
    std::fprintf(stderr, "live_delay_bench: %s\n", loaded.status.message().c_str());
    return 1;
  }
  const Scenario& scenario = loaded.scenario;
  const Demonstrator demonstrator(scenario);
  const Truth truth = MakeTruth(scenario, demonstrator);
  const std::vector<SetDown> set_downs = SetDowns(truth);
  PipelineOptions options;
  options.keep_saliency = false;
  const double fps = truth.fps;

  // Per set-down: when its moveDown and its place first appear in the live
  // list (an action of the block that took the lead after it was grasped),
  // and whether perception saw the block around the set-down.
  std::vector<Seen> down(set_downs.size()), place(set_downs.size());
  std::vector<bool> hidden(set_downs.size(), false);
  int frames = 0;
  const auto note = [&](int frame, const WorldState& world, const LiveRecognitionFrame& live) {
    for (size_t i = 0; i < set_downs.size(); ++i) {
      const SetDown& s = set_downs[i];
      if (frame >= s.frame - 5 && frame <= s.frame + 5) {
        for (const TrackedBlock& b : world.blocks) {
          if (b.id == s.block && (b.stale || b.seen_by == 0)) hidden[i] = true;
        }
      }
      for (const LiveAction& a : live.actions) {
        if (a.action.args.empty() || a.action.args[0] != s.block) continue;
        if (a.action.lead_frame < s.held_from) continue;
        // The next grasp of the same block starts another set-down.
        if (i + 1 < set_downs.size()) {
          bool later = false;
          for (size_t j = i + 1; j < set_downs.size(); ++j) {
            later |= set_downs[j].block == s.block && a.action.lead_frame >= set_downs[j].held_from;
          }
          if (later) continue;
        }
        Seen* seen = IsPlace(a.action.name) ? &place[i] : a.action.name == "moveDown" ? &down[i] : nullptr;
        if (!seen) continue;
        if (seen->action.empty()) seen->action = a.action.ToString();
        if (!seen->provisional) seen->provisional = frame;
        if (a.status == LiveActionStatus::kConfirmed && !seen->confirmed) seen->confirmed = frame;
      }
    }
    ++frames;
  };
  std::vector<std::string> script;
  if (trace_path.empty()) {
    const SourceRecognition recognition = RecognizeScenario(scenario, options, [&](const FrameResult& r) {
      note(r.frame, r.world, r.live);
      return true;
    });
    if (!recognition.status.ok()) {
      std::fprintf(stderr, "live_delay_bench: %s\n", recognition.status.message().c_str());
      return 1;
    }
    script = recognition.summary.script;
  } else {
    std::vector<RecordedFrame> recorded;
    if (Status st = ReadSessionTrace(trace_path, &recorded); !st.ok()) {
      std::fprintf(stderr, "live_delay_bench: %s\n", st.message().c_str());
      return 1;
    }
    // What Pipeline::Process does after relevance.
    LaggedRecognizer lagged(options.gap_bridge, options.hammer);
    Hammer live(options.hammer);
    LiveReconciler reconciler(options.live);
    for (const RecordedFrame& f : recorded) {
      const HammerFrame behind = lagged.Push(f.world, f.relevance);
      const HammerFrame now = live.Update(f.world, f.relevance);
      note(f.world.frame, f.world, reconciler.Update(now, live.actions(), behind.frame, lagged.actions()));
    }
    lagged.Finish();
    for (const RecognizedAction& a : lagged.actions()) script.push_back(a.ToString());
  }

  std::printf("%s (%d frames at %.0f fps%s): %zu set-downs\n", scenario.name.c_str(), frames, fps,
              trace_path.empty() ? ", from pixels" : ", replayed from a trace", set_downs.size());
  std::printf("  %-6s %-9s %-20s %-8s %22s %22s\n", "block", "set-down", "action", "hidden",
              "provisional after", "confirmed after");
  const auto row = [&](const SetDown& s, const Seen& seen, bool was_hidden) {
    char p[64] = "never", c[64] = "at the end";
    if (seen.provisional) {
      const int d = *seen.provisional - s.frame;
      std::snprintf(p, sizeof p, "%4d fr %6.2f s", d, d / fps);
    }
    if (seen.confirmed) {
      const int d = *seen.confirmed - s.frame;
      std::snprintf(c, sizeof c, "%4d fr %6.2f s", d, d / fps);
    }
    std::printf("  %-6d %-9d %-20s %-8s %22s %22s\n", s.block, s.frame,
                seen.action.empty() ? "(none)" : seen.action.c_str(), was_hidden ? "yes" : "no", p, c);
  };
  for (size_t i = 0; i < set_downs.size(); ++i) {
    row(set_downs[i], down[i], hidden[i]);
    row(set_downs[i], place[i], hidden[i]);
  }
  std::printf("  recognised:");
  for (const auto& s : script) std::printf(" %s", s.c_str());
  std::printf("\n\n");
  return 0;
}

}  // namespace
}  // namespace heed

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows as they come: a run takes minutes
  std::vector<std::string> paths;
  std::string trace;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trace" && i + 1 < argc) {
      trace = argv[++i];
    } else {
      paths.push_back(a);
    }
  }
  if (!trace.empty() && paths.size() != 1) {
    std::fprintf(stderr, "usage: live_delay_bench --trace TRACE.json SCENARIO.json\n");
    return 2;
  }
  if (paths.empty()) {
    paths = {std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json",
             std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task2-example.json"};
  }
  int rc = 0;
  for (const std::string& p : paths) rc |= heed::Run(p, trace);
  return rc;
}
