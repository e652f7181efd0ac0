#include "engine/pipeline/session_trace.h"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "engine/core/atomic_file.h"
#include "engine/core/nesting_depth.h"
#include "engine/perception/world_state_json.h"
#include "engine/relevance/relevance_json.h"

namespace heed {

namespace {

nlohmann::json VectorToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json MeasurementToJson(const BlockMeasurement& m) {
  nlohmann::json j = {{"id", m.id}, {"position", VectorToJson(m.position_in_world)}, {"seen_by", m.seen_by}};
  if (m.ray_in_world) {
    j["ray_origin"] = VectorToJson(m.ray_in_world->origin);
    j["ray_direction"] = VectorToJson(m.ray_in_world->direction);
  }
  return j;
}

// Reading throws std::runtime_error naming the key; ReadSessionTrace adds
// the file and the frame.
const nlohmann::json& At(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("missing \"") + key + "\"");
  return j.at(key);
}

Eigen::Vector3d VectorFromJson(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = At(j, key);
  if (!v.is_array() || v.size() != 3)
    throw std::runtime_error(std::string("\"") + key + "\" is not [x, y, z]");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

std::map<int, double> IdMapFromJson(const nlohmann::json& j, const char* key) {
  std::map<int, double> out;
  for (auto it = At(j, key).begin(); it != At(j, key).end(); ++it) out[std::stoi(it.key())] = it.value();
  return out;
}

RecordedFrame FrameFromJson(const nlohmann::json& j) {
  RecordedFrame f;
  f.world.frame = At(j, "frame").get<int>();
  f.world.t_s = At(j, "t").get<double>();
  const nlohmann::json& pose = At(j, "camera_pose_valid");
  for (int c = 0; c < 2; ++c) f.world.camera_pose_valid[c] = pose.at(c).get<bool>();
  if (j.contains("camera_moving")) {
    for (int c = 0; c < 2; ++c) f.world.camera_moving[c] = j["camera_moving"].at(c).get<bool>();
  }
  if (j.contains("camera_reregistered")) {
    for (int c = 0; c < 2; ++c) {
      f.world.camera_reregistered[c] = j["camera_reregistered"].at(c).get<bool>();
      f.world.camera_moved_at_s[c] = At(j, "camera_moved_at").at(c).get<double>();
    }
  }
  for (const nlohmann::json& jb : At(j, "blocks")) {
    TrackedBlock b;
    b.id = At(jb, "id").get<int>();
    b.size_m = At(jb, "size").get<double>();
    b.seen_by = At(jb, "seen_by").get<int>();
    b.stale = At(jb, "stale").get<bool>();
    b.ever_seen = !At(jb, "position").is_null();
    if (b.ever_seen) {
      b.position_in_world = VectorFromJson(jb, "position");
      b.velocity_mps = VectorFromJson(jb, "velocity");
    }
    f.world.blocks.push_back(b);
  }
  for (const nlohmann::json& jm : At(j, "measurements")) {
    BlockMeasurement m;
    m.id = At(jm, "id").get<int>();
    m.position_in_world = VectorFromJson(jm, "position");
    m.seen_by = At(jm, "seen_by").get<int>();
    if (jm.contains("ray_origin"))
      m.ray_in_world = Ray3d{VectorFromJson(jm, "ray_origin"), VectorFromJson(jm, "ray_direction")};
    f.measurements.push_back(m);
    // The tracker puts a one-camera block on that camera's line, so the
    // line's direction is the measurement's.
    for (TrackedBlock& b : f.world.blocks) {
      if (b.id == m.id && b.seen_by == 1 && m.ray_in_world) {
        b.single_camera_line = m.ray_in_world->direction.normalized();
      }
    }
  }
  const nlohmann::json& jr = At(j, "relevance");
  RelevanceFrame& r = f.relevance;
  r.frame = At(jr, "frame").get<int>();
  r.t_s = At(jr, "t_s").get<double>();
  r.trv = IdMapFromJson(jr, "trv");
  // Traces from before the key have none: their TRVs cannot be recomputed
  // (RecognizeAgain then keeps the recorded ones).
  if (jr.contains("stimulus")) r.stimulus = IdMapFromJson(jr, "stimulus");
  r.relevant = At(jr, "relevant").get<std::vector<int>>();
  r.registered = At(jr, "registered").get<std::vector<int>>();
  r.shaking = At(jr, "shaking").get<std::vector<int>>();
  for (const auto& [id, start] : IdMapFromJson(jr, "shake_start_frame")) {
    r.shake_start_frame[id] = static_cast<int>(start);
  }
  for (const nlohmann::json& je : At(jr, "new_registrations")) {
    r.new_registrations.push_back(
        {At(je, "block").get<int>(), At(je, "frame").get<int>(), At(je, "t_s").get<double>()});
  }
  if (jr.contains("shakes_recognised")) {
    r.shakes_recognised = jr["shakes_recognised"].get<std::vector<int>>();
  } else {
    // Traces from before the key: recorded with registration on, where a
    // recognised shake of a block not yet registered registers it.
    for (const RegistrationEvent& e : r.new_registrations) r.shakes_recognised.push_back(e.block);
  }
  return f;
}

}  // namespace

nlohmann::json HammerFrameToJson(const HammerFrame& h) {
  nlohmann::json confidence = nlohmann::json::object();
  for (const auto& [name, value] : h.confidence) {
    if (value > 0) confidence[name] = value;
  }
  nlohmann::json recorded = nlohmann::json::array();
  for (const auto& a : h.recorded) recorded.push_back(a.ToString());
  nlohmann::json pending = nlohmann::json::array();
  for (const auto& a : h.pending) pending.push_back(a.ToString());
  // HAMMER runs behind perception (the stale-gap bridge's lag): its frame.
  return {{"frame", h.frame},
          {"manipulated", h.manipulated},
          {"leader", h.leader},
          {"leader_confidence", h.leader_confidence},
          {"conf_ratio", h.leader_conf_ratio},
          {"confidence", confidence},
          {"recorded", recorded},
          {"pending", pending}};
}

nlohmann::json FrameResultToTraceJson(const FrameResult& result) {
  nlohmann::json f = WorldStateToJson(result.world);
  f["camera_pose_valid"] = {result.world.camera_pose_valid[0], result.world.camera_pose_valid[1]};
  // A knocked camera (TableRegistration): only in the frames it touches,
  // so the traces of a still rig stay as they were.
  const WorldState& w = result.world;
  if (w.camera_moving[0] || w.camera_moving[1]) f["camera_moving"] = {w.camera_moving[0], w.camera_moving[1]};
  if (w.camera_reregistered[0] || w.camera_reregistered[1]) {
    f["camera_reregistered"] = {w.camera_reregistered[0], w.camera_reregistered[1]};
    f["camera_moved_at"] = {w.camera_moved_at_s[0], w.camera_moved_at_s[1]};
  }
  nlohmann::json measurements = nlohmann::json::array();
  for (const BlockMeasurement& m : result.measurements) measurements.push_back(MeasurementToJson(m));
  f["measurements"] = measurements;
  f["relevance"] = RelevanceFrameToJson(result.relevance);
  f["hammer"] = HammerFrameToJson(result.hammer);
  return f;
}

Status WriteSessionTrace(const std::vector<nlohmann::json>& frames, const std::string& path) {
  return WriteJsonFileAtomically({{"format", kSessionTraceFormat}, {"frames", frames}}, path);
}

SessionTraceWriter::~SessionTraceWriter() { Discard(); }

void SessionTraceWriter::Discard() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
    ::unlink(tmp_path_.c_str());
  }
}

