#include "engine/eval/devset_parts.h"

#include "engine/sim/demonstrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

namespace heed::devset {

using nlohmann::json;

namespace {

// Five ways people demonstrate, from the paper's discussion of speed and
// imprecision (section V) and Table I (hesitation, aligning after placing).
const Persona kPersonas[] = {
    {"fast", 0.42, 0.15, 0.05, 0.004, 0.018, 0.0, 0.05, 5.0, 0.025},
    {"slow", 0.14, 0.9, 0.10, 0.003, 0.005, 0.7, 0.10, 2.5, 0.040},
    {"hesitant", 0.22, 0.6, 0.7, 0.006, 0.010, 0.3, 0.20, 3.0, 0.030},
    {"sloppy", 0.32, 0.25, 0.20, 0.012, 0.025, 0.1, 0.70, 4.0, 0.035},
    {"careful", 0.19, 0.5, 0.05, 0.002, 0.003, 0.25, 0.35, 3.5, 0.030},
};

constexpr int kTagIdsInFamily = 587;  // tag36h11

}  // namespace

const std::vector<Persona>& Personas() {
  static const std::vector<Persona> personas(std::begin(kPersonas), std::end(kPersonas));
  return personas;
}

std::string HexColor(double r, double g, double b) {
  char buf[8];
  auto c = [](double v) { return static_cast<int>(std::clamp(v, 0.0, 1.0) * 255 + 0.5); };
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c(r), c(g), c(b));
  return buf;
}

double Round(double v, double step) { return std::round(v / step) / std::round(1 / step); }

void Mirror(Desk* desk) {
  for (auto& [id, p] : desk->blocks) p[0] = -p[0];
  for (auto& o : desk->obstacles) {
    const double min_x = o["min"][0], max_x = o["max"][0];
    o["min"][0] = -max_x;
    o["max"][0] = -min_x;
  }
  for (auto& step : desk->script) {
    for (const char* key : {"carry", "slide"}) {
      if (!step.contains(key)) continue;
      json& t = step[key];
      if (t.contains("rightOf")) {
        t["leftOf"] = t["rightOf"];
        t.erase("rightOf");
      } else if (t.contains("leftOf")) {
        t["rightOf"] = t["leftOf"];
        t.erase("leftOf");
      } else if (t.contains("to")) {
        t["to"][0] = -t["to"][0].get<double>();
      }
    }
    if (step.contains("nudge")) step["nudge"][0] = -step["nudge"][0].get<double>();
  }
  for (auto& a : desk->actions) {
    const std::string name = a.substr(0, a.find('('));
    const std::string rest = a.substr(a.find('('));
    static const std::map<std::string, std::string> kSwap = {{"moveLeft", "moveRight"},
                                                             {"moveRight", "moveLeft"},
                                                             {"placeLeftOf", "placeRightOf"},
                                                             {"placeRightOf", "placeLeftOf"}};
    auto it = kSwap.find(name);
    if (it != kSwap.end()) a = it->second + rest;
  }
}

void AddExtraBlocks(Draw& d, double size, int count, Desk* desk) {
  int next_id = 5;
  for (int tries = 0; count > 0 && tries < 200; ++tries) {
    const double x = d.Uniform(-0.4, 0.4);
    const double y = d.Chance(0.5) ? d.Uniform(-0.2, -0.12) : d.Uniform(0.17, 0.24);
    bool clear = std::abs(x) < 0.5;
    for (const auto& [id, p] : desk->blocks) {
      if (std::hypot(p[0] - x, p[1] - y) < 2.2 * size) clear = false;
    }
    for (const auto& o : desk->obstacles) {
      if (x > o["min"][0].get<double>() - size && x < o["max"][0].get<double>() + size &&
          y > o["min"][1].get<double>() - size && y < o["max"][1].get<double>() + size) {
        clear = false;
      }
    }
    if (!clear) continue;
    desk->blocks.push_back({next_id++, {x, y}});
    --count;
  }
}

