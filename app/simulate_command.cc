// `heed simulate`: renders a scenario into the two camera streams and the
// simulator truth, as a folder a FrameSource or a test can read.

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "app/command.h"
#include "app/command_list.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/scenario.h"
#include "engine/sim/truth_writer.h"
#include "engine/sim/webcam_rig.h"

namespace heed::app {
namespace {

namespace fs = std::filesystem;

// Camera 0 always goes to left/, camera 1 to right/, whatever the scenario
// names them, so readers need no scenario to find the streams.
constexpr const char* kCameraFolders[2] = {"left", "right"};
constexpr int kProgressEveryFrames = 100;
// Motion JPEG quality of --video: high enough that the recording adds little
// to what the scenario's own imaging (compression included) put in the frame.
constexpr int kVideoQuality = 95;

void PrintUsage(FILE* out) {
  std::fprintf(out,
               "usage: heed simulate [SCENARIO] --out DIR [--frames N] [--video] [--overwrite]\n\n"
               "Renders the scenario's demonstration as its two cameras record it:\n"
               "  DIR/left/000000.png ...   camera 0\n"
               "  DIR/right/000000.png ...  camera 1\n"
               "  DIR/truth.json            simulator ground truth per frame\n"
               "  DIR/times.csv             each camera's capture time per frame; a frame\n"
               "                            the camera dropped has no image and is marked\n\n"
               "  SCENARIO     a heed-scenario/1 JSON file (default: %s)\n"
               "  --out DIR    output folder; written as DIR.partial-<pid> and renamed\n"
               "               when complete\n"
               "  --frames N   render only the first N frames (default: the whole\n"
               "               demonstration)\n"
               "  --video      write each camera as one video instead, DIR/left.avi and\n"
               "               DIR/right.avi (Motion JPEG at quality %d, the scenario's\n"
               "               frame rate; a dropped frame repeats the one before, as a\n"
               "               constant-rate recording does, and times.csv marks it), for\n"
               "               `heed recognize video:DIR/left.avi,DIR/right.avi`\n"
               "  --overwrite  replace DIR if it exists and is not empty\n"
               "  --help       this text\n",
               DefaultScenarioPath().c_str(), kVideoQuality);
}

struct SimulateArgs {
  std::string scenario_path;
  std::string out_dir;
  int frames = -1;  // -1: all
  bool overwrite = false;
  bool video = false;
  bool help = false;
};

// Returns an empty string on success, else what is wrong with the arguments.
std::string ParseArgs(const std::vector<std::string>& args, SimulateArgs* out) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out->help = true;
    } else if (a == "--out" || a == "--frames") {
      if (i + 1 >= args.size()) return a + " needs a value";
      const std::string& value = args[++i];
      if (a == "--out") {
        out->out_dir = value;
      } else {
        size_t used = 0;
        try {
          out->frames = std::stoi(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != value.size() || out->frames < 1) {
          return "--frames needs a positive whole number, got '" + value + "'";
        }
      }
    } else if (a == "--overwrite") {
      out->overwrite = true;
    } else if (a == "--video") {
      out->video = true;
    } else if (!a.empty() && a[0] == '-') {
      return "unknown option '" + a + "'";
    } else if (out->scenario_path.empty()) {
      out->scenario_path = a;
    } else {
      return "more than one scenario given ('" + out->scenario_path + "', '" + a + "')";
    }
  }
  if (!out->help && out->out_dir.empty()) return "--out DIR is required";
  return "";
}

std::string FramePath(const fs::path& dir, int camera, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame);
  return (dir / kCameraFolders[camera] / name).string();
}

}  // namespace

