// Loading and validation of scenario files, format "heed-scenario/1"
// (shared/spec/scenario.md). Every refusal names the file, the JSON path and
// what was expected; nothing of a file that does not validate is returned.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/nesting_depth.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "heed-scenario/1";

// Thrown inside the loader only; turned into a Status at the boundary.
struct ScenarioError : std::runtime_error {
  ScenarioError(const std::string& path, const std::string& what)
      : std::runtime_error(path.empty() ? what : path + ": " + what) {}
};

const char* TypeName(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return "an integer";
    case json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

// A JSON value together with its path in the document, so every error can
// say where it is (`script[3].carry.rightOf`).
class Node {
 public:
  Node(const json& value, std::string path, std::vector<std::string>* warnings)
      : value_(value), path_(std::move(path)), warnings_(warnings) {}

  const std::string& path() const { return path_; }
  const json& value() const { return value_; }

  [[noreturn]] void Fail(const std::string& expected) const {
    throw ScenarioError(path_, "expected " + expected + ", got " + Describe());
  }
  [[noreturn]] void Refuse(const std::string& reason) const { throw ScenarioError(path_, reason); }

  bool Has(const std::string& key) const { return value_.is_object() && value_.contains(key); }
  Node Child(const std::string& key) const {
    RequireObject();
    if (!value_.contains(key)) {
      throw ScenarioError(ChildPath(key), "missing required key");
    }
    return Node(value_.at(key), ChildPath(key), warnings_);
  }
  Node At(size_t i) const { return Node(value_.at(i), path_ + "[" + std::to_string(i) + "]", warnings_); }

  void RequireObject() const {
    if (!value_.is_object()) Fail("an object");
  }
  // A warning about this value (the file loads).
  void Warn(const std::string& what) const { warnings_->push_back(path_ + ": " + what); }
  // Warns about keys of an object that the format does not define.
  void WarnUnknownKeys(const std::set<std::string>& known) const {
    RequireObject();
    for (const auto& item : value_.items()) {
      if (!known.count(item.key())) {
        warnings_->push_back(ChildPath(item.key()) + ": unknown key ignored");
      }
    }
  }

  double Number() const {
    if (!value_.is_number()) Fail("a number");
    const double v = value_.get<double>();
    if (!std::isfinite(v)) Fail("a finite number");
    return v;
  }
  double Positive() const {
    const double v = Number();
    if (!(v > 0)) Fail("a positive number");
    return v;
  }
  double NonNegative() const {
    const double v = Number();
    if (v < 0) Fail("a number >= 0");
    return v;
  }
  double Fraction() const {
    const double v = Number();
    if (v < 0 || v > 1) Fail("a number from 0 to 1");
    return v;
  }
  long long Integer() const {
    if (value_.is_number_integer() || value_.is_number_unsigned()) {
      return value_.get<long long>();
    }
    if (value_.is_number_float()) {
      const double v = value_.get<double>();
      if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9e15) {
        return static_cast<long long>(v);
      }
    }
    Fail("an integer");
  }
  int Id() const {
    const long long v = Integer();
    if (v < 0 || v > 1000000) Fail("an id from 0 to 1000000");
    return static_cast<int>(v);
  }
  bool Bool() const {
    if (!value_.is_boolean()) Fail("true or false");
    return value_.get<bool>();
  }
  std::string String() const {
    if (!value_.is_string()) Fail("a string");
    return value_.get<std::string>();
  }
  std::vector<double> Numbers(size_t count) const {
    if (!value_.is_array() || value_.size() != count) {
      Fail("an array of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (size_t i = 0; i < count; ++i) out.push_back(At(i).Number());
    return out;
  }
  Eigen::Vector2d Vec2() const {
    const auto v = Numbers(2);
    return {v[0], v[1]};
  }
  Eigen::Vector3d Vec3() const {
    const auto v = Numbers(3);
    return {v[0], v[1], v[2]};
  }
  Eigen::Vector3d Color() const {
    const std::string s = String();
    static const std::regex kHex("^#[0-9a-fA-F]{6}$");
    if (!std::regex_match(s, kHex)) Fail("a colour \"#rrggbb\"");
    Eigen::Vector3d c;
    for (int i = 0; i < 3; ++i) {
      c[i] = std::stoi(s.substr(1 + 2 * i, 2), nullptr, 16) / 255.0;
    }
    return c;
  }
  size_t ArraySize(const std::string& expected) const {
    if (!value_.is_array()) Fail(expected);
    return value_.size();
  }

 private:
  std::string ChildPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string Describe() const {
    std::string dump = value_.dump();
    if (dump.size() > 40) dump = dump.substr(0, 37) + "...";
    return std::string(TypeName(value_)) + " (" + dump + ")";
  }

  const json& value_;
  std::string path_;
  std::vector<std::string>* warnings_;
};

// Reads an optional key with a reader lambda, keeping the default otherwise.
template <typename T, typename Read>
void Optional(const Node& parent, const std::string& key, T* out, Read read) {
  if (parent.Has(key)) *out = read(parent.Child(key));
}

TableSpec ReadTable(const Node& n) {
  n.WarnUnknownKeys({"size", "color", "markers"});
  TableSpec table;
  Optional(n, "size", &table.size_m, [](const Node& s) {
    const Eigen::Vector2d v = s.Vec2();
    if (v.x() <= 0 || v.y() <= 0) s.Fail("two positive numbers [w, d]");
    return v;
  });
  Optional(n, "color", &table.color, [](const Node& c) { return c.Color(); });
  const Node markers = n.Child("markers");
  if (markers.ArraySize("an array of 4 markers") != 4) {
    markers.Fail("exactly 4 markers");
  }
  for (size_t i = 0; i < 4; ++i) {
    const Node m = markers.At(i);
    m.WarnUnknownKeys({"tag", "center", "size"});
    TableMarkerSpec spec;
    spec.tag = m.Child("tag").Id();
    spec.center = m.Child("center").Vec2();
    spec.size_m = m.Child("size").Positive();
    // Markers lie flat on the table, each on its own spot: two that
    // overlap cannot both be there (and no camera gets a table pose).
    for (size_t k = 0; k < table.markers.size(); ++k) {
      const Eigen::Vector2d d = spec.center - table.markers[k].center;
      const double reach = (spec.size_m + table.markers[k].size_m) / 2;
      if (std::abs(d.x()) < reach && std::abs(d.y()) < reach) {
        m.Child("center").Refuse("overlaps table.markers[" + std::to_string(k) +
                                 "] (each marker needs its own spot on the table)");
      }
    }
    table.markers.push_back(spec);
  }
  return table;
}

BlockSpec ReadBlock(const Node& n) {
  n.WarnUnknownKeys({"id", "size", "position", "color", "tag_fraction", "tags"});
  BlockSpec b;
  b.id = n.Child("id").Id();
  b.size_m = n.Child("size").Positive();
  b.position = n.Child("position").Vec2();
  Optional(n, "color", &b.color, [](const Node& c) { return c.Color(); });
  Optional(n, "tag_fraction", &b.tag_fraction, [](const Node& f) {
    const double v = f.Number();
    if (!(v > 0 && v <= 1)) f.Fail("a fraction in (0, 1]");
    return v;
  });
  const Node tags = n.Child("tags");
  tags.RequireObject();
  for (const auto& item : tags.value().items()) {
    bool known = false;
    for (BlockFace face : kAllBlockFaces) {
      if (item.key() == BlockFaceName(face)) {
        b.tags[face] = tags.Child(item.key()).Id();
        known = true;
      }
    }
    if (!known) {
      tags.Child(item.key()).Refuse("unknown face (expected top, front, right, back or left)");
    }
  }
  return b;
}

ObstacleSpec ReadObstacle(const Node& n) {
  n.WarnUnknownKeys({"name", "min", "max", "color"});
  ObstacleSpec o;
  Optional(n, "name", &o.name, [](const Node& s) { return s.String(); });
  o.min = n.Child("min").Vec3();
  const Node max = n.Child("max");
  o.max = max.Vec3();
  if ((o.max.array() <= o.min.array()).any()) max.Fail("a corner above min on every axis");
  Optional(n, "color", &o.color, [](const Node& c) { return c.Color(); });
  return o;
}

// A time within one frame period (s, 0 .. 1/fps): a camera's time offset,
// a rolling shutter's readout. Rounding in the file (0.0333 for 1/30) is
// not a refusal.
double FramePeriodShare(const Node& v, double fps) {
  const double t = v.Number();
  const double period_s = 1.0 / fps;
  if (!(t >= 0 && t <= period_s * (1 + 1e-6))) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "seconds from 0 to one frame period (1/fps = %.6g s)", period_s);
    v.Fail(buf);
  }
  return std::min(t, period_s);
}