json Camera(Draw& d, const char* name, double side, int width, int height) {
  const double f = d.Uniform(455, 505);
  // The draws come first and in a fixed order, so a larger image has the
  // same camera pose; it keeps the vertical field of view of 640x480 and
  // widens the horizontal one to the image's aspect.
  const double fy = f * d.Uniform(0.995, 1.005), dcx = d.Uniform(-6, 6), dcy = d.Uniform(-6, 6);
  const double scale = height / 480.0;
  json cam = {
      {"name", name},
      {"size", {width, height}},
      {"fx", Round(f * scale, 0.1)},
      {"fy", Round(fy * scale, 0.1)},
      {"cx", Round((320 + dcx) * scale + (width - 640 * scale) / 2, 0.1)},
      {"cy", Round((240 + dcy) * scale, 0.1)},
      {"position",
       {Round(side * d.Uniform(0.3, 0.4)), Round(d.Uniform(-0.66, -0.54)), Round(d.Uniform(0.9, 1.0))}},
      {"look_at", {Round(d.Uniform(-0.03, 0.03)), Round(d.Uniform(-0.06, 0.0)), 0.0}}};
  if (d.Chance(0.4)) {
    cam["distortion"] = {Round(d.Uniform(-0.06, 0.04), 1e-4), Round(d.Uniform(-0.01, 0.01), 1e-4), 0.0, 0.0,
                         0.0};
  }
  return cam;
}

json DemonstratorDoc(Draw& d, const Persona& p) {
  return {{"name", p.name},
          {"speed", Round(d.Around(p.speed, 0.15), 0.001)},
          {"pause", Round(d.Around(p.pause, 0.2), 0.01)},
          {"hesitation", Round(std::min(1.0, d.Around(p.hesitation, 0.2)), 0.01)},
          {"path_noise", Round(d.Around(p.path_noise, 0.2), 0.0005)},
          {"overshoot", Round(d.Around(p.overshoot, 0.2), 0.0005)},
          {"linger", Round(d.Around(p.linger, 0.2), 0.01)},
          {"align", Round(std::min(1.0, d.Around(p.align, 0.2)), 0.01)},
          {"shake_hz", Round(d.Around(p.shake_hz, 0.1), 0.1)},
          {"shake_amp", Round(d.Around(p.shake_amp, 0.1), 0.001)}};
}

json DressDesk(Draw& d, const Desk& desk, const Persona& persona, const std::string& name, long long seed,
               double size, int image_width, int image_height) {
  std::vector<int> tag_pool(kTagIdsInFamily);
  std::iota(tag_pool.begin(), tag_pool.end(), 0);
  std::shuffle(tag_pool.begin(), tag_pool.end(), d.rng());
  size_t next_tag = 0;

  json doc = {{"format", "heed-scenario/1"}, {"name", name}, {"seed", seed}, {"fps", 30}};
  const double marker = Round(d.Uniform(0.05, 0.07), 0.001);
  const double mx = Round(d.Uniform(0.43, 0.47)), my = Round(d.Uniform(0.26, 0.30));
  json markers = json::array();
  for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    markers.push_back({{"tag", tag_pool[next_tag++]}, {"center", {sx * mx, sy * my}}, {"size", marker}});
  }
  const double shade = d.Uniform(0.78, 0.9);
  doc["table"] = {
      {"size", {1.2, 0.8}}, {"color", HexColor(shade, shade * 0.96, shade * 0.88)}, {"markers", markers}};

  json blocks = json::array();
  for (const auto& [id, p] : desk.blocks) {
    json tags;
    for (const char* face : {"top", "front", "right", "back", "left"}) tags[face] = tag_pool[next_tag++];
    const double h = d.Uniform(0, 1);
    blocks.push_back({{"id", id},
                      {"size", Round(size * d.Uniform(0.97, 1.03), 0.001)},
                      {"position", {Round(p[0]), Round(p[1])}},
                      {"color", HexColor(0.3 + 0.6 * h, 0.3 + 0.5 * (1 - h), d.Uniform(0.2, 0.8))},
                      {"tags", tags}});
  }
  doc["blocks"] = blocks;
  if (!desk.obstacles.empty()) doc["obstacles"] = desk.obstacles;
  json left = Camera(d, "left", -1, image_width, image_height);
  json right = Camera(d, "right", 1, image_width, image_height);
  doc["cameras"] = {left, right};
  doc["imaging"] = {
      {"noise_sigma", Round(d.Uniform(1.0, 3.5), 0.1)},
      {"motion_blur", true},
      {"exposure", Round(d.Uniform(0.3, 0.6), 0.01)},
      {"ambient", Round(d.Uniform(0.3, 0.45), 0.01)},
      {"light_dir", {Round(d.Uniform(-0.5, 0.5), 0.01), Round(d.Uniform(-0.6, -0.2), 0.01), 1.0}}};
  doc["demonstrator"] = DemonstratorDoc(d, persona);
  doc["script"] = desk.script;
  doc["expected"] = {{"actions", desk.actions}, {"registered", desk.registered}};
  return doc;
}

