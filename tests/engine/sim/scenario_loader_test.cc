#include "engine/sim/scenario.h"

#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace heed {
namespace {

using nlohmann::json;

std::string ExamplePath(const std::string& name) {
  return std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name;
}

json ExampleJson() {
  std::ifstream in(ExamplePath("task2-example.json"));
  return json::parse(in);
}

// Loads the second example after `edit`, and returns the refusal message.
std::string RefusalAfter(const std::function<void(json&)>& edit) {
  json doc = ExampleJson();
  edit(doc);
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "edited.json");
  EXPECT_FALSE(r.status.ok()) << "the edited file was accepted";
  return r.status.message();
}

TEST(ScenarioLoader, LoadsBothSharedExamples) {
  for (const char* name : {"task1-example.json", "task2-example.json"}) {
    const ScenarioLoadResult r = LoadScenarioFile(ExamplePath(name));
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_EQ(r.scenario.blocks.size(), 4u);
    EXPECT_EQ(r.scenario.table.markers.size(), 4u);
    EXPECT_EQ(r.scenario.cameras[0].intrinsics.width_px, 640);
    EXPECT_EQ(r.scenario.fps, 30);
  }
  const Scenario s = LoadScenarioFile(ExamplePath("task2-example.json")).scenario;
  EXPECT_EQ(s.name, "task2-example");
  EXPECT_EQ(s.seed, 2);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "gray wall");
  EXPECT_EQ(s.script.size(), 18u);
  EXPECT_EQ(s.script[1].kind, StepSpec::Kind::kShake);
  EXPECT_DOUBLE_EQ(s.script[1].value, 1.5);
  EXPECT_EQ(s.script[10].kind, StepSpec::Kind::kCarry);
  EXPECT_EQ(s.script[10].target.kind, TargetSpec::Kind::kLeftOf);
  EXPECT_EQ(s.script[10].target.block, 4);
  EXPECT_EQ(s.script[5].target.kind, TargetSpec::Kind::kTo);
  EXPECT_DOUBLE_EQ(s.script[5].target.to.x(), 0.05);
  EXPECT_EQ(s.expected.actions.size(), 11u);
  EXPECT_EQ(s.expected.actions[6], "placeLeftOf(1,4)");
  ASSERT_EQ(s.expected.registered.size(), 1u);
  EXPECT_EQ(s.expected.registered[0], 4);
  const BlockSpec* b1 = s.FindBlock(1);
  ASSERT_NE(b1, nullptr);
  EXPECT_EQ(b1->tags.at(BlockFace::kFront), 11);
  EXPECT_NEAR(b1->color.x(), 0xc9 / 255.0, 1e-12);
  EXPECT_DOUBLE_EQ(b1->tag_fraction, 0.8);
  EXPECT_DOUBLE_EQ(s.demonstrator.shake_hz, 4);
}

TEST(ScenarioLoader, MissingFileNamesTheFile) {
  const ScenarioLoadResult r = LoadScenarioFile("/nonexistent/scene.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("/nonexistent/scene.json"), std::string::npos);
}

TEST(ScenarioLoader, InvalidJsonGivesLineAndColumn) {
  const ScenarioLoadResult r = ParseScenario("{\n  \"format\": \"heed-scenario/1\",\n  oops\n}", "bad.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("bad.json: not valid JSON at line 3"), std::string::npos)
      << r.status.message();
}

// Found by tests/fuzz/scenario_loader_fuzzer: nlohmann_json reports a number
// beyond a double as out_of_range, not parse_error; it escaped the loader.
TEST(ScenarioLoader, ANumberBeyondADoubleIsRefusedNotThrown) {
  ScenarioLoadResult r;
  ASSERT_NO_THROW(r = ParseScenario("{\"format\": \"heed-scenario/1\", \"fps\": 9e8880}", "huge.json"));
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("huge.json: not valid JSON: number overflow parsing '9e8880'"), std::string::npos)
      << r.status.message();
}

TEST(ScenarioLoader, MissingRequiredKeyNamesItsPath) {
  const std::string m = RefusalAfter([](json& d) { d["cameras"][1].erase("fx"); });
  EXPECT_NE(m.find("edited.json: cameras[1].fx: missing required key"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d.erase("demonstrator"); });
  EXPECT_NE(m2.find("demonstrator: missing required key"), std::string::npos) << m2;
}

TEST(ScenarioLoader, WrongTypeSaysWhatWasExpected) {
  const std::string m = RefusalAfter([](json& d) { d["blocks"][2]["size"] = "big"; });
  EXPECT_NE(m.find("blocks[2].size: expected a number, got a string"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["seed"] = 1.5; });
  EXPECT_NE(m2.find("seed: expected an integer"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["blocks"][0]["position"] = {1, 2, 3}; });
  EXPECT_NE(m3.find("blocks[0].position: expected an array of 2 numbers"), std::string::npos) << m3;
}

TEST(ScenarioLoader, NegativeOrOutOfRangeValuesAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["blocks"][1]["size"] = -0.06; });
  EXPECT_NE(m.find("blocks[1].size: expected a positive number"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["demonstrator"]["hesitation"] = 1.5; });
  EXPECT_NE(m2.find("demonstrator.hesitation: expected a number from 0 to 1"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["blocks"][0]["color"] = "red"; });
  EXPECT_NE(m3.find("blocks[0].color: expected a colour"), std::string::npos) << m3;
}