// A whole number in [lo, hi].
int IntegerIn(const Node& v, long long lo, long long hi, const char* what) {
  const long long i = v.Integer();
  if (i < lo || i > hi) {
    v.Fail(std::string(what) + " from " + std::to_string(lo) + " to " + std::to_string(hi));
  }
  return static_cast<int>(i);
}

CompressionSpec ReadCompression(const Node& n) {
  CompressionSpec c;
  // "none" (the default) may be written out, as a string or a codec.
  if (n.value().is_string() && n.String() == "none") return c;
  n.RequireObject();
  const std::string codec = n.Child("codec").String();
  if (codec == "none") {
    n.WarnUnknownKeys({"codec"});
  } else if (codec == "mjpeg") {
    n.WarnUnknownKeys({"codec", "quality"});
    c.codec = CompressionSpec::Codec::kMjpeg;
    c.quality = IntegerIn(n.Child("quality"), kMinJpegQuality, kMaxJpegQuality, "a libjpeg quality");
  } else if (codec == "h264") {
    n.WarnUnknownKeys({"codec", "bitrate_kbps", "gop"});
    c.codec = CompressionSpec::Codec::kH264;
    c.bitrate_kbps =
        IntegerIn(n.Child("bitrate_kbps"), kMinH264BitrateKbps, kMaxH264BitrateKbps, "a bitrate in kbit/s");
    Optional(n, "gop", &c.gop,
             [](const Node& v) { return IntegerIn(v, 1, kMaxH264Gop, "frames between key frames"); });
  } else {
    n.Child("codec").Fail("\"mjpeg\", \"h264\" or \"none\"");
  }
  return c;
}

CameraSpec ReadCamera(const Node& n, double fps) {
  n.WarnUnknownKeys({"name", "size", "fx", "fy", "cx", "cy", "distortion", "position", "look_at", "up",
                     "time_offset_s", "drop_rate"});
  CameraSpec c;
  Optional(n, "name", &c.name, [](const Node& s) { return s.String(); });
  const Node size = n.Child("size");
  const auto wh = size.Numbers(2);
  if (wh[0] < 16 || wh[1] < 16 || wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1]) || wh[0] > 8192 ||
      wh[1] > 8192) {
    size.Fail("two whole pixel counts [w, h] from 16 to 8192");
  }
  c.intrinsics.width_px = static_cast<int>(wh[0]);
  c.intrinsics.height_px = static_cast<int>(wh[1]);
  c.intrinsics.fx = n.Child("fx").Positive();
  c.intrinsics.fy = n.Child("fy").Positive();
  c.intrinsics.cx = n.Child("cx").Number();
  c.intrinsics.cy = n.Child("cy").Number();
  if (n.Has("distortion")) {
    const auto d = n.Child("distortion").Numbers(5);
    for (int i = 0; i < 5; ++i) c.intrinsics.distortion[i] = d[i];
  }
  c.position = n.Child("position").Vec3();
  const Node look_at = n.Child("look_at");
  c.look_at = look_at.Vec3();
  if ((c.look_at - c.position).norm() < 1e-6) look_at.Fail("a point away from position");
  if (n.Has("up")) {
    const Node up = n.Child("up");
    c.up = up.Vec3();
    if (c.up.norm() < 1e-9) up.Fail("a non-zero direction");
  }
  if ((c.look_at - c.position).normalized().cross(c.up.normalized()).norm() < 1e-6) {
    n.Refuse("up is parallel to the viewing direction");
  }
  Optional(n, "time_offset_s", &c.time_offset_s, [fps](const Node& v) { return FramePeriodShare(v, fps); });
  Optional(n, "drop_rate", &c.drop_rate, [](const Node& v) {
    const double d = v.Number();
    if (!(d >= 0 && d <= kMaxDropRate)) v.Fail("a fraction of frames from 0 to 0.2");
    return d;
  });
  return c;
}

