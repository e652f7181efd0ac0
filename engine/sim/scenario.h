#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/block_face.h"
#include "engine/core/camera_model.h"
#include "engine/core/status.h"

namespace heed {

// A demonstration scenario, format "heed-scenario/1"
// (shared/spec/scenario.md). Units: metres, seconds, pixels. World frame:
// origin at the centre of the four table markers on the table top, +x to the
// teacher's right, +y away from the teacher, +z up.

struct TableMarkerSpec {
  int tag = -1;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // on the table, metres
  double size_m = 0;                                 // edge of the tag's black square
};

struct TableSpec {
  Eigen::Vector2d size_m{1.2, 0.8};         // width (x), depth (y)
  Eigen::Vector3d color{0.85, 0.81, 0.75};  // linear 0..1 RGB from #rrggbb
  std::vector<TableMarkerSpec> markers;     // exactly 4
};

struct BlockSpec {
  int id = -1;
  double size_m = 0;                                   // cube edge
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // centre on the table
  Eigen::Vector3d color{0.5, 0.5, 0.5};
  double tag_fraction = 0.8;      // black square edge / face edge
  std::map<BlockFace, int> tags;  // faces without a tag are absent
  double TagSize() const { return size_m * tag_fraction; }
};

struct ObstacleSpec {
  std::string name;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d color{0.54, 0.54, 0.54};
};

struct CameraSpec {
  std::string name;
  CameraIntrinsics intrinsics;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_at = Eigen::Vector3d::Zero();
  Eigen::Vector3d up{0, 0, 1};
  // When this camera's frames are taken, after the nominal frame times
  // (s, 0 .. 1/fps, default 0): two USB webcams are not synchronised.
  double time_offset_s = 0;
  // Fraction of this camera's frames that never arrive (0 .. 0.2, default
  // 0), each kept or dropped at random from the seed.
  double drop_rate = 0;
  Rigid3d CameraFromWorld() const { return CameraFromWorldLookAt(position, look_at, up); }
};

// What a camera's link does to each frame before anyone sees it
// (shared/spec/scenario.md, imaging.compression).
struct CompressionSpec {
  enum class Codec { kNone, kMjpeg, kH264 };
  Codec codec = Codec::kNone;
  int quality = 80;         // mjpeg: libjpeg quality, 10..95
  int bitrate_kbps = 1500;  // h264: 200..20000
  int gop = 30;             // h264: frames between key frames, >= 1
};
constexpr int kMinJpegQuality = 10;
constexpr int kMaxJpegQuality = 95;
constexpr int kMinH264BitrateKbps = 200;
constexpr int kMaxH264BitrateKbps = 20000;
// A key frame at least every 10 s at 30 fps; longer GOPs are not what an
// IP camera sends.
constexpr int kMaxH264Gop = 300;

// The camera's gain following the mean brightness of its frames.
struct AutoExposureSpec {
  bool on = false;
  double target = 0.45;  // mean gray level aimed for, 0..1 of full scale
  double rate = 0.1;     // fraction of the remaining error corrected each frame, 0.02..0.3
};
constexpr double kMinAutoExposureRate = 0.02;
constexpr double kMaxAutoExposureRate = 0.3;

// Mains lighting: each row's brightness is 1 - depth/2 + depth/2 *
// cos(2 pi hz t_row) at the row's exposure time.
struct FlickerSpec {
  bool on = false;
  double hz = 100;   // 100 or 120
  double depth = 0;  // 0..0.3
};
constexpr double kMaxFlickerDepth = 0.3;
constexpr double kMaxVignetting = 0.6;
// A lens blur wider than this is not a camera anyone would focus on a desk.
constexpr double kMaxDefocusPx = 20.0;
constexpr double kMaxDropRate = 0.2;

struct ImagingSpec {
  double noise_sigma = 2.0;  // gray levels, Gaussian sensor noise
  bool motion_blur = true;
  double exposure = 0.5;                      // fraction of the frame period the shutter is open
  double ambient = 0.35;                      // 0..1
  Eigen::Vector3d light_dir{0.3, -0.5, 1.0};  // towards the light, world frame
  CompressionSpec compression;
  // Time from exposing the first image row to the last (s, 0 .. 1/fps,
  // default 0 = global shutter).
  double rolling_shutter_s = 0;
  AutoExposureSpec auto_exposure;
  FlickerSpec flicker;
  double defocus_px = 0;  // sigma of the lens blur, pixels
  double vignetting = 0;  // fraction of brightness lost in the image corners, 0..0.6
  // Any effect beyond the clean renderer's blur and noise.
  bool AnyWebcamEffect() const {
    return compression.codec != CompressionSpec::Codec::kNone || rolling_shutter_s > 0 || auto_exposure.on ||
           (flicker.on && flicker.depth > 0) || defocus_px > 0 || vignetting > 0;
  }
};

// Something that happens to the desk's surroundings (shared/spec/scenario.md,
// "events"), never part of the task. Times count from the start of the
// script's first step, as for bystanders.
struct EventSpec {
  enum class Kind { kCameraBump, kLight };
  Kind kind = Kind::kCameraBump;
  double at_s = 0;
  double duration_s = 0.3;
  // camera_bump: the camera (0 = left, 1 = right), its turn about its own
  // x, y, z axes (degrees, each |.| <= kMaxBumpRotateDeg) and its move
  // (metres, world frame, each |.| <= kMaxBumpShiftM).
  int camera = 0;
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();
  // light: the new lighting; a key left out keeps its value.
  bool has_ambient = false;
  double ambient = 0;
  bool has_light_dir = false;
  Eigen::Vector3d light_dir = Eigen::Vector3d::UnitZ();
};
constexpr double kMaxBumpRotateDeg = 3.0;
constexpr double kMaxBumpShiftM = 0.02;
constexpr double kDefaultCameraBumpS = 0.3;
constexpr double kDefaultLightChangeS = 0.2;

// How the person demonstrates. Every field but name is optional in the
// file; the defaults here are what an unhurried, tidy person does.
struct DemonstratorSpec {
  std::string name = "demonstrator";
  double speed_mps = 0.25;    // peak hand speed along a path
  double pause_s = 0.3;       // still time between steps
  double hesitation = 0.0;    // probability per motion step of a mid-way stop
  double path_noise_m = 0.0;  // amplitude of slow lateral wobble
  double overshoot_m = 0.0;   // past the target before settling back
  double linger_s = 0.0;      // slow start of a lift, next to neighbours
  double align = 0.0;         // probability of small nudges right after a release
  double shake_hz = 3.0;
  double shake_amp_m = 0.03;
};

// Where a carry or slide ends.
struct TargetSpec {
  enum class Kind { kRightOf, kLeftOf, kTo };
  Kind kind = Kind::kTo;
  int block = -1;                                // for kRightOf / kLeftOf
  Eigen::Vector2d to = Eigen::Vector2d::Zero();  // for kTo
  double gap_m = 0.02;                           // space between the two blocks' faces
};

struct StepSpec {
  enum class Kind { kGrasp, kLift, kCarry, kSlide, kLower, kRelease, kShake, kPause, kNudge, kBump };
  Kind kind = Kind::kPause;
  int block = -1;                                   // grasp, bump
  double value = 0;                                 // lift height (m), shake/pause duration (s)
  TargetSpec target;                                // carry, slide
  Eigen::Vector2d nudge = Eigen::Vector2d::Zero();  // nudge, metres
  // bump: how far the brushed block slides on the table (m, |by| <= kMaxBumpM).
  Eigen::Vector2d bump_by = Eigen::Vector2d::Zero();
};
// Longest slide a bump may give a block (shared/spec/scenario.md).
constexpr double kMaxBumpM = 0.06;

// A second person's forearm and hand sweeping over the desk
// (shared/spec/scenario.md, "bystanders"). Times are counted from the start
// of the script's first step; the sweep itself spans [start, start +
// duration], the reach in comes before it and the withdrawal after it.
struct BystanderSpec {
  double start_s = 0;
  double duration_s = 0;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  // palm over the table, world x, y
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  // Palm centre above the table top during the sweep: the file's `height`
  // (the hand's underside) plus kBystanderHandDepthM, raised by the loader
  // where the hand would touch a block.
  double height_m = 0;
};
// The bystander's reach in from beyond the far (+y) edge, and its
// withdrawal, each take this long (s): a window must leave room for both
// inside the demonstration, and two bystanders follow one another.
constexpr double kBystanderReachS = 0.6;
// The lowest point of the bystander's open hand (its fingertips) below the
// palm centre (m): a sweep height must keep it this far plus
// kBystanderClearanceM above every block, so the hand touches nothing.
constexpr double kBystanderHandDepthM = 0.08;
constexpr double kBystanderClearanceM = 0.01;
// The range of a bystander's `height` (its hand's underside), m.
constexpr double kBystanderLowestUndersideM = 0.10;
constexpr double kBystanderHighestUndersideM = 1.0;
const char* StepKindName(StepSpec::Kind kind);

// Limits a real desk and demonstration never reach and a hostile or broken
// file always does (docs/limits.md):
// refused with the file and JSON path before anything is allocated for them.
// A desk of 5 cm blocks on a 1.2 x 0.8 m table holds under 400 side by
// side; tag36h11 has 587 ids for all their tags.
constexpr size_t kMaxScenarioBlocks = 256;
constexpr size_t kMaxScenarioObstacles = 256;
// A teaching demonstration lasts minutes; an hour is far beyond one, and at
// the highest frame rate (240 fps) is 864,000 frames.
constexpr double kMaxDemonstrationS = 3600.0;
constexpr size_t kMaxScriptSteps = 10000;
// A scenario file is a few kilobytes; the parser needs about ten times a
// file's size in memory.
constexpr size_t kMaxScenarioFileBytes = 16u << 20;

struct ExpectedSpec {
  std::vector<std::string> actions;  // e.g. "moveUp(1)", "placeRightOf(1,4)"
  std::vector<int> registered;
};

struct Scenario {
  std::string source;  // file path it was loaded from, for messages
  std::string name;
  long long seed = 0;
  double fps = 30;
  TableSpec table;
  std::vector<BlockSpec> blocks;
  std::vector<ObstacleSpec> obstacles;
  std::array<CameraSpec, 2> cameras;
  ImagingSpec imaging;
  DemonstratorSpec demonstrator;
  std::vector<StepSpec> script;
  std::vector<BystanderSpec> bystanders;  // in start order
  std::vector<EventSpec> events;          // in file order
  ExpectedSpec expected;

  const BlockSpec* FindBlock(int id) const;
};

struct ScenarioLoadResult {
  Status status;
  Scenario scenario;
  std::vector<std::string> warnings;  // unknown top-level keys, etc.
};

// Loads and validates a scenario file. On failure status names the file, the
// JSON path (e.g. `script[3].carry.rightOf`) and what was expected; nothing
// of a file that does not validate is returned.
ScenarioLoadResult LoadScenarioFile(const std::string& path);
// Same, from text already in memory; `source` names it in messages.
ScenarioLoadResult ParseScenario(const std::string& text, const std::string& source);

}  // namespace heed
