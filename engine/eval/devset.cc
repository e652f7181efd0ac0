#include "engine/eval/devset.h"

#include "engine/core/atomic_file.h"
#include "engine/eval/devset_parts.h"

#include <filesystem>
#include <stdexcept>

namespace heed {
namespace {

using devset::Desk;
using devset::Draw;
using devset::Persona;
using devset::Round;
using nlohmann::json;

// Task 1 (paper, section IV-A): block 1 up, left, down to the right of
// block 4; then block 4 up, right, down to the right of block 1. Block 1
// starts right next to block 3 (the Fig. 5(c) trap) and block 2 waits just
// past where block 4 comes to rest (the placeLeftOf(4,2) ambiguity).
Desk Task1Desk(Draw& d, double size, double gap) {
  Desk desk;
  const double y = d.Uniform(0.0, 0.09);
  const double x4 = d.Uniform(-0.33, -0.27);
  const double x2 = x4 + 2 * (size + gap) + size + d.Uniform(0.015, 0.03);
  const double x3 = x2 + d.Uniform(0.13, 0.17);
  const double x1 = x3 + size + d.Uniform(0.008, 0.02);
  auto jitter = [&]() { return d.Uniform(-0.006, 0.006); };
  desk.blocks = {
      {4, {x4, y + jitter()}}, {2, {x2, y + jitter()}}, {3, {x3, y + jitter()}}, {1, {x1, y + jitter()}}};
  const double lift1 = Round(d.Uniform(0.08, 0.12), 0.001), lift4 = Round(d.Uniform(0.08, 0.12), 0.001);
  desk.script = json::array({{{"grasp", 1}},
                             {{"lift", lift1}},
                             {{"carry", {{"rightOf", 4}, {"gap", gap}}}},
                             {{"lower", true}},
                             {{"release", true}},
                             {{"grasp", 4}},
                             {{"lift", lift4}},
                             {{"carry", {{"rightOf", 1}, {"gap", gap}}}},
                             {{"lower", true}},
                             {{"release", true}}});
  desk.actions = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                  "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};
  return desk;
}

// Task 2 (paper, section IV-A): shake block 4 to register it; block 3 left
// to the gray wall; block 1 to the left of block 4, then to its right, where
// it comes to rest between blocks 4 and 3 (the Fig. 5(d) trap).
Desk Task2Desk(Draw& d, double size, double gap) {
  Desk desk;
  const double y = d.Uniform(0.02, 0.08);
  const double x4 = d.Uniform(-0.13, -0.07);
  const double x3_rest = x4 + 2 * size + gap + d.Uniform(0.008, 0.02);
  const double x3 = x3_rest + d.Uniform(0.2, 0.26);
  const double x1 = d.Uniform(0.17, 0.25), y1 = y - d.Uniform(0.13, 0.17);
  const double x2 = d.Uniform(-0.34, -0.26), y2 = y - d.Uniform(0.15, 0.19);
  desk.blocks = {{4, {x4, y}}, {2, {x2, y2}}, {3, {x3, y + d.Uniform(-0.005, 0.005)}}, {1, {x1, y1}}};
  const double wall_x = x3_rest - d.Uniform(0.03, 0.05);
  desk.obstacles.push_back({{"name", "gray wall"},
                            {"min", {Round(wall_x), Round(y + 0.07), 0.0}},
                            {"max", {Round(wall_x + 0.12), Round(y + 0.09), 0.08}},
                            {"color", "#8a8a8a"}});
  const double shake = Round(d.Uniform(1.2, 2.0), 0.01);
  desk.script = json::array({{{"grasp", 4}},
                             {{"shake", shake}},
                             {{"release", true}},
                             {{"grasp", 3}},
                             {{"lift", Round(d.Uniform(0.04, 0.07), 0.001)}},
                             {{"carry", {{"to", {Round(x3_rest), Round(y)}}}}},
                             {{"lower", true}},
                             {{"release", true}},
                             {{"grasp", 1}},
                             {{"lift", Round(d.Uniform(0.08, 0.12), 0.001)}},
                             {{"carry", {{"leftOf", 4}, {"gap", gap}}}},
                             {{"lower", true}},
                             {{"release", true}},
                             {{"grasp", 1}},
                             {{"lift", Round(d.Uniform(0.08, 0.12), 0.001)}},
                             {{"carry", {{"rightOf", 4}, {"gap", gap}}}},
                             {{"lower", true}},
                             {{"release", true}}});
  desk.actions = {"moveUp(3)",    "moveLeft(3)", "moveDown(3)",      "moveUp(1)",
                  "moveLeft(1)",  "moveDown(1)", "placeLeftOf(1,4)", "moveUp(1)",
                  "moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"};
  desk.registered = {4};
  return desk;
}

json ScenarioDoc(int task, const Persona& persona, int rep, long long seed) {
  Draw d(static_cast<unsigned long long>(seed));
  const bool mirrored = rep % 2 == 0;                     // r2, r4
  const int extra_blocks = rep >= 3 ? 1 + (rep % 2) : 0;  // r3: 2, r4: 1, r5: 2
  const double size = Round(d.Uniform(0.05, 0.07), 0.001);
  const double gap = Round(d.Uniform(0.015, 0.025), 0.001);
  Desk desk = task == 1 ? Task1Desk(d, size, gap) : Task2Desk(d, size, gap);
  devset::AddExtraBlocks(d, size, extra_blocks, &desk);
  if (mirrored) devset::Mirror(&desk);

  const std::string name = "task" + std::to_string(task) + "-" + persona.name + "-r" + std::to_string(rep);
  return devset::DressDesk(d, desk, persona, name, seed, size, 640, 480);
}

}  // namespace

bool DevsetOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (repetitions < 1 || repetitions > 100) {
    *error = "repetitions must be from 1 to 100";
    return false;
  }
  return true;
}

const std::vector<std::string>& DevsetPersonaNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& p : devset::Personas()) n.emplace_back(p.name);
    return n;
  }();
  return names;
}

std::vector<DevsetScenario> GenerateDevset(const DevsetOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument("DevsetOptions: " + error);
  std::vector<DevsetScenario> set;
  long long index = 0;
  for (int task : {1, 2}) {
    for (const auto& persona : devset::Personas()) {
      for (int rep = 1; rep <= options.repetitions; ++rep) {
        const long long seed = options.seed * 1000 + (++index);
        json doc = ScenarioDoc(task, persona, rep, seed);
        if (options.distraction) doc = devset::Distracted(std::move(doc), rep, seed);
        set.push_back({doc["name"].get<std::string>() + ".json", std::move(doc)});
      }
    }
  }
  return set;
}

Status WriteDevset(const std::vector<DevsetScenario>& set, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create the folder: " + ec.message());
  for (const auto& s : set) {
    const std::string path = (fs::path(dir) / s.file_name).string();
    const Status written = WriteFileAtomically(path, s.scenario.dump(2) + "\n");
    if (!written.ok()) return written;
  }
  return Status::Ok();
}

}  // namespace heed