ImagingSpec ReadImaging(const Node& n, double fps) {
  n.WarnUnknownKeys({"noise_sigma", "motion_blur", "exposure", "ambient", "light_dir", "compression",
                     "rolling_shutter_s", "auto_exposure", "flicker", "defocus_px", "vignetting"});
  ImagingSpec im;
  Optional(n, "noise_sigma", &im.noise_sigma, [](const Node& v) { return v.NonNegative(); });
  Optional(n, "motion_blur", &im.motion_blur, [](const Node& v) { return v.Bool(); });
  Optional(n, "exposure", &im.exposure, [](const Node& v) {
    const double e = v.Number();
    if (!(e > 0 && e <= 1)) v.Fail("a fraction of the frame period in (0, 1]");
    return e;
  });
  Optional(n, "ambient", &im.ambient, [](const Node& v) { return v.Fraction(); });
  Optional(n, "light_dir", &im.light_dir, [](const Node& v) {
    const Eigen::Vector3d d = v.Vec3();
    if (d.norm() < 1e-9) v.Fail("a non-zero direction");
    return d;
  });
  Optional(n, "compression", &im.compression, [](const Node& v) { return ReadCompression(v); });
  Optional(n, "rolling_shutter_s", &im.rolling_shutter_s,
           [fps](const Node& v) { return FramePeriodShare(v, fps); });
  if (n.Has("auto_exposure")) {
    const Node ae = n.Child("auto_exposure");
    ae.WarnUnknownKeys({"target", "rate"});
    im.auto_exposure.on = true;
    const Node target = ae.Child("target");
    im.auto_exposure.target = target.Number();
    if (!(im.auto_exposure.target > 0 && im.auto_exposure.target <= 1)) {
      target.Fail("a mean gray level in (0, 1] of full scale");
    }
    const Node rate = ae.Child("rate");
    im.auto_exposure.rate = rate.Number();
    if (!(im.auto_exposure.rate >= kMinAutoExposureRate && im.auto_exposure.rate <= kMaxAutoExposureRate)) {
      rate.Fail("a fraction of the error corrected per frame from 0.02 to 0.3");
    }
  }
  if (n.Has("flicker")) {
    const Node f = n.Child("flicker");
    f.WarnUnknownKeys({"hz", "depth"});
    im.flicker.on = true;
    const Node hz = f.Child("hz");
    im.flicker.hz = hz.Number();
    if (im.flicker.hz != 100 && im.flicker.hz != 120) hz.Fail("100 or 120 (Hz, twice the mains frequency)");
    const Node depth = f.Child("depth");
    im.flicker.depth = depth.Number();
    if (!(im.flicker.depth >= 0 && im.flicker.depth <= kMaxFlickerDepth)) depth.Fail("a depth from 0 to 0.3");
  }
  Optional(n, "defocus_px", &im.defocus_px, [](const Node& v) {
    const double d = v.NonNegative();
    if (d > kMaxDefocusPx) v.Fail("a blur sigma from 0 to 20 pixels");
    return d;
  });
  Optional(n, "vignetting", &im.vignetting, [](const Node& v) {
    const double d = v.Number();
    if (!(d >= 0 && d <= kMaxVignetting)) v.Fail("a fraction of corner brightness lost from 0 to 0.6");
    return d;
  });
  return im;
}

// A duration in seconds, at most the longest demonstration: a pause of 1e8 s
// overflowed the frame count (to 0 frames, "recognised" with exit 0).
double Seconds(const Node& v, bool zero_ok) {
  const double s = zero_ok ? v.NonNegative() : v.Positive();
  if (s > kMaxDemonstrationS) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "at most %.0f s (the longest demonstration), got %g s",
                  kMaxDemonstrationS, s);
    v.Refuse(buf);
  }
  return s;
}

DemonstratorSpec ReadDemonstrator(const Node& n) {
  n.WarnUnknownKeys({"name", "speed", "pause", "hesitation", "path_noise", "overshoot", "linger", "align",
                     "shake_hz", "shake_amp"});
  DemonstratorSpec d;
  d.name = n.Child("name").String();
  auto positive = [](const Node& v) { return v.Positive(); };
  auto non_negative = [](const Node& v) { return v.NonNegative(); };
  auto fraction = [](const Node& v) { return v.Fraction(); };
  auto seconds = [](const Node& v) { return Seconds(v, /*zero_ok=*/true); };
  Optional(n, "speed", &d.speed_mps, positive);
  Optional(n, "pause", &d.pause_s, seconds);
  Optional(n, "hesitation", &d.hesitation, fraction);
  Optional(n, "path_noise", &d.path_noise_m, non_negative);
  Optional(n, "overshoot", &d.overshoot_m, non_negative);
  Optional(n, "linger", &d.linger_s, seconds);
  Optional(n, "align", &d.align, fraction);
  Optional(n, "shake_hz", &d.shake_hz, positive);
  Optional(n, "shake_amp", &d.shake_amp_m, positive);
  return d;
}

// Carry/slide targets name a block by id; ids are checked against the desk.
TargetSpec ReadTarget(const Node& n, const Scenario& s, int held) {
  n.RequireObject();
  const size_t keys = n.value().size() - (n.Has("gap") ? 1 : 0);
  const bool beside = n.Has("rightOf") || n.Has("leftOf");
  if (keys != 1 || (n.Has("gap") && !beside)) {
    n.Fail(
        "one of {\"rightOf\": id, \"gap\": m (optional)}, {\"leftOf\": id, \"gap\": m (optional)}, {\"to\": "
        "[x, y]}");
  }
  TargetSpec t;
  if (n.Has("gap")) t.gap_m = n.Child("gap").NonNegative();
  if (beside) {
    const bool right = n.Has("rightOf");
    const Node id = n.Child(right ? "rightOf" : "leftOf");
    t.kind = right ? TargetSpec::Kind::kRightOf : TargetSpec::Kind::kLeftOf;
    t.block = id.Id();
    if (!s.FindBlock(t.block)) id.Refuse("unknown block id " + std::to_string(t.block));
    if (t.block == held) id.Refuse("a block cannot be placed beside itself");
  } else if (n.Has("to")) {
    t.kind = TargetSpec::Kind::kTo;
    t.to = n.Child("to").Vec2();
  } else {
    n.Fail("one of {\"rightOf\": id}, {\"leftOf\": id}, {\"to\": [x, y]}");
  }
  return t;
}