Scenario ParseOrThrow(const json& doc) {
  const ScenarioLoadResult r = ParseScenario(doc.dump(), doc["name"].get<std::string>());
  if (!r.status.ok()) throw std::runtime_error("devset: " + r.status.message());
  return r.scenario;
}

namespace {

// Clearances the generator keeps, beyond what the loader demands, so that
// a persona's align nudges (up to 2 x 8 mm) cannot make a bump touch a
// block the loader's nominal positions call free.
constexpr double kBumpClearanceM = 0.02;
constexpr double kTableMarginM = 0.05;
constexpr double kHandClearanceM = 0.01;

// Where every block is just before script step `k` (or at the end).
std::map<int, Eigen::Vector3d> CentersBefore(const Scenario& sc, size_t k) {
  const Demonstrator demo(sc);
  const double t_s = k < demo.step_timings().size() ? demo.step_timings()[k].begin_s : demo.duration_s();
  std::map<int, Eigen::Vector3d> out;
  for (const auto& b : demo.StateAt(t_s).blocks) out[b.id] = b.center_in_world;
  return out;
}

// Script indices a distraction may come before: the start, and after every
// release (between steps, with the hand empty).
std::vector<size_t> BetweenSteps(const json& script) {
  std::vector<size_t> out = {0};
  for (size_t i = 0; i < script.size(); ++i) {
    if (script[i].contains("release")) out.push_back(i + 1);
  }
  return out;
}

bool BoxesOverlap(const Eigen::Vector2d& a_min, const Eigen::Vector2d& a_max, const Eigen::Vector2d& b_min,
                  const Eigen::Vector2d& b_max) {
  return a_min.x() < b_max.x() && b_min.x() < a_max.x() && a_min.y() < b_max.y() && b_min.y() < a_max.y();
}

// Whether block `id` may slide by `by` from where it is with room to spare:
// it stays well on the table, keeps kBumpClearanceM from every other block
// along the way, and the hand coming down beside it and sweeping (the
// demonstrator's bump geometry) touches no other block or obstacle.
bool BumpIsClear(const Scenario& sc, const std::map<int, Eigen::Vector3d>& centers, int id,
                 const Eigen::Vector2d& by) {
  const DemonstratorOptions options;
  const double size = sc.FindBlock(id)->size_m;
  const Eigen::Vector2d c = centers.at(id).head<2>();
  const Eigen::Vector2d end = c + by;
  const Eigen::Vector2d half_table = sc.table.size_m / 2;
  if (std::abs(end.x()) + size / 2 > half_table.x() - kTableMarginM ||
      std::abs(end.y()) + size / 2 > half_table.y() - kTableMarginM) {
    return false;
  }
  const Eigen::Vector2d dir = by.normalized();
  const double hand_half_width = 0.5 * ArmState().hand_width_m;
  const double reach =
      hand_half_width * std::abs(dir.x()) +
      (dir.y() > 0 ? options.bump_hand_half_thickness_m : options.bump_finger_reach_m) * std::abs(dir.y()) +
      0.5 * size * (std::abs(dir.x()) + std::abs(dir.y())) + options.bump_run_up_m;
  const Eigen::Vector2d palm0 = c - dir * reach;
  for (int k = 0; k <= 10; ++k) {
    const double f = k / 10.0;
    const Eigen::Vector2d p = c + f * by;
    const Eigen::Vector2d palm = palm0 + f * (options.bump_run_up_m + by.norm()) * dir;
    const Eigen::Vector2d hand_min(palm.x() - hand_half_width, palm.y() - options.bump_finger_reach_m);
    const Eigen::Vector2d hand_max(palm.x() + hand_half_width, palm.y() + options.bump_hand_half_thickness_m);
    for (const auto& [other, oc] : centers) {
      if (other == id) continue;
      const double other_half = sc.FindBlock(other)->size_m / 2;
      const Eigen::Vector2d o = oc.head<2>();
      if ((p - o).cwiseAbs().maxCoeff() < size / 2 + other_half + kBumpClearanceM) return false;
      const Eigen::Vector2d margin = Eigen::Vector2d::Constant(other_half + kHandClearanceM);
      if (BoxesOverlap(hand_min, hand_max, o - margin, o + margin)) return false;
    }
    for (const auto& ob : sc.obstacles) {
      const Eigen::Vector2d margin = Eigen::Vector2d::Constant(kHandClearanceM);
      const Eigen::Vector2d ob_min = ob.min.head<2>() - margin, ob_max = ob.max.head<2>() + margin;
      if (BoxesOverlap(hand_min, hand_max, ob_min, ob_max)) return false;
      if (BoxesOverlap(p - Eigen::Vector2d::Constant(size / 2), p + Eigen::Vector2d::Constant(size / 2),
                       ob_min, ob_max)) {
        return false;
      }
    }
  }
  return true;
}

// The task is still the one the expected actions describe, with room to
// spare: every carry goes the same way (left or right) at least 5 cm, and
// whenever the hand is empty no two blocks touch.
struct Outcome {
  std::vector<double> carry_dx;
  bool blocks_clear = true;
};

Outcome Simulate(const Scenario& sc) {
  Outcome out;
  const Demonstrator demo(sc);
  const auto& timings = demo.step_timings();
  for (size_t i = 0; i < sc.script.size(); ++i) {
    const StepSpec& step = sc.script[i];
    const DeskState before = demo.StateAt(timings[i].begin_s);
    const DeskState after = demo.StateAt(timings[i].end_s);
    if (step.kind == StepSpec::Kind::kCarry) {
      for (size_t b = 0; b < before.blocks.size(); ++b) {
        if (before.blocks[b].held) {
          out.carry_dx.push_back(after.blocks[b].center_in_world.x() - before.blocks[b].center_in_world.x());
        }
      }
    }
    if (step.kind == StepSpec::Kind::kRelease || i + 1 == sc.script.size()) {
      const DeskState rest =
          demo.StateAt(i + 1 < timings.size() ? timings[i + 1].begin_s : demo.duration_s());
      for (size_t a = 0; a < rest.blocks.size(); ++a) {
        for (size_t b = a + 1; b < rest.blocks.size(); ++b) {
          const double reach = 0.5 * (sc.blocks[a].size_m + sc.blocks[b].size_m) + 0.003;
          if ((rest.blocks[a].center_in_world - rest.blocks[b].center_in_world)
                      .head<2>()
                      .cwiseAbs()
                      .maxCoeff() < reach &&
              std::abs(rest.blocks[a].center_in_world.z() - rest.blocks[b].center_in_world.z()) < reach) {
            out.blocks_clear = false;
          }
        }
      }
    }
  }
  return out;
}

bool SameTask(const Outcome& plain, const Outcome& now) {
  if (!now.blocks_clear || plain.carry_dx.size() != now.carry_dx.size()) return false;
  for (size_t i = 0; i < plain.carry_dx.size(); ++i) {
    if ((plain.carry_dx[i] > 0) != (now.carry_dx[i] > 0) || std::abs(now.carry_dx[i]) < 0.05) return false;
  }
  return true;
}

std::set<int> GraspedBlocks(const json& script) {
  std::set<int> out;
  for (const auto& step : script) {
    if (step.contains("grasp")) out.insert(step["grasp"].get<int>());
  }
  return out;
}

// Adds one bump of a block from `candidates` somewhere between steps; the
// slide is 2-4.5 cm in a random direction that keeps the desk clear and
// the task what it was. Returns false if no placement works.
bool AddBump(Draw& d, const std::vector<int>& candidates, const Outcome& plain, json* doc) {
  std::vector<size_t> points = BetweenSteps((*doc)["script"]);
  for (int attempt = 0; attempt < 60; ++attempt) {
    const size_t k = points[static_cast<size_t>(d.Uniform(0, points.size() - 1e-9))];
    const int id = candidates[static_cast<size_t>(d.Uniform(0, candidates.size() - 1e-9))];
    const Scenario sc = ParseOrThrow(*doc);
    const auto centers = CentersBefore(sc, k);
    for (int tries = 0; tries < 12; ++tries) {
      const double angle = d.Uniform(0, 2 * 3.14159265358979323846);
      const double length = d.Uniform(0.02, 0.045);
      const Eigen::Vector2d by(Round(length * std::cos(angle)), Round(length * std::sin(angle)));
      if (!BumpIsClear(sc, centers, id, by)) continue;
      json candidate = *doc;
      candidate["script"].insert(candidate["script"].begin() + k,
                                 json{{"bump", id}, {"by", {by.x(), by.y()}}});
      const ScenarioLoadResult r = ParseScenario(candidate.dump(), "candidate");
      if (!r.status.ok() || !SameTask(plain, Simulate(r.scenario))) continue;
      *doc = std::move(candidate);
      return true;
    }
  }
  return false;
}

// Adds a bystander crossing the row of blocks (the row block 4 stands in)
// 5-13 cm in front of it, where the hand comes between the cameras and the
// row's top tags, while the demonstrator waits between steps with the hand
// at rest: a pause long enough for the reach in, the sweep and the
// withdrawal goes into the script there.
bool AddBystander(Draw& d, json* doc) {
  const std::vector<size_t> points = BetweenSteps((*doc)["script"]);
  const size_t k = points[1 + static_cast<size_t>(d.Uniform(0, points.size() - 1 - 1e-9))];
  const double duration = Round(d.Uniform(1.2, 2.4), 0.01);
  const double settle = 0.2;
  const double pause = Round(duration + 2 * kBystanderReachS + 2 * settle, 0.01);
  json candidate = *doc;
  candidate["script"].insert(candidate["script"].begin() + k, json{{"pause", pause}});
  const Scenario sc = ParseOrThrow(candidate);
  const Demonstrator demo(sc);
  const auto& timings = demo.step_timings();
  const double start = Round(timings[k].begin_s - timings[0].begin_s + settle + kBystanderReachS, 0.01);
  const auto centers = CentersBefore(sc, k);
  double min_x = 1, max_x = -1, tallest = 0;
  for (const auto& b : sc.blocks) {
    min_x = std::min(min_x, centers.at(b.id).x());
    max_x = std::max(max_x, centers.at(b.id).x());
    tallest = std::max(tallest, b.size_m);
  }
  const double row_y = centers.at(4).y();
  const double y0 = Round(row_y - d.Uniform(0.05, 0.13)), y1 = Round(row_y - d.Uniform(0.05, 0.13));
  const double x0 = Round(std::max(-0.55, min_x - d.Uniform(0.05, 0.12)));
  const double x1 = Round(std::min(0.55, max_x + d.Uniform(0.05, 0.12)));
  const bool leftwards = d.Chance(0.5);
  // The hand's underside (the format's `height`) 1-6 cm over the tallest
  // block, and no lower than the format's lowest height.
  const double height = Round(
      std::max(kBystanderLowestUndersideM, tallest + kBystanderClearanceM + d.Uniform(0.01, 0.06)), 0.001);
  json bystander = {{"start", start},
                    {"duration", duration},
                    {"from", leftwards ? json{x1, y1} : json{x0, y0}},
                    {"to", leftwards ? json{x0, y0} : json{x1, y1}},
                    {"height", height}};
  if (!candidate.contains("bystanders")) candidate["bystanders"] = json::array();
  candidate["bystanders"].push_back(bystander);
  // Bystanders in start order (the loader wants them one after another).
  std::vector<json> list(candidate["bystanders"].begin(), candidate["bystanders"].end());
  std::sort(list.begin(), list.end(),
            [](const json& a, const json& b) { return a["start"].get<double>() < b["start"].get<double>(); });
  candidate["bystanders"] = list;
  if (!ParseScenario(candidate.dump(), "candidate").status.ok()) return false;
  *doc = std::move(candidate);
  return true;
}

// Which distractions a repetition gets: every desk two or three, each kind
// on 30 of the 50.
struct DistractionPlan {
  bool bump_untouched, bump_task_block, bystander;
};
DistractionPlan PlanFor(int rep) {
  switch ((rep - 1) % 5) {
    case 0:
      return {true, false, true};
    case 1:
      return {false, true, true};
    case 2:
      return {true, true, false};
    case 3:
      return {false, true, true};
    default:
      return {true, true, true};
  }
}

}  // namespace

