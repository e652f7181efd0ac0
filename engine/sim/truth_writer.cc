#include "engine/sim/truth_writer.h"

#include "engine/core/atomic_file.h"
#include "engine/core/nesting_depth.h"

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
      frame.blocks.push_back({block.id, block.center_in_world, block.held, block.id == state.bumped_block});
    }
    frame.hand_in_world = state.arm.palm_in_world;
    if (state.bystander.present && state.bystander_index >= 0) {
      frame.bystander = state.bystander_index;
      frame.bystander_arm = {state.bystander.palm_in_world, state.bystander.wrist_in_world,
                             state.bystander.elbow_in_world};
    }
    truth.frames.push_back(std::move(frame));
  }
  for (const auto& b : demonstrator.bumps()) {
    truth.bumps.push_back({b.step, b.block, b.begin_s, b.end_s, b.from, b.to});
  }
  for (const auto& b : demonstrator.bystander_timings()) {
    const BystanderSpec& spec = scenario.bystanders[b.index];
    truth.bystanders.push_back({b.index, b.enter_s, b.sweep_begin_s, b.sweep_end_s, b.leave_s,
                                Eigen::Vector3d(spec.from.x(), spec.from.y(), spec.height_m),
                                Eigen::Vector3d(spec.to.x(), spec.to.y(), spec.height_m)});
  }
  return truth;
}

Status WriteTruthJson(const Truth& truth, const std::string& path) {
  ordered_json frames = ordered_json::array();
  for (const TruthFrame& frame : truth.frames) {
    ordered_json blocks = ordered_json::array();
    for (const TruthBlock& block : frame.blocks) {
      ordered_json b = {
          {"id", block.id}, {"position", Vec3Json(block.position_in_world)}, {"held", block.held}};
      if (block.bumped) b["bumped"] = true;
      blocks.push_back(std::move(b));
    }
    ordered_json f = {{"frame", frame.frame},
                      {"t", frame.t_s},
                      {"blocks", std::move(blocks)},
                      {"hand", Vec3Json(frame.hand_in_world)}};
    if (frame.bystander >= 0) {
      f["bystander"] = {{"index", frame.bystander},
                        {"palm", Vec3Json(frame.bystander_arm.palm_in_world)},
                        {"wrist", Vec3Json(frame.bystander_arm.wrist_in_world)},
                        {"elbow", Vec3Json(frame.bystander_arm.elbow_in_world)}};
    }
    frames.push_back(std::move(f));
  }
  ordered_json root;
  // An integral fps is written as an integer, as in the scenario files.
  if (truth.fps == std::floor(truth.fps) && std::abs(truth.fps) < 1e9) {
    root["fps"] = static_cast<long long>(truth.fps);
  } else {
    root["fps"] = truth.fps;
  }
  root["frames"] = std::move(frames);
  if (!truth.bumps.empty()) {
    ordered_json bumps = ordered_json::array();
    for (const TruthBump& b : truth.bumps) {
      bumps.push_back({{"step", b.step},
                       {"block", b.block},
                       {"begin", b.begin_s},
                       {"end", b.end_s},
                       {"from", Vec3Json(b.from)},
                       {"to", Vec3Json(b.to)}});
    }
    root["bumps"] = std::move(bumps);
  }
  if (!truth.bystanders.empty()) {
    ordered_json bystanders = ordered_json::array();
    for (const TruthBystander& b : truth.bystanders) {
      bystanders.push_back({{"index", b.index},
                            {"enter", b.enter_s},
                            {"begin", b.begin_s},
                            {"end", b.end_s},
                            {"leave", b.leave_s},
                            {"from", Vec3Json(b.from)},
                            {"to", Vec3Json(b.to)}});
    }
    root["bystanders"] = std::move(bystanders);
  }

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
  if (const std::string deep = JsonNestingProblem(text.str()); !deep.empty()) {
    return Status::Error(path + ": not a truth file: " + deep);
  }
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
        if (b.contains("bumped")) {
          const json& bumped = b["bumped"];
          if (!bumped.is_boolean()) throw ReadError(block_where + ".bumped: expected true or false");
          block.bumped = bumped.get<bool>();
        }
        frame.blocks.push_back(block);
      }
      if (f.contains("bystander")) {
        const std::string bw = where + ".bystander";
        const json& arm = f["bystander"];
        frame.bystander = Integer(Member(arm, "index", bw), bw + ".index");
        frame.bystander_arm.palm_in_world = Vec3(Member(arm, "palm", bw), bw + ".palm");
        frame.bystander_arm.wrist_in_world = Vec3(Member(arm, "wrist", bw), bw + ".wrist");
        frame.bystander_arm.elbow_in_world = Vec3(Member(arm, "elbow", bw), bw + ".elbow");
      }
      result.frames.push_back(std::move(frame));
    }
    if (root.contains("bumps")) {
      const json& bumps = root["bumps"];
      if (!bumps.is_array()) throw ReadError("bumps: expected an array");
      for (size_t i = 0; i < bumps.size(); ++i) {
        const std::string w = "bumps[" + std::to_string(i) + "]";
        const json& b = bumps[i];
        TruthBump bump;
        bump.step = Integer(Member(b, "step", w), w + ".step");
        bump.block = Integer(Member(b, "block", w), w + ".block");
        bump.begin_s = Number(Member(b, "begin", w), w + ".begin");
        bump.end_s = Number(Member(b, "end", w), w + ".end");
        bump.from = Vec3(Member(b, "from", w), w + ".from");
        bump.to = Vec3(Member(b, "to", w), w + ".to");
        result.bumps.push_back(bump);
      }
    }
    if (root.contains("bystanders")) {
      const json& list = root["bystanders"];
      if (!list.is_array()) throw ReadError("bystanders: expected an array");
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string w = "bystanders[" + std::to_string(i) + "]";
        const json& b = list[i];
        TruthBystander by;
        by.index = Integer(Member(b, "index", w), w + ".index");
        by.enter_s = Number(Member(b, "enter", w), w + ".enter");
        by.begin_s = Number(Member(b, "begin", w), w + ".begin");
        by.end_s = Number(Member(b, "end", w), w + ".end");
        by.leave_s = Number(Member(b, "leave", w), w + ".leave");
        by.from = Vec3(Member(b, "from", w), w + ".from");
        by.to = Vec3(Member(b, "to", w), w + ".to");
        result.bystanders.push_back(by);
      }
    }
    *truth = std::move(result);
  } catch (const ReadError& e) {
    return Status::Error(path + ": " + e.message());
  }
  return Status::Ok();
}

}  // namespace heed