// Where every block's centre is at one moment of the script, as the steps
// put it (the nominal motion, without a persona's small align nudges): a
// bump is checked against the desk as it is when the bump comes.
class NominalDesk {
 public:
  explicit NominalDesk(const Scenario& s) : scenario_(s) {
    for (const auto& b : s.blocks)
      centers_[b.id] = Eigen::Vector3d(b.position.x(), b.position.y(), b.size_m / 2);
  }
  const Eigen::Vector3d& Center(int id) const { return centers_.at(id); }
  double Size(int id) const { return scenario_.FindBlock(id)->size_m; }

  void Grasp(int id) { held_ = id; }
  void Release() { held_ = -1; }
  void Lift(double h) { centers_[held_].z() += h; }
  void Lower() { centers_[held_].z() = Size(held_) / 2; }
  void Nudge(const Eigen::Vector2d& d) { centers_[held_].head<2>() += d; }
  void Move(const TargetSpec& t, bool on_table) {
    Eigen::Vector3d& c = centers_[held_];
    if (t.kind == TargetSpec::Kind::kTo) {
      c.head<2>() = t.to;
    } else {
      // Beside block t.block where it is now (as the demonstrator does).
      const Eigen::Vector3d& other = centers_.at(t.block);
      const double side = t.kind == TargetSpec::Kind::kRightOf ? 1.0 : -1.0;
      c.x() = other.x() + side * ((Size(held_) + Size(t.block)) / 2 + t.gap_m);
      c.y() = other.y();
    }
    if (on_table) c.z() = Size(held_) / 2;
  }
  void Bump(int id, const Eigen::Vector2d& by) { centers_[id].head<2>() += by; }

  // Why block `id` cannot slide by `by` from where it is, or "" if it can:
  // it must rest on the table, stay on it and pass no other block or
  // obstacle on its way (checked along the slide, not only at its end).
  std::string BumpProblem(int id, const Eigen::Vector2d& by) const {
    const Eigen::Vector3d& c = centers_.at(id);
    const double half = Size(id) / 2;
    if (std::abs(c.z() - half) > 1e-9) {
      return "block " + std::to_string(id) + " is not resting on the table here (it was released in the air)";
    }
    const Eigen::Vector2d end = c.head<2>() + by;
    const Eigen::Vector2d table_half = scenario_.table.size_m / 2;
    if (std::abs(end.x()) + half > table_half.x() || std::abs(end.y()) + half > table_half.y()) {
      return "the bump would push block " + std::to_string(id) + " off the table (it would end at [" +
             Fixed(end.x()) + ", " + Fixed(end.y()) + "])";
    }
    constexpr int kSamples = 24;
    for (int k = 1; k <= kSamples; ++k) {
      const Eigen::Vector2d p = c.head<2>() + by * (static_cast<double>(k) / kSamples);
      for (const auto& [other, oc] : centers_) {
        if (other == id) continue;
        const double reach = half + Size(other) / 2;
        // Footprints overlap and the other block's bottom is below this one's top.
        if (std::abs(p.x() - oc.x()) < reach && std::abs(p.y() - oc.y()) < reach &&
            oc.z() - Size(other) / 2 < 2 * half) {
          return "the bump would push block " + std::to_string(id) + " into block " + std::to_string(other) +
                 " (at [" + Fixed(oc.x()) + ", " + Fixed(oc.y()) + "] at this point of the script)";
        }
      }
      for (const auto& o : scenario_.obstacles) {
        if (p.x() + half > o.min.x() && p.x() - half < o.max.x() && p.y() + half > o.min.y() &&
            p.y() - half < o.max.y() && o.min.z() < 2 * half) {
          return "the bump would push block " + std::to_string(id) + " into obstacle \"" + o.name + "\"";
        }
      }
    }
    return "";
  }

 private:
  static std::string Fixed(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3f", v);
    return buf;
  }
  const Scenario& scenario_;
  std::map<int, Eigen::Vector3d> centers_;
  int held_ = -1;
};

