#include "engine/eval/devset.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/sim/scenario.h"

namespace heed {
namespace {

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

}  // namespace
}  // namespace heed
