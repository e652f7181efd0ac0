// `heed track`: tracked block positions (paper, section II-B) and each
// block's relevance (section III-A, III-C) per frame, from a frame source to
// a JSON file.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/command_list.h"
#include "app/source_spec.h"
#include "engine/perception/world_state_json.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/sight_monitor.h"
#include "engine/relevance/relevance_json.h"

namespace heed::app {

namespace {

void PrintTrackHelp() {
  std::printf(
      "usage: heed track SOURCE --json OUT [options]\n\n"
      "Finds the AprilTags in both camera streams, registers each camera to the\n"
      "table markers, fuses the two cameras' estimates of every block (the point\n"
      "closest to their two lines) and tracks the blocks. Writes OUT atomically:\n"
      "  {\"frames\": [{\"frame\": 0, \"t\": 0.0, \"blocks\": [{\"id\": 1,\n"
      "    \"position\": [x, y, z], \"velocity\": [vx, vy, vz], \"seen_by\": 2,\n"
      "    \"stale\": false}]}]}\n"
      "in metres, world frame (origin at the centre of the table markers, +z up).\n"
      "seen_by is 2 (both cameras), 1 (one camera) or 0 (unseen: stale, last\n"
      "position kept; position is null until a block is first seen).\n\n"
      "Each frame also carries \"relevance\": {\"trv\": {\"1\": 0.7, ...}, \"relevant\": [1, 4],\n"
      "\"registered\": [4]} (Task Relevance Values, eq. 1, and registration by shaking).\n"
      "The document's \"tracked\" and \"warnings\" say what it could not see (no table\n"
      "pose for 2 s, a calibration that does not fit the frames, a camera dropped\n"
      "from fusion); warnings are printed on stderr as they happen.\n\n"
      "%s\n"
      "options:\n"
      "  --json OUT             output file (required)\n"
      "  --max-frames N         stop after N frame pairs\n"
      "  --serial               detect the two cameras one after the other (one thread)\n"
      "  --quiet                no progress on stderr (warnings still)\n\n"
      "Exit status: 0 tracked, 4 nothing could be tracked (no table pose or no block\n"
      "seen in any frame; OUT is written with \"tracked\": false), 1 error, 2 usage.\n",
      kSourceHelp);
}

}  // namespace

int RunTrack(const std::vector<std::string>& args) {
  std::string source_spec, json_path, scenario_path, calibration_spec, layout_path;
  long max_frames = -1;
  bool quiet = false, serial = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "heed track: %s needs a value\n", a.c_str());
        return false;
      }
      *out = args[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      PrintTrackHelp();
      return 0;
    } else if (a == "--json") {
      if (!value(&json_path)) return 2;
    } else if (a == "--scenario") {
      if (!value(&scenario_path)) return 2;
    } else if (a == "--calibration") {
      if (!value(&calibration_spec)) return 2;
    } else if (a == "--layout") {
      if (!value(&layout_path)) return 2;
    } else if (a == "--max-frames") {
      std::string n;
      if (!value(&n)) return 2;
      try {
        max_frames = std::stol(n);
      } catch (const std::exception&) {
        max_frames = -1;
      }
      if (max_frames < 1) {
        std::fprintf(stderr, "heed track: --max-frames needs a positive integer, got '%s'\n", n.c_str());
        return 2;
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--serial") {
      serial = true;
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr, "heed track: unknown option '%s' (see 'heed track --help')\n", a.c_str());
      return 2;
    } else if (source_spec.empty()) {
      source_spec = a;
    } else {
      std::fprintf(stderr, "heed track: more than one SOURCE ('%s' and '%s')\n", source_spec.c_str(),
                   a.c_str());
      return 2;
    }
  }
  if (source_spec.empty() || json_path.empty()) {
    std::fprintf(stderr, "heed track: needs SOURCE and --json OUT (see 'heed track --help')\n");
    return 2;
  }

  OpenedSource opened;
  bool usage_error = false;
  const SourceArguments source_args{source_spec, scenario_path, calibration_spec, layout_path};
  if (Status s = OpenSource(source_args, &opened, &usage_error); !s.ok()) {
    std::fprintf(stderr, "heed track: %s\n", s.message().c_str());
    return usage_error ? 2 : 1;
  }
  FrameSource* source = opened.source.get();

  // The pipeline's perception and relevance stages; its recognition stage
  // runs too but is not written here (that is `heed recognize`).
  PipelineOptions options;
  options.perception.parallel_cameras = !serial;
  options.parallel = !serial;
  options.keep_saliency = false;
  Pipeline pipeline(opened.layout, options);
  nlohmann::json frames = nlohmann::json::array();
  SightMonitor sight(opened.layout);
  const auto warn = [](const std::vector<std::string>& lines) {
    for (const std::string& line : lines) std::fprintf(stderr, "heed track: warning: %s\n", line.c_str());
  };
  StereoFrame frame;
  long count = 0;
  while ((max_frames < 0 || count < max_frames) && source->Next(&frame)) {
    const FrameResult result = pipeline.Process(frame);
    warn(sight.Update(frame, result.world));
    nlohmann::json f = WorldStateToJson(result.world);
    f["relevance"] = RelevanceFrameToJson(result.relevance);
    frames.push_back(std::move(f));
    ++count;
    if (!quiet && count % 30 == 0) {
      const int total = source->frame_count();
      std::fprintf(stderr, "heed track: frame %ld%s%s\r", count, total > 0 ? " of " : "",
                   total > 0 ? std::to_string(total).c_str() : "");
    }
  }
  const SourceStatus end = source->status();
  warn(sight.Finish());
  nlohmann::json document = {{"source", source->description()}, {"frames", frames}};
  AddSightToJson(sight, &document);
  if (Status s = WriteJsonFileAtomically(document, json_path); !s.ok()) {
    std::fprintf(stderr, "heed track: %s\n", s.message().c_str());
    return 1;
  }
  if (end.failed()) {
    std::fprintf(stderr, "heed track: stopped after %ld frames: %s (the frames tracked so far are in %s)\n",
                 count, end.message.c_str(), json_path.c_str());
    return 1;
  }
  if (!quiet) {
    std::fprintf(stderr, "heed track: %ld frames -> %s%s%s\n", count, json_path.c_str(),
                 end.message.empty() ? "" : " (", end.message.empty() ? "" : (end.message + ")").c_str());
  }
  return sight.nothing_tracked() ? 4 : 0;
}

}  // namespace heed::app