// Reads the script and checks it can be carried out: a block is held for
// every step that moves one, and released before the next grasp; a bump
// comes with the hand empty and moves a block that stays clear.
std::vector<StepSpec> ReadScript(const Node& n, const Scenario& s) {
  static const char* kStepNames = "grasp, lift, carry, slide, lower, release, shake, pause, nudge or bump";
  const size_t count = n.ArraySize("an array of steps");
  if (count == 0) n.Fail("at least one step");
  if (count > kMaxScriptSteps) {
    n.Refuse(std::to_string(count) + " steps, more than a demonstration has (at most " +
             std::to_string(kMaxScriptSteps) + ")");
  }
  std::vector<StepSpec> steps;
  NominalDesk desk(s);
  int held = -1;
  for (size_t i = 0; i < count; ++i) {
    const Node step = n.At(i);
    step.RequireObject();
    const bool is_bump = step.Has("bump");
    if (step.value().size() != (is_bump ? 2u : 1u)) {
      if (is_bump) step.Fail("{\"bump\": block id, \"by\": [dx, dy]}");
      step.Fail(std::string("an object with one key: ") + kStepNames);
    }
    const std::string key = is_bump ? "bump" : step.value().begin().key();
    const Node arg = step.Child(key);
    StepSpec st;
    auto require_held = [&]() {
      if (held < 0) arg.Refuse("no block is held here (a grasp must come first)");
    };
    if (key == "grasp") {
      st.kind = StepSpec::Kind::kGrasp;
      st.block = arg.Id();
      if (!s.FindBlock(st.block)) arg.Refuse("unknown block id " + std::to_string(st.block));
      if (held >= 0) arg.Refuse("block " + std::to_string(held) + " is still held (release it first)");
      held = st.block;
      desk.Grasp(held);
    } else if (key == "lift") {
      st.kind = StepSpec::Kind::kLift;
      require_held();
      st.value = arg.Positive();
      desk.Lift(st.value);
    } else if (key == "carry" || key == "slide") {
      st.kind = key == "carry" ? StepSpec::Kind::kCarry : StepSpec::Kind::kSlide;
      require_held();
      st.target = ReadTarget(arg, s, held);
      desk.Move(st.target, st.kind == StepSpec::Kind::kSlide);
    } else if (key == "lower" || key == "release") {
      st.kind = key == "lower" ? StepSpec::Kind::kLower : StepSpec::Kind::kRelease;
      if (!arg.Bool()) arg.Fail("true");
      require_held();
      if (st.kind == StepSpec::Kind::kRelease) {
        held = -1;
        desk.Release();
      } else {
        desk.Lower();
      }
    } else if (key == "shake") {
      st.kind = StepSpec::Kind::kShake;
      require_held();
      st.value = Seconds(arg, /*zero_ok=*/false);
    } else if (key == "pause") {
      st.kind = StepSpec::Kind::kPause;
      st.value = Seconds(arg, /*zero_ok=*/true);
    } else if (key == "nudge") {
      st.kind = StepSpec::Kind::kNudge;
      require_held();
      st.nudge = arg.Vec2();
      desk.Nudge(st.nudge);
    } else if (key == "bump") {
      st.kind = StepSpec::Kind::kBump;
      st.block = arg.Id();
      if (!s.FindBlock(st.block)) arg.Refuse("unknown block id " + std::to_string(st.block));
      if (held >= 0) {
        arg.Refuse("block " + std::to_string(held) +
                   " is held here (a bump is made with the empty hand: release it first)");
      }
      const Node by = step.Child("by");
      st.bump_by = by.Vec2();
      if (st.bump_by.norm() > kMaxBumpM + 1e-12) {
        char buf[96];
        std::snprintf(buf, sizeof(buf), "a slide of at most %.2f m, got %.4f m", kMaxBumpM,
                      st.bump_by.norm());
        by.Refuse(buf);
      }
      const std::string problem = desk.BumpProblem(st.block, st.bump_by);
      if (!problem.empty()) by.Refuse(problem);
      desk.Bump(st.block, st.bump_by);
    } else {
      step.Child(key).Refuse(std::string("unknown step (expected ") + kStepNames + ")");
    }
    steps.push_back(st);
  }
  return steps;
}

// The whole demonstration, as the default demonstrator carries the script
// out (lead-in, steps, pauses, tail), lasts at most kMaxDemonstrationS: the
// frame count (duration x fps, at most 864,000) then fits an int and the
// frames fit memory. Names the first step that ends past the limit.
void CheckDuration(const Node& script, const Scenario& s) {
  const Demonstrator demonstrator(s);
  const double total_s = demonstrator.duration_s();
  if (total_s <= kMaxDemonstrationS) return;
  char buf[200];
  for (const auto& t : demonstrator.step_timings()) {
    if (!(t.end_s <= kMaxDemonstrationS)) {
      std::snprintf(
          buf, sizeof(buf),
          "the demonstration would pass %.0f s (the longest allowed; %.0f frames at %g fps) at this step",
          kMaxDemonstrationS, kMaxDemonstrationS * s.fps, s.fps);
      script.At(static_cast<size_t>(t.step)).Refuse(buf);
    }
  }
  std::snprintf(buf, sizeof(buf),
                "the demonstration would last %.0f s, more than the longest allowed (%.0f s)", total_s,
                kMaxDemonstrationS);
  script.Refuse(buf);
}

// A desk that cannot exist: a block standing off the table or inside
// another block or an obstacle. (Every file the format page describes puts
// blocks on the table, apart; these are refused as impossible, not as
// unusual.) Blocks may touch: overlaps under 0.1 mm are rounding.
void CheckDeskIsPossible(const Scenario& s) {
  constexpr double kToleranceM = 1e-4;
  const Eigen::Vector2d table_half = s.table.size_m / 2;
  char buf[200];
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const BlockSpec& b = s.blocks[i];
    const double half = b.size_m / 2;
    const std::string at = "blocks[" + std::to_string(i) + "].position";
    if (std::abs(b.position.x()) + half > table_half.x() + kToleranceM ||
        std::abs(b.position.y()) + half > table_half.y() + kToleranceM) {
      std::snprintf(buf, sizeof(buf),
                    "block %d (edge %.3f m) at [%.3f, %.3f] stands off the %.3f x %.3f m table", b.id,
                    b.size_m, b.position.x(), b.position.y(), s.table.size_m.x(), s.table.size_m.y());
      throw ScenarioError(at, buf);
    }
    for (size_t k = 0; k < i; ++k) {
      const BlockSpec& o = s.blocks[k];
      const double reach = half + o.size_m / 2 - kToleranceM;
      if (std::abs(b.position.x() - o.position.x()) < reach &&
          std::abs(b.position.y() - o.position.y()) < reach) {
        std::snprintf(buf, sizeof(buf), "block %d overlaps block %d (blocks[%zu], at [%.3f, %.3f])", b.id,
                      o.id, k, o.position.x(), o.position.y());
        throw ScenarioError(at, buf);
      }
    }
    for (size_t k = 0; k < s.obstacles.size(); ++k) {
      const ObstacleSpec& o = s.obstacles[k];
      if (b.position.x() + half > o.min.x() + kToleranceM &&
          b.position.x() - half < o.max.x() - kToleranceM &&
          b.position.y() + half > o.min.y() + kToleranceM &&
          b.position.y() - half < o.max.y() - kToleranceM && o.min.z() < b.size_m - kToleranceM &&
          o.max.z() > kToleranceM) {
        std::snprintf(buf, sizeof(buf), "block %d stands inside obstacle \"%s\" (obstacles[%zu])", b.id,
                      o.name.c_str(), k);
        throw ScenarioError(at, buf);
      }
    }
  }
}