TEST(ScenarioLoader, UnknownBlockIdIsRefusedWhereItIsNamed) {
  const std::string m = RefusalAfter([](json& d) { d["script"][10]["carry"]["leftOf"] = 9; });
  EXPECT_NE(m.find("script[10].carry.leftOf: unknown block id 9"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["script"][0]["grasp"] = 7; });
  EXPECT_NE(m2.find("script[0].grasp: unknown block id 7"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["expected"]["actions"][0] = "moveUp(8)"; });
  EXPECT_NE(m3.find("expected.actions[0]: unknown block id 8"), std::string::npos) << m3;
  const std::string m4 = RefusalAfter([](json& d) { d["expected"]["registered"][0] = 5; });
  EXPECT_NE(m4.find("expected.registered[0]: unknown block id 5"), std::string::npos) << m4;
}

TEST(ScenarioLoader, UnknownStepIsRefused) {
  const std::string m = RefusalAfter([](json& d) { d["script"][2] = {{"throw", true}}; });
  EXPECT_NE(m.find("script[2].throw: unknown step"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["script"][2] = {{"lift", 0.1}, {"lower", true}}; });
  EXPECT_NE(m2.find("script[2]: expected an object with one key"), std::string::npos) << m2;
}

TEST(ScenarioLoader, ScriptThatCannotBeCarriedOutIsRefused) {
  // Lifting before any grasp: nothing is held.
  const std::string m = RefusalAfter([](json& d) { d["script"].erase(0); d["script"].erase(0); });
  EXPECT_NE(m.find("script[0].release: no block is held"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["script"][2] = {{"grasp", 3}}; });
  EXPECT_NE(m2.find("script[2].grasp: block 4 is still held"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["script"][10]["carry"]["leftOf"] = 1; });
  EXPECT_NE(m3.find("script[10].carry.leftOf: a block cannot be placed beside itself"), std::string::npos) << m3;
}

TEST(ScenarioLoader, WrongCountsAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["table"]["markers"].erase(3); });
  EXPECT_NE(m.find("table.markers: expected exactly 4 markers"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["cameras"].push_back(d["cameras"][0]); });
  EXPECT_NE(m2.find("cameras: expected exactly 2 cameras"), std::string::npos) << m2;
}

TEST(ScenarioLoader, DuplicateIdsAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["blocks"][1]["tags"]["top"] = 40; });
  EXPECT_NE(m.find("blocks[1].tags.top: tag id 40 is already used by blocks[0].tags.top"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["blocks"][1]["tags"]["front"] = 2; });
  EXPECT_NE(m2.find("already used by table.markers[2].tag"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["blocks"][1]["id"] = 4; });
  EXPECT_NE(m3.find("blocks[1].id: block id 4 appears twice"), std::string::npos) << m3;
}

TEST(ScenarioLoader, WrongFormatAndBadActionsAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["format"] = "heed-scenario/2"; });
  EXPECT_NE(m.find("format: expected \"heed-scenario/1\""), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["expected"]["actions"][0] = "jump(1)"; });
  EXPECT_NE(m2.find("expected.actions[0]: expected an action like"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["expected"]["actions"][0] = "placeLeftOf(1)"; });
  EXPECT_NE(m3.find("two block ids for a place action"), std::string::npos) << m3;
  const std::string m4 = RefusalAfter([](json& d) { d["blocks"][0]["tags"]["bottom"] = 99; });
  EXPECT_NE(m4.find("blocks[0].tags.bottom: unknown face"), std::string::npos) << m4;
}

TEST(ScenarioLoader, UnknownTopLevelKeysAreWarningsNotErrors) {
  json doc = ExampleJson();
  doc["author"] = "someone";
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "extra.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "extra.json: author: unknown top-level key ignored");
}

TEST(ScenarioLoader, OptionalKeysTakeTheirDefaults) {
  json doc = ExampleJson();
  doc.erase("imaging");
  doc.erase("fps");
  doc["demonstrator"] = {{"name", "minimal"}};
  doc["cameras"][0].erase("up");
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "minimal.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.scenario.fps, 30);
  EXPECT_DOUBLE_EQ(r.scenario.imaging.noise_sigma, 2.0);
  EXPECT_TRUE(r.scenario.imaging.motion_blur);
  EXPECT_DOUBLE_EQ(r.scenario.demonstrator.speed_mps, 0.25);
  EXPECT_EQ(r.scenario.cameras[0].up, Eigen::Vector3d(0, 0, 1));
}

}  // namespace
}  // namespace heed
