#include "engine/eval/devset.h"

#include <filesystem>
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

TEST(Devset, HasBothTasksFivePersonasFiveRepetitions) {
  const auto set = GenerateDevset({});
  ASSERT_EQ(set.size(), 50u);
  std::map<std::string, int> per_task;
  std::set<std::string> personas;
  for (const auto& s : set) {
    const std::string name = s.scenario["name"];
    per_task[name.substr(0, name.find('-'))]++;
    personas.insert(s.scenario["demonstrator"]["name"].get<std::string>());
  }
  EXPECT_EQ(per_task["task1"], 25);
  EXPECT_EQ(per_task["task2"], 25);
  EXPECT_EQ(personas.size(), 5u);
}

TEST(Devset, EveryScenarioLoadsWithoutWarnings) {
  for (const auto& s : GenerateDevset({})) {
    const ScenarioLoadResult r = ParseScenario(s.scenario.dump(), s.file_name);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    EXPECT_TRUE(r.warnings.empty()) << s.file_name;
    EXPECT_FALSE(r.scenario.expected.actions.empty());
  }
}

TEST(Devset, VariesLayoutsAndIncludesMirroredAndExtraBlockDesks) {
  int mirrored = 0, with_extra = 0;
  std::set<int> first_tags;
  std::set<double> sizes;
  for (const auto& s : GenerateDevset({})) {
    const Scenario sc = ParseScenario(s.scenario.dump(), s.file_name).scenario;
    // Mirrored task 1: block 1 moves right first; mirrored task 2: block 3 moves right.
    if (sc.expected.actions[1] == "moveRight(1)" || sc.expected.actions[1] == "moveRight(3)") ++mirrored;
    if (sc.blocks.size() > 4) ++with_extra;
    first_tags.insert(sc.table.markers[0].tag);
    sizes.insert(sc.blocks[0].size_m);
    // No two blocks start interpenetrating.
    for (size_t i = 0; i < sc.blocks.size(); ++i) {
      for (size_t j = i + 1; j < sc.blocks.size(); ++j) {
        const double d = (sc.blocks[i].position - sc.blocks[j].position).cwiseAbs().maxCoeff();
        EXPECT_GT(d, 0.5 * (sc.blocks[i].size_m + sc.blocks[j].size_m)) << s.file_name;
      }
    }
  }
  EXPECT_EQ(mirrored, 20);
  EXPECT_EQ(with_extra, 30);
  EXPECT_GT(first_tags.size(), 30u);
  EXPECT_GT(sizes.size(), 10u);
  EXPECT_LT(*sizes.begin(), 0.055);
  EXPECT_GT(*sizes.rbegin(), 0.065);
}

TEST(Devset, IsDeterministicAndMatchesTheCommittedFiles) {
  const auto a = GenerateDevset({});
  const auto b = GenerateDevset({});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].scenario, b[i].scenario);
  DevsetOptions other;
  other.seed = 7;
  EXPECT_NE(GenerateDevset(other)[0].scenario, a[0].scenario);
  // resources/devset holds the output of `heed devset --out resources/devset`.
  for (const auto& s : a) {
    std::ifstream in(std::string(HEED_RESOURCE_DIR) + "/devset/" + s.file_name);
    ASSERT_TRUE(in) << s.file_name << " is missing: regenerate with heed devset";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), s.scenario.dump(2) + "\n") << s.file_name << " differs from the generator";
  }
}

TEST(Devset, WriteRefusesAnUnwritableFolder) {
  const Status st = WriteDevset(GenerateDevset({}), "/proc/heed-devset");
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/proc/heed-devset"), std::string::npos);
}

DevsetOptions DistractionOptions() {
  DevsetOptions options;
  options.distraction = true;
  return options;
}