bool BlocksApartWhenTheHandIsEmpty(const Scenario& sc) { return Simulate(sc).blocks_clear; }

json Distracted(json doc, int rep, long long seed) {
  // A draw of its own, so the desk is exactly the plain set's.
  Draw d(static_cast<unsigned long long>(seed) * 2654435761ull + 14);
  doc["name"] = doc["name"].get<std::string>() + "-distract";
  const Outcome plain = Simulate(ParseOrThrow(doc));
  const std::set<int> grasped = GraspedBlocks(doc["script"]);
  std::vector<int> untouched, task_blocks(grasped.begin(), grasped.end());
  for (const auto& b : doc["blocks"]) {
    if (!grasped.count(b["id"].get<int>())) untouched.push_back(b["id"].get<int>());
  }
  const DistractionPlan plan = PlanFor(rep);
  const std::string name = doc["name"];
  if (plan.bump_untouched && !AddBump(d, untouched, plain, &doc)) {
    throw std::runtime_error("devset: no clear bump of an untouched block in " + name);
  }
  if (plan.bump_task_block && !AddBump(d, task_blocks, plain, &doc)) {
    throw std::runtime_error("devset: no clear bump of a task block in " + name);
  }
  if (plan.bystander && !AddBystander(d, &doc)) {
    throw std::runtime_error("devset: no bystander window in " + name);
  }
  return doc;
}

}  // namespace heed::devset
