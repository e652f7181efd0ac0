#include "app/source_spec.h"

#include <array>
#include <filesystem>

#include "engine/io/calibration.h"
#include "engine/io/capture_source.h"
#include "engine/io/image_folder_source.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"

namespace heed::app {
namespace {

bool SplitPair(const std::string& text, std::string* a, std::string* b) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || comma == 0 || comma + 1 >= text.size()) return false;
  *a = text.substr(0, comma);
  *b = text.substr(comma + 1);
  return true;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::string* SourceOptionField(const std::string& option, SourceArguments* args) {
  if (option == "--scenario") return &args->scenario_path;
  if (option == "--calibration") return &args->calibration_spec;
  if (option == "--layout") return &args->layout_path;
  return nullptr;
}

const char kSourceHelp[] =
    "SOURCE is one of\n"
    "  SCENARIO.json          render the scenario in memory (simulator); the desk\n"
    "                         layout and intrinsics come from the scenario\n"
    "  FOLDER                 frames written by 'heed simulate' (FOLDER/left/%06d.png,\n"
    "                         FOLDER/right/...); only \"fps\" is read from truth.json.\n"
    "                         The folder has no layout: give --scenario FILE (the\n"
    "                         scenario it was rendered from) or --calibration and --layout\n"
    "  video:LEFT,RIGHT       two video files; needs --calibration and --layout\n"
    "  camera:L,R             two V4L2 cameras by index (0) or path (/dev/video2);\n"
    "                         needs --calibration and --layout\n\n"
    "layout options:\n"
    "  --scenario FILE        layout and intrinsics from this scenario (never its\n"
    "                         camera poses: those come from the table markers)\n"
    "  --calibration L,R      OpenCV calibration YAML of the left and right camera\n"
    "  --layout FILE          desk layout JSON (docs/desk-layout.md)\n";

Status OpenSource(const SourceArguments& args, OpenedSource* out, bool* usage_error) {
  namespace fs = std::filesystem;
  *usage_error = false;
  auto usage = [&](const std::string& message) {
    *usage_error = true;
    return Status::Error(message);
  };
  std::error_code ec;
  const std::string& spec = args.spec;
  const bool is_scenario_source =
      !StartsWith(spec, "video:") && !StartsWith(spec, "camera:") && fs::is_regular_file(spec, ec);
  const std::string scenario_path =
      is_scenario_source && args.scenario_path.empty() ? spec : args.scenario_path;

  if (!scenario_path.empty()) {
    ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
    if (!loaded.status.ok()) return loaded.status;
    out->scenario = loaded.scenario;
    out->has_scenario = true;
    out->layout = DeskLayoutFromScenario(out->scenario);
  } else {
    std::string left_cal, right_cal;
    if (args.calibration_spec.empty() || args.layout_path.empty() ||
        !SplitPair(args.calibration_spec, &left_cal, &right_cal)) {
      return usage(spec +
                   " has no desk layout; give --scenario FILE, or "
                   "--calibration LEFT.yaml,RIGHT.yaml and --layout desk.json");
    }
    std::array<CameraIntrinsics, 2> intrinsics;
    const std::array<std::string, 2> cal_paths{left_cal, right_cal};
    for (int c = 0; c < 2; ++c) {
      CalibrationLoadResult cal = LoadCalibrationFile(cal_paths[c]);
      if (!cal.status.ok()) {
        return Status::Error(std::string(c == 0 ? "left" : "right") +
                             " calibration: " + cal.status.message());
      }
      intrinsics[c] = cal.intrinsics;
    }
    DeskLayoutLoadResult loaded = LoadDeskLayoutFile(args.layout_path, intrinsics);
    if (!loaded.status.ok()) return loaded.status;
    out->layout = loaded.layout;
  }
  if (Status s = out->layout.Validate(); !s.ok()) return Status::Error("desk layout: " + s.message());

  std::string left, right;
  if (StartsWith(spec, "video:")) {
    if (!SplitPair(spec.substr(6), &left, &right))
      return usage("expected video:LEFT,RIGHT, got '" + spec + "'");
    out->source = std::make_unique<VideoFileSource>(left, right);
  } else if (StartsWith(spec, "camera:")) {
    if (!SplitPair(spec.substr(7), &left, &right)) return usage("expected camera:L,R, got '" + spec + "'");
    out->source = std::make_unique<CameraSource>(left, right);
  } else if (fs::is_directory(spec, ec)) {
    out->source = std::make_unique<ImageFolderSource>(spec);
  } else if (is_scenario_source) {
    out->source = std::make_unique<SimulatorSource>(out->scenario);
  } else {
    return usage("SOURCE '" + spec + "' is not a scenario file, a folder, video:... or camera:...");
  }
  if (out->source->status().failed()) return Status::Error(out->source->status().message);
  return Status::Ok();
}

}  // namespace heed::app