TEST(DevsetDistraction, SameDesksAndTasksAsThePlainSetWithTwoOrThreeDistractions) {
  const auto plain = GenerateDevset({});
  const auto distracted = GenerateDevset(DistractionOptions());
  ASSERT_EQ(distracted.size(), 50u);
  int untouched_bumps = 0, task_block_bumps = 0, bystanders = 0;
  std::set<std::string> personas;
  for (size_t i = 0; i < distracted.size(); ++i) {
    const json& p = plain[i].scenario;
    const json& d = distracted[i].scenario;
    SCOPED_TRACE(distracted[i].file_name);
    EXPECT_EQ(d["name"], p["name"].get<std::string>() + "-distract");
    EXPECT_EQ(distracted[i].file_name, d["name"].get<std::string>() + ".json");
    personas.insert(d["demonstrator"]["name"].get<std::string>());
    // The desk, the person and what is to be learned are the plain set's.
    for (const char* key : {"seed", "table", "blocks", "cameras", "imaging", "demonstrator", "expected"}) {
      EXPECT_EQ(d[key], p[key]) << key;
    }
    // The script is the plain one with bumps and pauses put between steps.
    std::set<int> grasped;
    for (const auto& step : p["script"]) {
      if (step.contains("grasp")) grasped.insert(step["grasp"].get<int>());
    }
    json rest = json::array();
    int distractions = 0;
    for (size_t k = 0; k < d["script"].size(); ++k) {
      const json& step = d["script"][k];
      if (step.contains("bump")) {
        ++distractions;
        (grasped.count(step["bump"].get<int>()) ? task_block_bumps : untouched_bumps)++;
        // Never while a block is held: first step or right after a release
        // or a pause (the loader checks it too).
        EXPECT_TRUE(k == 0 || d["script"][k - 1].contains("release") || d["script"][k - 1].contains("bump") ||
                    d["script"][k - 1].contains("pause"));
        continue;
      }
      if (step.contains("pause")) continue;  // the demonstrator waits for a bystander
      rest.push_back(step);
    }
    EXPECT_EQ(rest, p["script"]);
    if (d.contains("bystanders")) {
      ++distractions;
      bystanders += static_cast<int>(d["bystanders"].size());
    }
    EXPECT_GE(distractions, 2);
    EXPECT_LE(distractions, 3);
  }
  EXPECT_EQ(personas.size(), 5u);
  EXPECT_EQ(untouched_bumps, 30);
  EXPECT_EQ(task_block_bumps, 40);
  EXPECT_EQ(bystanders, 40);
}

TEST(DevsetDistraction, EveryScenarioLoadsAndTheDistractionsDoWhatTheyShould) {
  for (const auto& s : GenerateDevset(DistractionOptions())) {
    SCOPED_TRACE(s.file_name);
    const ScenarioLoadResult r = ParseScenario(s.scenario.dump(), s.file_name);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    EXPECT_TRUE(r.warnings.empty());
    const Scenario& sc = r.scenario;
    const Demonstrator demo(sc);
    // Every bump moves its block by what the file says; no two blocks ever
    // come to rest touching.
    size_t bump_steps = 0;
    for (const auto& step : sc.script) bump_steps += step.kind == StepSpec::Kind::kBump ? 1 : 0;
    ASSERT_EQ(demo.bumps().size(), bump_steps);
    for (const auto& bump : demo.bumps()) {
      const Eigen::Vector2d by = sc.script[bump.step].bump_by;
      EXPECT_NEAR((bump.to - bump.from).head<2>().x(), by.x(), 1e-9);
      EXPECT_NEAR((bump.to - bump.from).head<2>().y(), by.y(), 1e-9);
      EXPECT_GE(by.norm(), 0.015);
    }
    // The bystander crosses the row: its sweep spans the blocks' x range
    // and passes in front of block 4, over the table, while the
    // demonstrator's hand rests at the teacher's edge.
    for (const auto& w : demo.bystander_timings()) {
      const BystanderSpec& b = sc.bystanders[w.index];
      double min_x = 1, max_x = -1;
      for (const auto& block : demo.StateAt(w.sweep_begin_s).blocks) {
        min_x = std::min(min_x, block.center_in_world.x());
        max_x = std::max(max_x, block.center_in_world.x());
      }
      EXPECT_LT(std::min(b.from.x(), b.to.x()), min_x);
      EXPECT_GT(std::max(b.from.x(), b.to.x()), max_x);
      for (double t = w.enter_s; t <= w.leave_s; t += 0.1) {
        const DeskState state = demo.StateAt(t);
        EXPECT_EQ(state.held_block, -1);
        EXPECT_LT(state.arm.palm_in_world.y(), -0.3) << "t=" << t;
      }
    }
  }
}

TEST(DevsetDistraction, IsDeterministicAndMatchesTheCommittedFiles) {
  const auto a = GenerateDevset(DistractionOptions());
  const auto b = GenerateDevset(DistractionOptions());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].scenario, b[i].scenario);
  // resources/devset-distraction holds `heed devset --distraction --out resources/devset-distraction`.
  for (const auto& s : a) {
    std::ifstream in(std::string(HEED_RESOURCE_DIR) + "/devset-distraction/" + s.file_name);
    ASSERT_TRUE(in) << s.file_name << " is missing: regenerate with heed devset --distraction";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), s.scenario.dump(2) + "\n") << s.file_name << " differs from the generator";
  }
}

}  // namespace
}  // namespace heed