// How far (m) a bystander's sweep must rise so that its hand, underside at
// the requested height, touches no block: the highest any block's top (plus
// kBystanderClearanceM) comes over the hand's underside wherever the hand
// is above the block, over the reach in, the sweep and the withdrawal, with
// the blocks where the demonstrator has them at that moment (a block
// carried under the sweep counts where it is carried). 0 when the hand
// clears every block. `block` is the block that needed the most.
double BystanderRaiseM(const BystanderSpec& requested, const Scenario& s, const Demonstrator& demonstrator,
                       int* block) {
  const DemonstratorOptions options;
  const auto& timings = demonstrator.step_timings();
  const double script_begin_s = timings.empty() ? options.lead_in_s : timings.front().begin_s;
  const double enter_s = script_begin_s + requested.start_s - kBystanderReachS;
  const double leave_s = script_begin_s + requested.start_s + requested.duration_s + kBystanderReachS;
  // The hand as drawn (render_scene.cc): hand_width_m across, from the
  // wrist to 3 cm beyond the palm along the hand (towards -y, the hand
  // reaching in from the far edge), its underside the fingertips,
  // kBystanderHandDepthM under the palm centre.
  const double half_width_m = 0.5 * ArmState().hand_width_m;
  const double beyond_palm_m = 0.03;
  double raise_m = 0;
  *block = -1;
  constexpr double kStepS = 1.0 / 120;  // finer than a frame: the hand moves < 1 cm per step
  for (double t = enter_s; t <= leave_s + 1e-9; t += kStepS) {
    const std::optional<ArmState> arm = BystanderAt(requested, s, options, script_begin_s, t);
    if (!arm) continue;
    const Eigen::Vector3d& palm = arm->palm_in_world;
    const double y_min = palm.y() - beyond_palm_m;
    const double y_max = std::max(palm.y(), arm->wrist_in_world.y());
    const double underside_m = palm.z() - kBystanderHandDepthM;
    const DeskState desk = demonstrator.StateAt(t);
    for (size_t i = 0; i < desk.blocks.size() && i < s.blocks.size(); ++i) {
      const BlockState& b = desk.blocks[i];
      // Half the block's diagonal: it may be turned.
      const double reach_m = 0.5 * std::sqrt(2.0) * s.blocks[i].size_m;
      const Eigen::Vector3d& c = b.center_in_world;
      if (c.x() + reach_m < palm.x() - half_width_m || c.x() - reach_m > palm.x() + half_width_m) continue;
      if (c.y() + reach_m < y_min || c.y() - reach_m > y_max) continue;
      const double top_m = c.z() + 0.5 * s.blocks[i].size_m;
      const double need_m = top_m + kBystanderClearanceM - underside_m;
      if (need_m > raise_m) {
        raise_m = need_m;
        *block = b.id;
      }
    }
  }
  return raise_m;
}

// Bystanders: each window inside the script's time (as the default
// demonstrator carries the script out), palms over the table, one
// bystander after another. A height is the hand's underside, a request:
// a sweep that would touch a block is raised just enough to clear it, with
// a warning (never refused for it).
std::vector<BystanderSpec> ReadBystanders(const Node& n, const Scenario& s) {
  const size_t count = n.ArraySize("an array of bystanders");
  std::vector<BystanderSpec> out;
  if (count == 0) return out;
  const Demonstrator demonstrator(s);
  const auto& timings = demonstrator.step_timings();
  const double script_s = timings.empty() ? 0.0 : timings.back().end_s - timings.front().begin_s;
  const Eigen::Vector2d table_half = s.table.size_m / 2;
  char buf[160];
  for (size_t i = 0; i < count; ++i) {
    const Node b = n.At(i);
    b.WarnUnknownKeys({"start", "duration", "from", "to", "height"});
    BystanderSpec spec;
    spec.start_s = b.Child("start").NonNegative();
    spec.duration_s = b.Child("duration").Positive();
    for (const char* key : {"from", "to"}) {
      const Node p = b.Child(key);
      const Eigen::Vector2d xy = p.Vec2();
      if (std::abs(xy.x()) > table_half.x() || std::abs(xy.y()) > table_half.y()) {
        std::snprintf(buf, sizeof(buf), "a point on the desk (|x| <= %.3f, |y| <= %.3f)", table_half.x(),
                      table_half.y());
        p.Fail(buf);
      }
      (std::string(key) == "from" ? spec.from : spec.to) = xy;
    }
    const Node height = b.Child("height");
    const double underside_m = height.Positive();
    if (underside_m < kBystanderLowestUndersideM - 1e-9 || underside_m > kBystanderHighestUndersideM + 1e-9) {
      std::snprintf(buf, sizeof(buf), "a height of the hand's underside from %.2f m to %.0f m",
                    kBystanderLowestUndersideM, kBystanderHighestUndersideM);
      height.Fail(buf);
    }
    // BystanderSpec::height_m is the palm centre, which the arm is drawn
    // from.
    spec.height_m = underside_m + kBystanderHandDepthM;
    if (spec.start_s + spec.duration_s > script_s + 1e-9) {
      std::snprintf(buf, sizeof(buf), "the window %.2f..%.2f s ends after the script, which lasts %.2f s",
                    spec.start_s, spec.start_s + spec.duration_s, script_s);
      b.Child("duration").Refuse(buf);
    }
    int touched = -1;
    const double raise_m = BystanderRaiseM(spec, s, demonstrator, &touched);
    if (raise_m > 0) {
      spec.height_m += raise_m;
      std::snprintf(buf, sizeof(buf),
                    "the hand at %.3f m would touch block %d; the sweep is raised by %.3f m to %.3f m (its "
                    "underside)",
                    underside_m, touched, raise_m, spec.height_m - kBystanderHandDepthM);
      height.Warn(buf);
    }
    if (!out.empty()) {
      const BystanderSpec& prev = out.back();
      const double free_s = prev.start_s + prev.duration_s + 2 * kBystanderReachS;
      if (spec.start_s < free_s - 1e-9) {
        std::snprintf(
            buf, sizeof(buf),
            "starts at %.2f s, before bystander %zu has withdrawn and the next can reach in (%.2f s)",
            spec.start_s, i - 1, free_s);
        b.Child("start").Refuse(buf);
      }
    }
    out.push_back(spec);
  }
  return out;
}