Status SessionTraceWriter::Open(const std::string& path) {
  Discard();
  path_ = path;
  tmp_path_ =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(reinterpret_cast<uintptr_t>(this));
  frames_ = 0;
  error_ = Status::Ok();
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (!file_) return error_ = Status::Error(tmp_path_ + ": cannot create: " + std::strerror(errno));
  // The header by hand: the frames array is then filled one element at a time.
  if (std::fprintf(file_, "{\"format\":\"%s\",\"frames\":[", kSessionTraceFormat) < 0) {
    error_ = Status::Error(tmp_path_ + ": cannot write: " + std::strerror(errno));
    Discard();
  }
  return error_;
}

Status SessionTraceWriter::Append(const nlohmann::json& frame) {
  if (!error_.ok()) return error_;
  if (!file_) return error_ = Status::Error("SessionTraceWriter::Append before Open");
  const std::string text = (frames_ > 0 ? "," : "") + frame.dump();
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    error_ = Status::Error(tmp_path_ + ": cannot write: " + std::strerror(errno));
    Discard();
    return error_;
  }
  ++frames_;
  return Status::Ok();
}

Status SessionTraceWriter::Close() {
  if (!error_.ok()) return error_;
  if (!file_) return error_ = Status::Error("SessionTraceWriter::Close before Open");
  if (frames_ == 0) {
    Discard();
    return error_ = Status::Error(path_ + ": the trace has no frames; not written");
  }
  const bool written =
      std::fputs("]}\n", file_) >= 0 && std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const std::string why = written ? "" : std::strerror(errno);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!written || !closed) {
    ::unlink(tmp_path_.c_str());
    return error_ = Status::Error(tmp_path_ + ": cannot flush: " + (written ? std::strerror(errno) : why));
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp_path_.c_str());
    return error_ = Status::Error(path_ + ": cannot replace: " + reason);
  }
  return Status::Ok();
}

Status ReadSessionTrace(const std::string& path, std::vector<RecordedFrame>* frames) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the trace");
  nlohmann::json doc;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    return Status::Error(path + ": not a trace: " + deep);
  }
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(path + ": not JSON (" + e.what() + ")");
  }
  // doc.value() throws when "format" is there but not a string: check the
  // type first, so such a file is refused like any other.
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != kSessionTraceFormat) {
    return Status::Error(path + ": not a session trace (expected \"format\": \"" + kSessionTraceFormat +
                         "\")");
  }
  if (!doc.contains("frames") || !doc["frames"].is_array() || doc["frames"].empty()) {
    return Status::Error(path + ": \"frames\" is missing or empty");
  }
  std::vector<RecordedFrame> out;
  const nlohmann::json& jf = doc["frames"];
  for (size_t i = 0; i < jf.size(); ++i) {
    try {
      out.push_back(FrameFromJson(jf[i]));
    } catch (const std::exception& e) {
      return Status::Error(path + ": frames[" + std::to_string(i) + "]: " + e.what());
    }
  }
  *frames = std::move(out);
  return Status::Ok();
}

}  // namespace heed
