#include "engine/sim/truth_writer.h"

#include "engine/core/atomic_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace heed {
namespace {

using nlohmann::json;
// Written in the documented key order (fps, frames; frame, t, blocks, hand).
using ordered_json = nlohmann::ordered_json;

// A micrometre is far below anything perception resolves and keeps the file
// short (nlohmann prints the shortest text that reads back the same double).
double RoundMicro(double value_m) { return std::round(value_m * 1e6) / 1e6; }

ordered_json Vec3Json(const Eigen::Vector3d& v) {
  return ordered_json::array({RoundMicro(v.x()), RoundMicro(v.y()), RoundMicro(v.z())});
}

// Reading: every accessor names the JSON path of what it expected.
class ReadError {
 public:
  explicit ReadError(std::string message) : message_(std::move(message)) {}
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

const json& Member(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) throw ReadError(where + ": expected an object");
  auto it = object.find(key);
  if (it == object.end()) throw ReadError(where + ": missing key \"" + key + "\"");
  return *it;
}

double Number(const json& value, const std::string& where) {
  if (!value.is_number()) throw ReadError(where + ": expected a number");
  return value.get<double>();
}

int Integer(const json& value, const std::string& where) {
  if (!value.is_number_integer()) throw ReadError(where + ": expected an integer");
  return value.get<int>();
}

Eigen::Vector3d Vec3(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) throw ReadError(where + ": expected [x, y, z]");
  return Eigen::Vector3d(Number(value[0], where + "[0]"), Number(value[1], where + "[1]"),
                         Number(value[2], where + "[2]"));
}

}  // namespace

Truth MakeTruth(const Scenario& scenario, const Demonstrator& demonstrator) {
  Truth truth;
  truth.fps = scenario.fps;
  const int count = demonstrator.frame_count();
  truth.frames.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double t_s = demonstrator.FrameTime(i);
    const DeskState state = demonstrator.StateAt(t_s);
    TruthFrame frame;
    frame.frame = i;
    frame.t_s = t_s;
    for (const BlockState& block : state.blocks) {
      frame.blocks.push_back({block.id, block.center_in_world, block.held});
    }
    frame.hand_in_world = state.arm.palm_in_world;
    truth.frames.push_back(std::move(frame));
  }
  return truth;
}

Status WriteTruthJson(const Truth& truth, const std::string& path) {
  ordered_json frames = ordered_json::array();
  for (const TruthFrame& frame : truth.frames) {
    ordered_json blocks = ordered_json::array();
    for (const TruthBlock& block : frame.blocks) {
      blocks.push_back({{"id", block.id}, {"position", Vec3Json(block.position_in_world)}, {"held", block.held}});
    }
    frames.push_back({{"frame", frame.frame}, {"t", frame.t_s}, {"blocks", std::move(blocks)},
                      {"hand", Vec3Json(frame.hand_in_world)}});
  }
  ordered_json root;
  // An integral fps is written as an integer, as in the scenario files.
  if (truth.fps == std::floor(truth.fps) && std::abs(truth.fps) < 1e9) {
    root["fps"] = static_cast<long long>(truth.fps);
  } else {
    root["fps"] = truth.fps;
  }
  root["frames"] = std::move(frames);

  const Status written = WriteFileAtomically(path, root.dump() + "\n");
  if (!written.ok()) return Status::Error("cannot write truth file: " + written.message());
  return Status::Ok();
}

Status WriteTruthJson(const Scenario& scenario, const Demonstrator& demonstrator, const std::string& path) {
  return WriteTruthJson(MakeTruth(scenario, demonstrator), path);
}

Status ReadTruthJson(const std::string& path, Truth* truth) {
  if (truth == nullptr) return Status::Error("ReadTruthJson: no output given for " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open truth file " + path + ": " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  json root;
  try {
    root = json::parse(text.str());
  } catch (const json::exception& e) {
    return Status::Error(path + ": not valid JSON: " + e.what());
  }
  try {
    Truth result;
    result.fps = Number(Member(root, "fps", "(root)"), "fps");
    const json& frames = Member(root, "frames", "(root)");
    if (!frames.is_array()) throw ReadError("frames: expected an array");
    for (size_t i = 0; i < frames.size(); ++i) {
      const std::string where = "frames[" + std::to_string(i) + "]";
      const json& f = frames[i];
      TruthFrame frame;
      frame.frame = Integer(Member(f, "frame", where), where + ".frame");
      frame.t_s = Number(Member(f, "t", where), where + ".t");
      frame.hand_in_world = Vec3(Member(f, "hand", where), where + ".hand");
      const json& blocks = Member(f, "blocks", where);
      if (!blocks.is_array()) throw ReadError(where + ".blocks: expected an array");
      for (size_t j = 0; j < blocks.size(); ++j) {
        const std::string block_where = where + ".blocks[" + std::to_string(j) + "]";
        const json& b = blocks[j];
        TruthBlock block;
        block.id = Integer(Member(b, "id", block_where), block_where + ".id");
        block.position_in_world = Vec3(Member(b, "position", block_where), block_where + ".position");
        const json& held = Member(b, "held", block_where);
        if (!held.is_boolean()) throw ReadError(block_where + ".held: expected true or false");
        block.held = held.get<bool>();
        frame.blocks.push_back(block);
      }
      result.frames.push_back(std::move(frame));
    }
    *truth = std::move(result);
  } catch (const ReadError& e) {
    return Status::Error(path + ": " + e.message());
  }
  return Status::Ok();
}

}  // namespace heed