// Events: a camera knocked or the lighting changed, at a time counted from
// the script's start (as for bystanders). One that starts after the
// demonstration is over changes nothing anyone sees: a warning, not a
// refusal, since the page sets no such limit.
std::vector<EventSpec> ReadEvents(const Node& n, const Scenario& s, std::vector<std::string>* warnings) {
  const size_t count = n.ArraySize("an array of events");
  std::vector<EventSpec> out;
  if (count == 0) return out;
  const Demonstrator demonstrator(s);
  const auto& timings = demonstrator.step_timings();
  const double script_begin_s = timings.empty() ? 0.0 : timings.front().begin_s;
  const double after_script_s = demonstrator.duration_s() - script_begin_s;
  for (size_t i = 0; i < count; ++i) {
    const Node e = n.At(i);
    e.RequireObject();
    EventSpec spec;
    spec.at_s = Seconds(e.Child("at"), /*zero_ok=*/true);
    const bool bump = e.Has("camera_bump");
    const bool light = e.Has("light");
    if (bump == light) e.Fail("an event with one of \"camera_bump\" or \"light\"");
    if (bump) {
      e.WarnUnknownKeys({"at", "camera_bump", "rotate_deg", "shift_m", "duration"});
      spec.kind = EventSpec::Kind::kCameraBump;
      spec.duration_s = kDefaultCameraBumpS;
      const Node which = e.Child("camera_bump");
      const std::string side = which.String();
      if (side == "left") {
        spec.camera = 0;
      } else if (side == "right") {
        spec.camera = 1;
      } else {
        which.Fail("\"left\" (cameras[0]) or \"right\" (cameras[1])");
      }
      if (e.Has("rotate_deg")) {
        const Node r = e.Child("rotate_deg");
        spec.rotate_deg = r.Vec3();
        if ((spec.rotate_deg.array().abs() > kMaxBumpRotateDeg).any()) {
          r.Fail("three angles [rx, ry, rz] of at most 3 degrees each");
        }
      }
      if (e.Has("shift_m")) {
        const Node sh = e.Child("shift_m");
        spec.shift_m = sh.Vec3();
        if ((spec.shift_m.array().abs() > kMaxBumpShiftM).any()) {
          sh.Fail("three shifts [dx, dy, dz] of at most 0.02 m each");
        }
      }
    } else {
      e.WarnUnknownKeys({"at", "light", "duration"});
      spec.kind = EventSpec::Kind::kLight;
      spec.duration_s = kDefaultLightChangeS;
      const Node l = e.Child("light");
      l.WarnUnknownKeys({"ambient", "light_dir"});
      if (!l.Has("ambient") && !l.Has("light_dir")) l.Fail("an object with \"ambient\" and/or \"light_dir\"");
      if (l.Has("ambient")) {
        spec.has_ambient = true;
        spec.ambient = l.Child("ambient").Fraction();
      }
      if (l.Has("light_dir")) {
        const Node d = l.Child("light_dir");
        spec.has_light_dir = true;
        spec.light_dir = d.Vec3();
        if (spec.light_dir.norm() < 1e-9) d.Fail("a non-zero direction");
      }
    }
    if (e.Has("duration")) spec.duration_s = Seconds(e.Child("duration"), /*zero_ok=*/true);
    if (spec.at_s > after_script_s) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "%s.at: %.2f s is after the demonstration's end (%.2f s after the script's start); the "
                    "event changes nothing",
                    e.path().c_str(), spec.at_s, after_script_s);
      warnings->push_back(buf);
    }
    out.push_back(spec);
  }
  return out;
}

// Expected actions are "name(a)" or "name(a,b)" over the six primitives,
// naming blocks that exist.
void CheckExpectedAction(const Node& n, const Scenario& s) {
  static const std::regex kAction(
      R"(^\s*(moveUp|moveDown|moveLeft|moveRight|placeLeftOf|placeRightOf)\s*\(\s*(\d+)\s*(?:,\s*(\d+)\s*)?\)\s*$)");
  const std::string text = n.String();
  std::smatch m;
  if (!std::regex_match(text, m, kAction)) {
    n.Fail("an action like \"moveUp(1)\" or \"placeRightOf(1,4)\"");
  }
  const bool place = m[1].str().rfind("place", 0) == 0;
  if (place != m[3].matched) {
    n.Fail(place ? "two block ids for a place action" : "one block id for a move action");
  }
  for (int g : {2, 3}) {
    if (m[g].matched && !s.FindBlock(std::stoi(m[g].str()))) {
      n.Refuse("unknown block id " + m[g].str());
    }
  }
}

ExpectedSpec ReadExpected(const Node& n, const Scenario& s) {
  n.WarnUnknownKeys({"actions", "registered"});
  ExpectedSpec e;
  const Node actions = n.Child("actions");
  const size_t count = actions.ArraySize("an array of action strings");
  for (size_t i = 0; i < count; ++i) {
    CheckExpectedAction(actions.At(i), s);
    std::string text = actions.At(i).String();
    text.erase(std::remove_if(text.begin(), text.end(), ::isspace), text.end());
    e.actions.push_back(text);
  }
  if (n.Has("registered")) {
    const Node reg = n.Child("registered");
    const size_t rc = reg.ArraySize("an array of block ids");
    for (size_t i = 0; i < rc; ++i) {
      const int id = reg.At(i).Id();
      if (!s.FindBlock(id)) reg.At(i).Refuse("unknown block id " + std::to_string(id));
      e.registered.push_back(id);
    }
  }
  return e;
}

