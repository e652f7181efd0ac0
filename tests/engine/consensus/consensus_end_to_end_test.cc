// End to end (issue 27): three simulated repetitions of task 1 by one
// demonstrator on three desks, recognised from their pixels; in the third
// the demonstrator's carry of block 1 turns back half-way and goes on
// again, so that demonstration is wrong on its own (two extra moves). The
// consensus of the three is the intended task, every step with its
// agreement, and the extra moves are outvoted. The scenarios' `expected`
// is read only to check. Three recognitions: a few minutes of CPU.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/consensus/consensus.h"
#include "engine/consensus/demonstration_reader.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

std::string Devset(const std::string& name) {
  return std::string(HEED_SOURCE_DIR) + "/resources/devset/" + name;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return nlohmann::json::parse(buffer.str());
}

// The demonstrator carries block 1 towards block 4, turns back 8 cm and
// then carries it on: a real second motion, not a tracking error.
nlohmann::json WithCarryTurningBack(nlohmann::json scenario) {
  double x1 = 0, y1 = 0;
  for (const auto& b : scenario["blocks"]) {
    if (b["id"] == 1) {
      x1 = b["position"][0].get<double>();
      y1 = b["position"][1].get<double>();
    }
  }
  nlohmann::json script = nlohmann::json::array();
  bool done = false;
  for (const auto& step : scenario["script"]) {
    if (!done && step.contains("carry")) {
      script.push_back({{"carry", {{"to", {x1 - 0.19, y1}}}}});
      script.push_back({{"carry", {{"to", {x1 - 0.11, y1}}}}});
      done = true;
    }
    script.push_back(step);
  }
  scenario["script"] = script;
  scenario["name"] = scenario["name"].get<std::string>() + "-turning-back";
  return scenario;
}

Demonstration FromPixels(const Scenario& scenario, std::vector<std::string>* script) {
  PipelineOptions options;
  options.keep_saliency = false;
  const SourceRecognition recognition = RecognizeScenario(scenario, options);
  EXPECT_TRUE(recognition.status.ok()) << recognition.status.message();
  const RecognitionSummary& summary = recognition.summary;
  *script = summary.script;
  Demonstration d;
  // Through the same path as `heed recognize --json` + `heed consensus`.
  const Status s =
      DemonstrationFromRecognitionJson(RecognitionSummaryToJson(summary).dump(), scenario.name, &d);
  EXPECT_TRUE(s.ok()) << s.message();
  return d;
}

TEST(ConsensusEndToEnd, ThreeRepetitionsFromPixelsOneWrongGiveTheIntendedTask) {
  const nlohmann::json first = ReadJson(Devset("task1-fast-r1.json"));
  const std::vector<std::string> expected = first["expected"]["actions"].get<std::vector<std::string>>();
  std::vector<std::string> texts = {first.dump(), ReadJson(Devset("task1-fast-r3.json")).dump(),
                                    WithCarryTurningBack(ReadJson(Devset("task1-fast-r5.json"))).dump()};
  std::vector<Demonstration> demos;
  std::vector<std::vector<std::string>> scripts(texts.size());
  for (size_t i = 0; i < texts.size(); ++i) {
    ScenarioLoadResult loaded = ParseScenario(texts[i], "repetition " + std::to_string(i + 1));
    ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
    ASSERT_EQ(loaded.scenario.expected.actions, expected) << "the three repetitions are of one task";
    demos.push_back(FromPixels(loaded.scenario, &scripts[i]));
  }
  // The turned-back carry is wrong on its own: recognised with more moves.
  ASSERT_NE(scripts[2], expected)
      << "the third repetition was recognised as the task; it no longer tests a vote";
  ASSERT_GT(scripts[2].size(), expected.size());
  Consensus c;
  const Status s = BuildConsensus(demos, ConsensusOptions{}, &c);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c.Script(), expected);
  EXPECT_TRUE(c.registered.empty());
  for (const ConsensusStep& step : c.steps) {
    EXPECT_EQ(step.of, 3);
    EXPECT_GE(step.agreement, 2) << step.action.ToString();
    EXPECT_EQ(step.question, -1) << step.action.ToString();
  }
  // What the third repetition did more is outvoted, and said to be.
  int outvoted = 0;
  for (const OutvotedColumn& o : c.outvoted) {
    for (const ConsensusSource& src : o.sources) {
      EXPECT_EQ(src.demonstration, 2);
      ++outvoted;
    }
  }
  EXPECT_EQ(outvoted, static_cast<int>(scripts[2].size() - expected.size()));
}

}  // namespace
}  // namespace heed
