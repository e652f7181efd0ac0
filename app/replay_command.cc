// `heed replay`: the pipeline again over a session's stored frames, with
// every frame's outputs compared to what was recorded.

#include <cstdio>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/perception/world_state_json.h"
#include "engine/session/session.h"
#include "engine/session/session_recording.h"

namespace heed::app {

int RunReplay(const std::vector<std::string>& args) {
  std::string dir, json_path;
  bool quiet = false;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: heed replay DIR [--json OUT] [--quiet]\n\n"
          "Runs the pipeline again over the frames stored in the session DIR and\n"
          "compares every frame's stage outputs (blocks, relevance, HAMMER) and the\n"
          "task with what was recorded. The same build reproduces a recording\n"
          "exactly; any difference is listed (frame and JSON path). A session cut\n"
          "off by a crash replays its recovered frames. Before comparing it checks\n"
          "the database (SQLite's integrity check) and every image against the\n"
          "digest stored with it, and says \"damaged\" (naming the file and frame)\n"
          "instead of reporting damage as a difference; a session of no frames\n"
          "has nothing to replay. Exit status 0 when identical, 3 when something\n"
          "differs, 1 on an error (damage included).\n\n"
          "  --json OUT   write the report {\"frames\", \"differing_frames\",\n"
          "               \"differences\": [{\"frame\", \"paths\"}], \"task_equal\", ...}\n");
      return 0;
    } else if (a == "--json") {
      json_path = in.Value();
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("replay", a);
    } else if (dir.empty()) {
      dir = a;
    } else {
      std::fprintf(stderr, "heed replay: more than one DIR ('%s' and '%s')\n", dir.c_str(), a.c_str());
      return 2;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "heed replay: needs a session DIR (see --help)\n");
    return 2;
  }
  SessionReader reader;
  if (Status s = reader.Open(dir); !s.ok()) {
    std::fprintf(stderr, "heed replay: %s\n", s.message().c_str());
    return 1;
  }
  if (!quiet) std::fprintf(stderr, "heed replay: %s\n", reader.message().c_str());
  ReplayReport report;
  if (Status s = ReplaySession(&reader, &report,
                               [&](int frame) {
                                 if (!quiet && frame % 100 == 0)
                                   std::fprintf(stderr, "heed replay: frame %d\n", frame);
                               });
      !s.ok()) {
    std::fprintf(stderr, "heed replay: %s\n", s.message().c_str());
    return 1;
  }
  if (!json_path.empty()) {
    if (Status s = WriteJsonFileAtomically(report.ToJson(), json_path); !s.ok()) {
      std::fprintf(stderr, "heed replay: %s\n", s.message().c_str());
      return 1;
    }
  }
  for (const auto& d : report.differences) {
    std::fprintf(stderr, "heed replay: frame %d differs at", d.frame);
    for (const auto& p : d.paths) std::fprintf(stderr, " %s", p.c_str());
    std::fprintf(stderr, "\n");
  }
  std::fprintf(stderr, "heed replay: %d frames (%d with a camera gap, %d unsynced), %d differ; task %s\n",
               report.frames, report.gap_frames, report.unsynced_frames, report.differing_frames,
               !report.task_compared ? "not recorded (session not finished)"
                                     : (report.task_equal ? "identical" : "DIFFERS"));
  return report.identical() ? 0 : 3;
}

}  // namespace heed::app
