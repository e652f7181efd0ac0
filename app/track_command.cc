// `heed track`: perception alone (paper, section II-B) from a frame source to
// a JSON file of tracked block positions per frame.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/command_list.h"
#include "engine/io/calibration.h"
#include "engine/io/capture_source.h"
#include "engine/io/image_folder_source.h"
#include "engine/io/simulator_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/perception.h"
#include "engine/perception/world_state_json.h"
#include "engine/sim/scenario.h"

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
      "SOURCE is one of\n"
      "  SCENARIO.json          render the scenario in memory (simulator); the desk\n"
      "                         layout and intrinsics come from the scenario\n"
      "  FOLDER                 frames written by 'heed simulate' (FOLDER/left/%%06d.png,\n"
      "                         FOLDER/right/...); only \"fps\" is read from truth.json.\n"
      "                         The folder has no layout: give --scenario FILE (the\n"
      "                         scenario it was rendered from) or --calibration and --layout\n"
      "  video:LEFT,RIGHT       two video files; needs --calibration and --layout\n"
      "  camera:L,R             two V4L2 cameras by index (0) or path (/dev/video2);\n"
      "                         needs --calibration and --layout\n\n"
      "options:\n"
      "  --json OUT             output file (required)\n"
      "  --scenario FILE        layout and intrinsics from this scenario (never its\n"
      "                         camera poses: those come from the table markers)\n"
      "  --calibration L,R      OpenCV calibration YAML of the left and right camera\n"
      "  --layout FILE          desk layout JSON (docs/desk-layout.md)\n"
      "  --max-frames N         stop after N frame pairs\n"
      "  --serial               detect the two cameras one after the other (one thread)\n"
      "  --quiet                no progress on stderr\n");
}

bool SplitPair(const std::string& text, std::string* a, std::string* b) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || comma == 0 || comma + 1 >= text.size()) return false;
  *a = text.substr(0, comma);
  *b = text.substr(comma + 1);
  return true;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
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
    } else if (StartsWith(a, "--")) {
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

  namespace fs = std::filesystem;
  std::error_code ec;
  const bool is_scenario_source = !StartsWith(source_spec, "video:") &&
                                  !StartsWith(source_spec, "camera:") &&
                                  fs::is_regular_file(source_spec, ec);
  if (is_scenario_source && scenario_path.empty()) scenario_path = source_spec;

  // The desk layout: from a scenario, or from calibration files + a layout file.
  DeskLayout layout;
  Scenario scenario;
  if (!scenario_path.empty()) {
    ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed track: %s\n", loaded.status.message().c_str());
      return 1;
    }
    scenario = loaded.scenario;
    layout = DeskLayoutFromScenario(scenario);
  } else {
    std::string left_cal, right_cal;
    if (calibration_spec.empty() || layout_path.empty() ||
        !SplitPair(calibration_spec, &left_cal, &right_cal)) {
      std::fprintf(stderr,
                   "heed track: %s has no desk layout; give --scenario FILE, or "
                   "--calibration LEFT.yaml,RIGHT.yaml and --layout desk.json\n",
                   source_spec.c_str());
      return 2;
    }
    std::array<CameraIntrinsics, 2> intrinsics;
    const std::array<std::string, 2> cal_paths{left_cal, right_cal};
    for (int c = 0; c < 2; ++c) {
      CalibrationLoadResult cal = LoadCalibrationFile(cal_paths[c]);
      if (!cal.status.ok()) {
        std::fprintf(stderr, "heed track: %s calibration: %s\n", c == 0 ? "left" : "right",
                     cal.status.message().c_str());
        return 1;
      }
      intrinsics[c] = cal.intrinsics;
    }
    DeskLayoutLoadResult loaded = LoadDeskLayoutFile(layout_path, intrinsics);
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed track: %s\n", loaded.status.message().c_str());
      return 1;
    }
    layout = loaded.layout;
  }
  if (Status s = layout.Validate(); !s.ok()) {
    std::fprintf(stderr, "heed track: desk layout: %s\n", s.message().c_str());
    return 1;
  }

  std::unique_ptr<FrameSource> source;
  std::string left, right;
  if (StartsWith(source_spec, "video:")) {
    if (!SplitPair(source_spec.substr(6), &left, &right)) {
      std::fprintf(stderr, "heed track: expected video:LEFT,RIGHT, got '%s'\n", source_spec.c_str());
      return 2;
    }
    source = std::make_unique<VideoFileSource>(left, right);
  } else if (StartsWith(source_spec, "camera:")) {
    if (!SplitPair(source_spec.substr(7), &left, &right)) {
      std::fprintf(stderr, "heed track: expected camera:L,R, got '%s'\n", source_spec.c_str());
      return 2;
    }
    source = std::make_unique<CameraSource>(left, right);
  } else if (fs::is_directory(source_spec, ec)) {
    source = std::make_unique<ImageFolderSource>(source_spec);
  } else if (is_scenario_source) {
    source = std::make_unique<SimulatorSource>(scenario);
  } else {
    std::fprintf(stderr, "heed track: SOURCE '%s' is not a scenario file, a folder, video:... or camera:...\n",
                 source_spec.c_str());
    return 2;
  }
  if (source->status().failed()) {
    std::fprintf(stderr, "heed track: %s\n", source->status().message.c_str());
    return 1;
  }

  PerceptionOptions options;
  options.parallel_cameras = !serial;
  Perception perception(layout, options);
  nlohmann::json frames = nlohmann::json::array();
  StereoFrame frame;
  long count = 0;
  while ((max_frames < 0 || count < max_frames) && source->Next(&frame)) {
    const WorldState state = perception.Process(frame);
    frames.push_back(WorldStateToJson(state));
    ++count;
    if (!quiet && count % 150 == 0) {
      const int total = source->frame_count();
      std::fprintf(stderr, "heed track: frame %ld%s%s\n", count, total > 0 ? " of " : "",
                   total > 0 ? std::to_string(total).c_str() : "");
    }
  }
  const SourceStatus end = source->status();
  nlohmann::json document = {{"source", source->description()}, {"frames", frames}};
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
  return 0;
}

}  // namespace heed::app