// Ids must be unique: blocks among blocks, tags across the whole scene.
void CheckUniqueIds(const Node& root, const Scenario& s) {
  std::set<int> block_ids;
  std::map<int, std::string> tag_owner;
  auto claim_tag = [&](int tag, const std::string& where) {
    auto [it, fresh] = tag_owner.emplace(tag, where);
    if (!fresh) {
      throw ScenarioError(where, "tag id " + std::to_string(tag) + " is already used by " + it->second +
                                     " (tag ids are unique across the scene)");
    }
  };
  for (size_t i = 0; i < s.table.markers.size(); ++i) {
    claim_tag(s.table.markers[i].tag, "table.markers[" + std::to_string(i) + "].tag");
  }
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const std::string at = "blocks[" + std::to_string(i) + "]";
    if (!block_ids.insert(s.blocks[i].id).second) {
      throw ScenarioError(at + ".id", "block id " + std::to_string(s.blocks[i].id) + " appears twice");
    }
    for (const auto& [face, tag] : s.blocks[i].tags) {
      claim_tag(tag, at + ".tags." + BlockFaceName(face));
    }
  }
  (void)root;
}

Scenario ReadScenario(const json& doc, const std::string& source, std::vector<std::string>* warnings) {
  const Node root(doc, "", warnings);
  if (!doc.is_object())
    throw ScenarioError("(document)", std::string("expected an object, got ") + TypeName(doc));
  static const std::set<std::string> kTopKeys = {"format", "name",       "seed",    "fps",     "table",
                                                 "blocks", "obstacles",  "cameras", "imaging", "demonstrator",
                                                 "script", "bystanders", "events",  "expected"};
  for (const auto& item : doc.items()) {
    if (!kTopKeys.count(item.key())) warnings->push_back(item.key() + ": unknown top-level key ignored");
  }
  Scenario s;
  s.source = source;
  const Node format = root.Child("format");
  if (format.String() != kFormat) format.Fail(std::string("\"") + kFormat + "\"");
  s.name = root.Child("name").String();
  if (s.name.empty()) root.Child("name").Fail("a non-empty name");
  s.seed = root.Child("seed").Integer();
  if (root.Has("fps")) {
    const Node fps = root.Child("fps");
    s.fps = fps.Number();
    if (!(s.fps >= 1 && s.fps <= 240)) fps.Fail("frames per second from 1 to 240");
  }
  s.table = ReadTable(root.Child("table"));
  const Node blocks = root.Child("blocks");
  const size_t block_count = blocks.ArraySize("an array of blocks");
  if (block_count == 0) blocks.Fail("at least one block");
  if (block_count > kMaxScenarioBlocks) {
    blocks.Refuse(std::to_string(block_count) + " blocks, more than a desk holds (at most " +
                  std::to_string(kMaxScenarioBlocks) + ")");
  }
  for (size_t i = 0; i < block_count; ++i) s.blocks.push_back(ReadBlock(blocks.At(i)));
  if (root.Has("obstacles")) {
    const Node obstacles = root.Child("obstacles");
    const size_t oc = obstacles.ArraySize("an array of obstacles");
    if (oc > kMaxScenarioObstacles) {
      obstacles.Refuse(std::to_string(oc) + " obstacles, at most " + std::to_string(kMaxScenarioObstacles));
    }
    for (size_t i = 0; i < oc; ++i) s.obstacles.push_back(ReadObstacle(obstacles.At(i)));
  }
  const Node cameras = root.Child("cameras");
  if (cameras.ArraySize("an array of 2 cameras") != 2) cameras.Fail("exactly 2 cameras");
  for (size_t i = 0; i < 2; ++i) s.cameras[i] = ReadCamera(cameras.At(i), s.fps);
  if (root.Has("imaging")) s.imaging = ReadImaging(root.Child("imaging"), s.fps);
  s.demonstrator = ReadDemonstrator(root.Child("demonstrator"));
  CheckUniqueIds(root, s);
  CheckDeskIsPossible(s);
  s.script = ReadScript(root.Child("script"), s);
  CheckDuration(root.Child("script"), s);
  if (root.Has("bystanders")) s.bystanders = ReadBystanders(root.Child("bystanders"), s);
  if (root.Has("events")) s.events = ReadEvents(root.Child("events"), s, warnings);
  s.expected = ReadExpected(root.Child("expected"), s);
  return s;
}

// Line and column of a byte offset, for parse errors a person can find.
std::string LineColumn(const std::string& text, size_t byte) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

ScenarioLoadResult ParseScenario(const std::string& text, const std::string& source) {
  ScenarioLoadResult result;
  if (text.size() > kMaxScenarioFileBytes) {
    result.status = Status::Error(source + ": " + std::to_string(text.size()) +
                                  " bytes, more than a scenario file has (at most " +
                                  std::to_string(kMaxScenarioFileBytes >> 20) + " MiB)");
    return result;
  }
  json doc;
  // Before the parser: the loader's messages dump values (recursively).
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    result.status = Status::Error(source + ": not a scenario: " + deep);
    return result;
  }
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto colon = what.rfind(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    result.status = Status::Error(source + ": not valid JSON at " + LineColumn(text, e.byte) + ": " + what);
    return result;
  } catch (const json::out_of_range& e) {
    // A number beyond a double ("1e400") is nlohmann's out_of_range.406, not
    // a parse_error (found by tests/fuzz/scenario_loader_fuzzer).
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    result.status = Status::Error(source + ": not valid JSON: " + what);
    return result;
  }
  try {
    result.scenario = ReadScenario(doc, source, &result.warnings);
    for (auto& w : result.warnings) w = source + ": " + w;
  } catch (const ScenarioError& e) {
    result.status = Status::Error(source + ": " + e.what());
    result.scenario = Scenario();
    result.warnings.clear();
  }
  return result;
}

ScenarioLoadResult LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ScenarioLoadResult result;
    result.status = Status::Error(path + ": cannot open the scenario file");
    return result;
  }
  // Refused before it is read: a file far larger than any scenario.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > static_cast<std::streamoff>(kMaxScenarioFileBytes)) {
    ScenarioLoadResult result;
    result.status =
        Status::Error(path + ": " + std::to_string(size) + " bytes, more than a scenario file has (at most " +
                      std::to_string(kMaxScenarioFileBytes >> 20) + " MiB)");
    return result;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    ScenarioLoadResult result;
    result.status = Status::Error(path + ": read error");
    return result;
  }
  return ParseScenario(buffer.str(), path);
}

}  // namespace heed