int RunSimulate(const std::vector<std::string>& argv) {
  SimulateArgs args;
  const std::string arg_error = ParseArgs(argv, &args);
  if (args.help) {
    PrintUsage(stdout);
    return 0;
  }
  if (!arg_error.empty()) {
    std::fprintf(stderr, "heed simulate: %s\n\n", arg_error.c_str());
    PrintUsage(stderr);
    return 2;
  }
  if (args.scenario_path.empty()) args.scenario_path = DefaultScenarioPath();

  const ScenarioLoadResult loaded = LoadScenarioFile(args.scenario_path);
  for (const auto& warning : loaded.warnings) {
    std::fprintf(stderr, "heed simulate: warning: %s\n", warning.c_str());
  }
  if (!loaded.status.ok()) {
    std::fprintf(stderr, "heed simulate: %s\n", loaded.status.message().c_str());
    return 1;
  }
  const Scenario& scenario = loaded.scenario;

  // Refuse to clobber results unless asked; an empty folder is fair game.
  const fs::path out_dir = fs::path(args.out_dir);
  std::error_code ec;
  const bool exists = fs::exists(out_dir, ec);
  if (exists) {
    if (!fs::is_directory(out_dir, ec)) {
      std::fprintf(stderr, "heed simulate: %s exists and is not a folder\n", out_dir.c_str());
      return 1;
    }
    if (!fs::is_empty(out_dir, ec) && !args.overwrite) {
      std::fprintf(stderr, "heed simulate: %s exists and is not empty; pass --overwrite to replace it\n",
                   out_dir.c_str());
      return 1;
    }
  }

  // Everything is written under DIR.partial-<pid> and renamed at the end, so
  // DIR never holds a half-written demonstration.
  const fs::path partial = fs::path(out_dir.string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(partial, ec);
  fs::create_directories(partial, ec);
  for (const char* folder : kCameraFolders) {
    if (args.video) break;
    fs::create_directories(partial / folder, ec);
    if (ec) {
      std::fprintf(stderr, "heed simulate: cannot create %s: %s\n", (partial / folder).c_str(),
                   ec.message().c_str());
      return 1;
    }
  }
  auto fail = [&](const std::string& message) {
    std::fprintf(stderr, "heed simulate: %s\n", message.c_str());
    std::error_code ignored;
    fs::remove_all(partial, ignored);
    return 1;
  };

  try {
    const Demonstrator demonstrator(scenario);
    DeskRenderer renderer(scenario);
    const int total = demonstrator.frame_count();
    const int frames = args.frames > 0 ? std::min(args.frames, total) : total;
    std::fprintf(stderr, "heed simulate: %s, %d frames at %g fps, renderer %s\n", scenario.name.c_str(),
                 frames, scenario.fps, renderer.gl_renderer().c_str());
    const std::vector<int> png_options = {cv::IMWRITE_PNG_COMPRESSION, 3};
    WebcamRig rig(scenario, demonstrator, &renderer);
    const fs::path times_path = partial / "times.csv";
    FILE* times = std::fopen(times_path.c_str(), "w");
    if (times == nullptr) return fail("cannot write " + times_path.string());
    std::fprintf(times, "frame,t_left_s,t_right_s,left_dropped,right_dropped\n");
    int dropped = 0;
    std::array<cv::VideoWriter, 2> video;
    std::array<cv::Mat, 2> last_image;
    for (int frame = 0; frame < frames; ++frame) {
      const WebcamFrame taken = rig.Render(frame);
      for (int camera = 0; camera < 2; ++camera) {
        const size_t c = static_cast<size_t>(camera);
        if (args.video) {
          const cv::Mat& image = taken.dropped[c] && !last_image[c].empty() ? last_image[c] : taken.image[c];
          if (taken.dropped[c]) ++dropped;
          if (!image.empty()) last_image[c] = image;
          if (image.empty()) continue;
          const std::string path = (partial / (std::string(kCameraFolders[camera]) + ".avi")).string();
          if (!video[c].isOpened() &&
              !video[c].open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                             scenario.fps, image.size(), {cv::VIDEOWRITER_PROP_QUALITY, kVideoQuality})) {
            std::fclose(times);
            return fail("cannot write " + path + " (OpenCV's Motion JPEG writer)");
          }
          video[c].write(image);
          continue;
        }
        if (taken.dropped[c]) {
          ++dropped;
          continue;
        }
        const std::string path = FramePath(partial, camera, frame);
        if (!cv::imwrite(path, taken.image[static_cast<size_t>(camera)], png_options)) {
          std::fclose(times);
          return fail("cannot write " + path);
        }
      }
      std::fprintf(times, "%d,%.6f,%.6f,%d,%d\n", frame, taken.t_s[0], taken.t_s[1], taken.dropped[0] ? 1 : 0,
                   taken.dropped[1] ? 1 : 0);
      if ((frame + 1) % kProgressEveryFrames == 0 || frame + 1 == frames) {
        std::fprintf(stderr, "heed simulate: frame %d / %d\n", frame + 1, frames);
      }
    }
    for (auto& v : video) v.release();
    if (std::fclose(times) != 0) return fail("cannot write " + times_path.string());
    if (dropped > 0) std::fprintf(stderr, "heed simulate: %d camera frames dropped (drop_rate)\n", dropped);
    // The truth covers exactly the frames written.
    Truth truth = MakeTruth(scenario, demonstrator);
    if (static_cast<int>(truth.frames.size()) > frames) truth.frames.resize(static_cast<size_t>(frames));
    const Status written = WriteTruthJson(truth, (partial / "truth.json").string());
    if (!written.ok()) return fail(written.message());
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  if (exists) {
    fs::remove_all(out_dir, ec);
    if (ec) return fail("cannot replace " + out_dir.string() + ": " + ec.message());
  }
  fs::rename(partial, out_dir, ec);
  if (ec) {
    return fail("cannot rename " + partial.string() + " to " + out_dir.string() + ": " + ec.message());
  }
  std::fprintf(stderr, "heed simulate: wrote %s\n", out_dir.c_str());
  return 0;
}

}  // namespace heed::app
