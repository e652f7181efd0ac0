#include "engine/eval/novel_devset.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

using nlohmann::json;

const std::vector<DevsetScenario>& DefaultSet() {
  static const std::vector<DevsetScenario> set = GenerateNovelDevset({});
  return set;
}

Scenario Load(const DevsetScenario& s) {
  const ScenarioLoadResult r = ParseScenario(s.scenario.dump(), s.file_name);
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_TRUE(r.warnings.empty()) << s.file_name;
  return r.scenario;
}

// The expected actions of a demonstration, read off the simulated motion
// rather than the generator's bookkeeping: per manipulation (grasp ..
// release, a shake excepted) of block b, a moveUp if it rose, a moveLeft or
// moveRight by where it went, a moveDown if it came down, and a place if it
// came to rest beside another block (on its +x or -x side, at its y).
std::vector<std::string> ActionsFromMotion(const Scenario& sc) {
  const Demonstrator demo(sc);
  const auto& timings = demo.step_timings();
  std::vector<std::string> out;
  for (size_t i = 0; i < sc.script.size(); ++i) {
    if (sc.script[i].kind != StepSpec::Kind::kGrasp) continue;
    const int b = sc.script[i].block;
    size_t end = i + 1;
    bool shaken = false, lifted = false;
    while (end < sc.script.size() && sc.script[end].kind != StepSpec::Kind::kRelease) {
      shaken |= sc.script[end].kind == StepSpec::Kind::kShake;
      lifted |= sc.script[end].kind == StepSpec::Kind::kLift;
      ++end;
    }
    if (shaken) continue;
    auto center = [&](double t, int id) {
      for (const auto& s : demo.StateAt(t).blocks) {
        if (s.id == id) return s.center_in_world;
      }
      ADD_FAILURE() << "no block " << id;
      return Eigen::Vector3d(Eigen::Vector3d::Zero());
    };
    const double t0 = timings[i].begin_s, t1 = timings[end].end_s;
    const Eigen::Vector3d from = center(t0, b), to = center(t1, b);
    const std::string id = std::to_string(b);
    if (lifted) out.push_back("moveUp(" + id + ")");
    out.push_back((to.x() > from.x() ? "moveRight(" : "moveLeft(") + id + ")");
    if (lifted) out.push_back("moveDown(" + id + ")");
    const double size = sc.FindBlock(b)->size_m;
    for (const auto& other : demo.StateAt(t1).blocks) {
      if (other.id == b) continue;
      const Eigen::Vector3d d = to - other.center_in_world;
      if (std::abs(d.y()) < 0.5 * size && std::abs(d.x()) < size + 0.03 && std::abs(d.x()) > size) {
        out.push_back(std::string(d.x() > 0 ? "placeRightOf(" : "placeLeftOf(") + id + "," +
                      std::to_string(other.id) + ")");
      }
    }
  }
  return out;
}

TEST(NovelDevset, EveryDemonstrationLoadsAndItsExpectedActionsAreWhatItsMotionShows) {
  ASSERT_EQ(DefaultSet().size(), 40u);
  int checked = 0;
  for (const auto& s : DefaultSet()) {
    const Scenario sc = Load(s);
    // A bump may move a place's reference after the place, so the end of a
    // manipulation shows the place only on desks without bumps (the
    // distraction generator checks its own desks keep the task).
    if (s.file_name.find("-distract") != std::string::npos) continue;
    EXPECT_EQ(sc.expected.actions, ActionsFromMotion(sc)) << s.file_name;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(NovelDevset, CoversTheFormatsKindsOfTaskAndMotion) {
  std::map<std::string, int> seen;
  std::map<std::string, int> parts;
  for (const auto& s : DefaultSet()) {
    const Scenario sc = Load(s);
    const std::string name = sc.name;
    parts[name.substr(0, name.find('-'))]++;
    seen["blocks " + std::to_string(sc.blocks.size())]++;
    if (sc.cameras[0].intrinsics.width_px == 1280) seen["720p"]++;
    if (name.find("-m") != std::string::npos) seen["mirrored"]++;
    if (!sc.bystanders.empty()) seen["bystander"]++;
    if (!sc.expected.registered.empty()) seen["registered"]++;
    std::set<int> grasped;
    int manipulations = 0;
    for (const auto& step : sc.script) {
      switch (step.kind) {
        case StepSpec::Kind::kSlide:
          seen["slide"]++;
          break;
        case StepSpec::Kind::kNudge:
          seen["nudge"]++;
          break;
        case StepSpec::Kind::kBump:
          seen["bump"]++;
          break;
        case StepSpec::Kind::kCarry:
          seen[step.target.kind == TargetSpec::Kind::kTo ? "carry to a spot" : "carry beside"]++;
          break;
        case StepSpec::Kind::kGrasp:
          if (grasped.count(step.block)) seen["moved again"]++;
          grasped.insert(step.block);
          ++manipulations;
          break;
        default:
          break;
      }
    }
    seen["manipulations " + std::to_string(manipulations)]++;
    for (const auto& a : sc.expected.actions) {
      if (a.rfind("placeLeftOf", 0) == 0) seen["placeLeftOf"]++;
      if (a.rfind("placeRightOf", 0) == 0) seen["placeRightOf"]++;
    }
    // A registered block is shaken and never moved, and is the reference of
    // a place.
    for (int r : sc.expected.registered) {
      bool reference = false;
      for (const auto& a : sc.expected.actions) {
        if (a.find("," + std::to_string(r) + ")") != std::string::npos) reference = true;
        EXPECT_EQ(a.find("(" + std::to_string(r) + ")"), std::string::npos) << name << ": " << a;
      }
      EXPECT_TRUE(reference) << name << " registers block " << r << " and never uses it";
    }
  }
  EXPECT_EQ(parts["noveltune"], 20);
  EXPECT_EQ(parts["novelcheck"], 20);
  for (const char* kind : {"720p", "mirrored", "bystander", "bump", "registered", "slide", "nudge",
                           "moved again", "carry to a spot", "carry beside", "placeLeftOf", "placeRightOf",
                           "blocks 4", "blocks 5", "blocks 6", "manipulations 2", "manipulations 5"}) {
    EXPECT_GT(seen[kind], 0) << kind;
  }
}

TEST(NovelDevset, IsDeterministicAndMatchesTheCommittedFiles) {
  const auto again = GenerateNovelDevset({});
  ASSERT_EQ(again.size(), DefaultSet().size());
  NovelDevsetOptions other;
  other.seed = 7;
  EXPECT_NE(GenerateNovelDevset(other)[0].scenario, DefaultSet()[0].scenario);
  // resources/devset-novel holds `heed devset --novel --out resources/devset-novel`.
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].scenario, DefaultSet()[i].scenario);
    std::ifstream in(std::string(HEED_RESOURCE_DIR) + "/devset-novel/" + again[i].file_name);
    ASSERT_TRUE(in) << again[i].file_name << " is missing: regenerate with heed devset --novel";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(json::parse(text.str()), again[i].scenario) << again[i].file_name;
  }
}

TEST(NovelDevset, RefusesACountWithoutBothParts) {
  NovelDevsetOptions options;
  options.count = 1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("count"), std::string::npos);
  EXPECT_THROW(GenerateNovelDevset(options), std::invalid_argument);
}

}  // namespace
}  // namespace heed
