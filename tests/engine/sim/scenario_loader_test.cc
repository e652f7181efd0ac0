#include "engine/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/sim/demonstrator.h"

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
  EXPECT_NE(r.status.message().find("huge.json: not valid JSON: number overflow parsing '9e8880'"),
            std::string::npos)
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
  const std::string m = RefusalAfter([](json& d) {
    d["script"].erase(0);
    d["script"].erase(0);
  });
  EXPECT_NE(m.find("script[0].release: no block is held"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["script"][2] = {{"grasp", 3}}; });
  EXPECT_NE(m2.find("script[2].grasp: block 4 is still held"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter([](json& d) { d["script"][10]["carry"]["leftOf"] = 1; });
  EXPECT_NE(m3.find("script[10].carry.leftOf: a block cannot be placed beside itself"), std::string::npos)
      << m3;
}

TEST(ScenarioLoader, WrongCountsAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["table"]["markers"].erase(3); });
  EXPECT_NE(m.find("table.markers: expected exactly 4 markers"), std::string::npos) << m;
  const std::string m2 = RefusalAfter([](json& d) { d["cameras"].push_back(d["cameras"][0]); });
  EXPECT_NE(m2.find("cameras: expected exactly 2 cameras"), std::string::npos) << m2;
}

TEST(ScenarioLoader, DuplicateIdsAreRefused) {
  const std::string m = RefusalAfter([](json& d) { d["blocks"][1]["tags"]["top"] = 40; });
  EXPECT_NE(m.find("blocks[1].tags.top: tag id 40 is already used by blocks[0].tags.top"), std::string::npos)
      << m;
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

// The second example's script with `step` inserted before script[index].
std::function<void(json&)> InsertStep(size_t index, json step) {
  return [index, step](json& d) { d["script"].insert(d["script"].begin() + index, step); };
}

TEST(ScenarioLoader, BumpStepIsRead) {
  json doc = ExampleJson();
  InsertStep(3, {{"bump", 2}, {"by", {0.03, -0.01}}})(doc);
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "bump.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ASSERT_EQ(r.scenario.script.size(), 19u);
  const StepSpec& bump = r.scenario.script[3];
  EXPECT_EQ(bump.kind, StepSpec::Kind::kBump);
  EXPECT_EQ(bump.block, 2);
  EXPECT_DOUBLE_EQ(bump.bump_by.x(), 0.03);
  EXPECT_DOUBLE_EQ(bump.bump_by.y(), -0.01);
  EXPECT_STREQ(StepKindName(bump.kind), "bump");
}

TEST(ScenarioLoader, BumpWhileHoldingOrOfAnUnknownBlockIsRefused) {
  const std::string m = RefusalAfter(InsertStep(1, {{"bump", 2}, {"by", {0.02, 0.0}}}));
  EXPECT_NE(m.find("script[1].bump: block 4 is held here"), std::string::npos) << m;
  const std::string m2 = RefusalAfter(InsertStep(3, {{"bump", 9}, {"by", {0.02, 0.0}}}));
  EXPECT_NE(m2.find("script[3].bump: unknown block id 9"), std::string::npos) << m2;
}

TEST(ScenarioLoader, MalformedBumpIsRefused) {
  const std::string m = RefusalAfter(InsertStep(3, {{"bump", 2}}));
  EXPECT_NE(m.find("script[3]: expected {\"bump\": block id, \"by\": [dx, dy]}"), std::string::npos) << m;
  const std::string m2 = RefusalAfter(InsertStep(3, {{"bump", 2}, {"by", {0.01}}}));
  EXPECT_NE(m2.find("script[3].by: expected an array of 2 numbers"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter(InsertStep(3, {{"bump", 2}, {"by", {0.05, 0.05}}}));
  EXPECT_NE(m3.find("script[3].by: a slide of at most 0.06 m, got 0.0707 m"), std::string::npos) << m3;
  const std::string m4 = RefusalAfter(InsertStep(3, {{"bump", 2}, {"push", {0.01, 0.0}}}));
  EXPECT_NE(m4.find("script[3].by: missing required key"), std::string::npos) << m4;
}

TEST(ScenarioLoader, BumpOffTheTableIsRefused) {
  const std::string m = RefusalAfter([](json& d) {
    d["blocks"][1]["position"] = {-0.55, -0.12};  // block 2, 2 cm from the left edge
    InsertStep(3, {{"bump", 2}, {"by", {-0.03, 0.0}}})(d);
  });
  EXPECT_NE(m.find("script[3].by: the bump would push block 2 off the table"), std::string::npos) << m;
}

TEST(ScenarioLoader, BumpIntoABlockIsCheckedWhereTheBlocksAreAtThatStep) {
  // Block 1 comes to rest left of block 4 at script[12]; before that, block
  // 4 may slide 3 cm to the left, after it the slide would hit block 1.
  json doc = ExampleJson();
  InsertStep(8, {{"bump", 4}, {"by", {-0.03, 0.0}}})(doc);
  const ScenarioLoadResult before = ParseScenario(doc.dump(), "before.json");
  EXPECT_TRUE(before.status.ok()) << before.status.message();
  const std::string m = RefusalAfter(InsertStep(13, {{"bump", 4}, {"by", {-0.03, 0.0}}}));
  EXPECT_NE(m.find("script[13].by: the bump would push block 4 into block 1"), std::string::npos) << m;
  // Block 3 rests in front of the gray wall after script[7].
  const std::string m2 = RefusalAfter(InsertStep(8, {{"bump", 3}, {"by", {0.0, 0.05}}}));
  EXPECT_NE(m2.find("script[8].by: the bump would push block 3 into obstacle \"gray wall\""),
            std::string::npos)
      << m2;
}

json Bystander(double start, double duration, json from, json to, double height) {
  return {{"start", start}, {"duration", duration}, {"from", from}, {"to", to}, {"height", height}};
}

TEST(ScenarioLoader, BystandersAreRead) {
  json doc = ExampleJson();
  doc["bystanders"] = {Bystander(1.0, 2.0, {-0.3, 0.02}, {0.3, 0.05}, 0.2),
                       Bystander(6.0, 1.5, {0.2, 0.1}, {-0.1, 0.0}, 0.25)};
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "bystanders.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_EQ(r.scenario.bystanders.size(), 2u);
  const BystanderSpec& b = r.scenario.bystanders[1];
  EXPECT_DOUBLE_EQ(b.start_s, 6.0);
  EXPECT_DOUBLE_EQ(b.duration_s, 1.5);
  EXPECT_DOUBLE_EQ(b.from.x(), 0.2);
  EXPECT_DOUBLE_EQ(b.to.y(), 0.0);
  // `height` is the hand's underside; the spec keeps the palm centre.
  EXPECT_DOUBLE_EQ(b.height_m, 0.25 + kBystanderHandDepthM);
}

TEST(ScenarioLoader, BadBystandersAreRefusedNamingTheField) {
  auto with = [](json b) { return [b](json& d) { d["bystanders"] = {b}; }; };
  const std::string m = RefusalAfter(with(Bystander(-1.0, 2.0, {0, 0}, {0.1, 0}, 0.2)));
  EXPECT_NE(m.find("bystanders[0].start: expected a number >= 0"), std::string::npos) << m;
  const std::string m2 = RefusalAfter(with(Bystander(1.0, 0.0, {0, 0}, {0.1, 0}, 0.2)));
  EXPECT_NE(m2.find("bystanders[0].duration: expected a positive number"), std::string::npos) << m2;
  const std::string m3 = RefusalAfter(with(Bystander(1.0, 2.0, {0.7, 0}, {0.1, 0}, 0.2)));
  EXPECT_NE(m3.find("bystanders[0].from: expected a point on the desk"), std::string::npos) << m3;
  const std::string m4 = RefusalAfter(with(Bystander(1.0, 2.0, {0, 0}, {0.1, -0.5}, 0.2)));
  EXPECT_NE(m4.find("bystanders[0].to: expected a point on the desk"), std::string::npos) << m4;
  const std::string m5 = RefusalAfter(with(Bystander(1.0, 2.0, {0, 0}, {0.1, 0}, 0.05)));
  EXPECT_NE(m5.find("bystanders[0].height: expected a height of the hand's underside from 0.10 m"),
            std::string::npos)
      << m5;
  const std::string m6 = RefusalAfter([](json& d) { d["bystanders"] = {{{"start", 1.0}}}; });
  EXPECT_NE(m6.find("bystanders[0].duration: missing required key"), std::string::npos) << m6;
  const std::string m7 = RefusalAfter([](json& d) { d["bystanders"] = 3; });
  EXPECT_NE(m7.find("bystanders: expected an array of bystanders"), std::string::npos) << m7;
}

TEST(ScenarioLoader, BystanderWindowOutsideTheScriptIsRefused) {
  const std::string m = RefusalAfter([](json& d) {
    d["bystanders"] = {Bystander(500.0, 2.0, {0, 0}, {0.1, 0}, 0.2)};
  });
  EXPECT_NE(m.find("bystanders[0].duration: the window 500.00..502.00 s ends after the script"),
            std::string::npos)
      << m;
  const std::string m2 = RefusalAfter([](json& d) {
    d["bystanders"] = {Bystander(1.0, 2.0, {0, 0}, {0.1, 0}, 0.2),
                       Bystander(3.5, 1.0, {0, 0}, {0.1, 0}, 0.2)};
  });
  EXPECT_NE(m2.find("bystanders[1].start: starts at 3.50 s, before bystander 0 has withdrawn"),
            std::string::npos)
      << m2;
}

// The format's lowest height, 0.10 m of the hand's underside, over a desk
// of 6 cm blocks at rest: the hand clears them, so the file loads as
// written, with no warning (before, it was refused below the tallest
// block plus 0.09 m, read as the palm centre).
TEST(ScenarioLoader, BystanderHeightIsTheHandsUndersideFromATenthOfAMetre) {
  json doc = ExampleJson();
  // Over the row of blocks 4 and 3 while block 4 is being grasped (the
  // script's first second): every block is on the table.
  doc["bystanders"] = {Bystander(0.0, 1.0, {-0.4, 0.05}, {0.4, 0.05}, 0.10)};
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "low.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(r.scenario.bystanders.size(), 1u);
  EXPECT_NEAR(r.scenario.bystanders[0].height_m, 0.10 + kBystanderHandDepthM, 1e-12);
}

// A sweep at 0.10 m across the path of block 1 while the demonstrator
// carries it 10 cm up (its top 16 cm over the table, script[10]): the hand
// would touch it, so the sweep is raised just enough to clear it, with a
// warning naming the block; the file is not refused. The hand's underside
// then clears the carried block at every moment it is over it.
TEST(ScenarioLoader, BystanderThatWouldTouchABlockIsRaisedWithAWarning) {
  json doc = ExampleJson();
  const ScenarioLoadResult plain = ParseScenario(doc.dump(), "plain.json");
  ASSERT_TRUE(plain.status.ok()) << plain.status.message();
  const Demonstrator demo(plain.scenario);
  const auto& steps = demo.step_timings();
  ASSERT_GT(steps.size(), 10u);
  const double carry_begin_s = steps[10].begin_s - steps[0].begin_s;
  const double carry_s = steps[10].end_s - steps[10].begin_s;
  doc["bystanders"] = {Bystander(std::round(carry_begin_s * 100) / 100, std::round(carry_s * 100) / 100,
                                 {-0.4, 0.0}, {0.4, 0.0}, 0.10)};
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "touching.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("bystanders[0].height: the hand at 0.100 m would touch block 1"),
            std::string::npos)
      << r.warnings[0];
  const BystanderSpec& raised = r.scenario.bystanders.at(0);
  const double underside_m = raised.height_m - kBystanderHandDepthM;
  // Block 1's top, carried: 0.10 m lift over its resting centre, 0.03 m.
  EXPECT_GT(underside_m, 0.15);
  EXPECT_LT(underside_m, 0.10 + 0.10);
  // Just enough: at the raised height the loader asks for nothing more.
  json again = doc;
  again["bystanders"][0]["height"] = underside_m + 1e-4;
  const ScenarioLoadResult r2 = ParseScenario(again.dump(), "raised.json");
  ASSERT_TRUE(r2.status.ok()) << r2.status.message();
  EXPECT_TRUE(r2.warnings.empty()) << r2.warnings.front();
  // And 1 cm lower it would still be raised.
  again["bystanders"][0]["height"] = underside_m - 0.01;
  const ScenarioLoadResult r3 = ParseScenario(again.dump(), "lower.json");
  ASSERT_TRUE(r3.status.ok()) << r3.status.message();
  EXPECT_EQ(r3.warnings.size(), 1u);
}

// Every key of the webcam part of the page, written as the page shows it.
json WebcamImaging() {
  return {{"noise_sigma", 2.5},
          {"compression", {{"codec", "h264"}, {"bitrate_kbps", 800}, {"gop", 15}}},
          {"rolling_shutter_s", 0.025},
          {"auto_exposure", {{"target", 0.45}, {"rate", 0.1}}},
          {"flicker", {{"hz", 100}, {"depth", 0.12}}},
          {"defocus_px", 0.8},
          {"vignetting", 0.3}};
}

TEST(ScenarioLoader, WebcamImagingCamerasAndEventsAreRead) {
  json doc = ExampleJson();
  doc["imaging"] = WebcamImaging();
  doc["cameras"][0]["time_offset_s"] = 0.0;
  doc["cameras"][1]["time_offset_s"] = 0.021;
  doc["cameras"][1]["drop_rate"] = 0.05;
  doc["events"] = {
      {{"at", 3.0},
       {"camera_bump", "left"},
       {"rotate_deg", {1.0, -2.0, 0.5}},
       {"shift_m", {0.01, 0.0, -0.005}}},
      {{"at", 5.5}, {"light", {{"ambient", 0.6}, {"light_dir", {0.1, 0.2, 1.0}}}}, {"duration", 0.5}}};
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "webcam.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  const ImagingSpec& im = r.scenario.imaging;
  EXPECT_EQ(im.compression.codec, CompressionSpec::Codec::kH264);
  EXPECT_EQ(im.compression.bitrate_kbps, 800);
  EXPECT_EQ(im.compression.gop, 15);
  EXPECT_DOUBLE_EQ(im.rolling_shutter_s, 0.025);
  EXPECT_TRUE(im.auto_exposure.on);
  EXPECT_DOUBLE_EQ(im.auto_exposure.rate, 0.1);
  EXPECT_TRUE(im.flicker.on);
  EXPECT_DOUBLE_EQ(im.flicker.depth, 0.12);
  EXPECT_DOUBLE_EQ(im.defocus_px, 0.8);
  EXPECT_DOUBLE_EQ(im.vignetting, 0.3);
  EXPECT_TRUE(im.AnyWebcamEffect());
  EXPECT_DOUBLE_EQ(r.scenario.cameras[1].time_offset_s, 0.021);
  EXPECT_DOUBLE_EQ(r.scenario.cameras[1].drop_rate, 0.05);
  EXPECT_DOUBLE_EQ(r.scenario.cameras[0].drop_rate, 0.0);
  ASSERT_EQ(r.scenario.events.size(), 2u);
  const EventSpec& bump = r.scenario.events[0];
  EXPECT_EQ(bump.kind, EventSpec::Kind::kCameraBump);
  EXPECT_EQ(bump.camera, 0);
  EXPECT_DOUBLE_EQ(bump.duration_s, 0.3);
  EXPECT_DOUBLE_EQ(bump.rotate_deg.y(), -2.0);
  EXPECT_DOUBLE_EQ(bump.shift_m.z(), -0.005);
  const EventSpec& light = r.scenario.events[1];
  EXPECT_EQ(light.kind, EventSpec::Kind::kLight);
  EXPECT_TRUE(light.has_ambient);
  EXPECT_DOUBLE_EQ(light.ambient, 0.6);
  EXPECT_DOUBLE_EQ(light.duration_s, 0.5);

  json mjpeg = ExampleJson();
  mjpeg["imaging"] = {{"compression", {{"codec", "mjpeg"}, {"quality", 60}}}};
  const ScenarioLoadResult m = ParseScenario(mjpeg.dump(), "mjpeg.json");
  ASSERT_TRUE(m.status.ok()) << m.status.message();
  EXPECT_EQ(m.scenario.imaging.compression.codec, CompressionSpec::Codec::kMjpeg);
  EXPECT_EQ(m.scenario.imaging.compression.quality, 60);
  EXPECT_FALSE(ExampleJson().contains("events"));
  EXPECT_FALSE(LoadScenarioFile(ExamplePath("task2-example.json")).scenario.imaging.AnyWebcamEffect());
}

TEST(ScenarioLoader, WebcamValuesOutOfTheirRangesAreRefusedNamingThePath) {
  auto imaging = [](const std::string& key, json value) {
    return [key, value](json& d) {
      d["imaging"] = WebcamImaging();
      d["imaging"][key] = value;
    };
  };
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {imaging("compression", {{"codec", "mjpeg"}, {"quality", 5}}),
       "imaging.compression.quality: expected a libjpeg quality from 10 to 95"},
      {imaging("compression", {{"codec", "mjpeg"}, {"quality", 96}}),
       "imaging.compression.quality: expected"},
      {imaging("compression", {{"codec", "mjpeg"}}), "imaging.compression.quality: missing required key"},
      {imaging("compression", {{"codec", "h264"}, {"bitrate_kbps", 100}}),
       "imaging.compression.bitrate_kbps: expected a bitrate in kbit/s from 200 to 20000"},
      {imaging("compression", {{"codec", "h264"}, {"bitrate_kbps", 20001}}),
       "imaging.compression.bitrate_kbps"},
      {imaging("compression", {{"codec", "h264"}, {"bitrate_kbps", 1000}, {"gop", 0}}),
       "imaging.compression.gop: expected frames between key frames from 1"},
      {imaging("compression", {{"codec", "vp9"}}), "imaging.compression.codec: expected \"mjpeg\", \"h264\""},
      {imaging("rolling_shutter_s", 0.04),
       "imaging.rolling_shutter_s: expected seconds from 0 to one frame period"},
      {imaging("rolling_shutter_s", -0.01), "imaging.rolling_shutter_s: expected seconds"},
      {imaging("auto_exposure", {{"target", 0.5}, {"rate", 0.5}}),
       "imaging.auto_exposure.rate: expected a fraction of the error corrected per frame from 0.02 to 0.3"},
      {imaging("auto_exposure", {{"target", 1.5}, {"rate", 0.1}}), "imaging.auto_exposure.target: expected"},
      {imaging("auto_exposure", {{"rate", 0.1}}), "imaging.auto_exposure.target: missing required key"},
      {imaging("flicker", {{"hz", 50}, {"depth", 0.1}}), "imaging.flicker.hz: expected 100 or 120"},
      {imaging("flicker", {{"hz", 120}, {"depth", 0.4}}),
       "imaging.flicker.depth: expected a depth from 0 to 0.3"},
      {imaging("defocus_px", -1), "imaging.defocus_px: expected a number >= 0"},
      {imaging("vignetting", 0.7),
       "imaging.vignetting: expected a fraction of corner brightness lost from 0 to 0.6"},
      {[](json& d) { d["cameras"][1]["time_offset_s"] = 0.05; },
       "cameras[1].time_offset_s: expected seconds from 0 to one frame period"},
      {[](json& d) { d["cameras"][0]["drop_rate"] = 0.3; },
       "cameras[0].drop_rate: expected a fraction of frames from 0 to 0.2"},
      {[](json& d) {
         d["events"] = {{{"at", 2.0}, {"camera_bump", "top"}}};
       },
       "events[0].camera_bump: expected \"left\" (cameras[0]) or \"right\""},
      {[](json& d) {
         d["events"] = {{{"at", 2.0}, {"camera_bump", "left"}, {"rotate_deg", {0, 4, 0}}}};
       },
       "events[0].rotate_deg: expected three angles [rx, ry, rz] of at most 3 degrees each"},
      {[](json& d) {
         d["events"] = {{{"at", 2.0}, {"camera_bump", "right"}, {"shift_m", {0, 0, 0.03}}}};
       },
       "events[0].shift_m: expected three shifts [dx, dy, dz] of at most 0.02 m each"},
      {[](json& d) {
         d["events"] = {{{"at", -1.0}, {"camera_bump", "right"}}};
       },
       "events[0].at: expected a number >= 0"},
      {[](json& d) {
         d["events"] = {{{"at", 1.0}}};
       },
       "events[0]: expected an event with one of \"camera_bump\" or \"light\""},
      {[](json& d) {
         d["events"] = {{{"at", 1.0}, {"light", {{"ambient", 1.5}}}}};
       },
       "events[0].light.ambient: expected a number from 0 to 1"},
      {[](json& d) {
         d["events"] = {{{"at", 1.0}, {"light", json::object()}}};
       },
       "events[0].light: expected an object with \"ambient\" and/or \"light_dir\""},
      {[](json& d) {
         d["events"] = {{{"at", 1.0}, {"light", {{"ambient", 0.5}}}, {"duration", -2}}};
       },
       "events[0].duration: expected a number >= 0"},
  };
  for (const Case& c : cases) {
    const std::string m = RefusalAfter(c.edit);
    EXPECT_NE(m.find("edited.json: "), std::string::npos) << m;
    EXPECT_NE(m.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << m;
  }
}

TEST(ScenarioLoader, AnEventAfterTheDemonstrationIsAWarning) {
  json doc = ExampleJson();
  doc["events"] = {{{"at", 900.0}, {"light", {{"ambient", 0.5}}}}};
  const ScenarioLoadResult r = ParseScenario(doc.dump(), "late.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("events[0].at: 900.00 s is after the demonstration's end"), std::string::npos)
      << r.warnings[0];
}

// Limits a real desk never reaches and a hostile file always does
// (docs/limits.md): each refused with the file and JSON path.

TEST(ScenarioLoader, APauseOfAHundredMillionSecondsIsRefusedNotZeroFrames) {
  // Before: the frame count overflowed an int and came out as 0 frames;
  // `recognize` said "0 frames" with exit 0.
  const std::string m = RefusalAfter([](json& d) { d["script"].push_back({{"pause", 1e8}}); });
  EXPECT_NE(m.find("edited.json: script[18].pause"), std::string::npos) << m;
  EXPECT_NE(m.find("at most 3600 s"), std::string::npos) << m;
  const std::string persona = RefusalAfter([](json& d) { d["demonstrator"]["pause"] = 1e8; });
  EXPECT_NE(persona.find("demonstrator.pause"), std::string::npos) << persona;
}

TEST(ScenarioLoader, AShakeOfTenMillionSecondsIsRefused) {
  // Before: accepted, and `simulate` started on 300 million frames.
  const std::string m = RefusalAfter([](json& d) { d["script"][1]["shake"] = 1e7; });
  EXPECT_NE(m.find("script[1].shake"), std::string::npos) << m;
}

TEST(ScenarioLoader, AScriptLongerThanAnHourInTotalIsRefusedAtTheStepThatPassesIt) {
  // Each pause is allowed; together they pass the hour.
  const std::string m = RefusalAfter([](json& d) {
    for (int i = 0; i < 5; ++i) d["script"].push_back({{"pause", 1000}});
  });
  EXPECT_NE(m.find("script[21]"), std::string::npos) << m;
  EXPECT_NE(m.find("3600 s"), std::string::npos) << m;
}

TEST(ScenarioLoader, MoreBlocksThanADeskHoldsAreRefusedBeforeTheyAreRead) {
  const std::string m = RefusalAfter([](json& d) {
    json block = d["blocks"][0];
    block.erase("tags");
    block["tags"] = json::object();
    for (int i = 0; i < 100000; ++i) {
      block["id"] = 1000 + i;
      d["blocks"].push_back(block);
    }
  });
  EXPECT_NE(m.find("edited.json: blocks: 100004 blocks"), std::string::npos) << m;
  EXPECT_NE(m.find("at most 256"), std::string::npos) << m;
}

TEST(ScenarioLoader, NestingDeeperThanAnyScenarioIsRefusedBeforeParsing) {
  // Before: the loader's message dumped the nested value recursively and
  // overflowed the stack.
  json doc = ExampleJson();
  std::string text = doc.dump();
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  text.replace(text.find("\"task2-example\""), std::string("\"task2-example\"").size(), deep);
  const ScenarioLoadResult r = ParseScenario(text, "deep.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("deep.json: not a scenario: nested deeper than 64 levels"),
            std::string::npos)
      << r.status.message();
}

TEST(ScenarioLoader, AFileFarLargerThanAnyScenarioIsRefusedUnread) {
  const std::string path = ::testing::TempDir() + "/huge-scenario.json";
  {
    std::ofstream out(path, std::ios::binary);
    out << "{\"name\": \"";
    out << std::string(17u << 20, 'x');
    out << "\"}";
  }
  const ScenarioLoadResult r = LoadScenarioFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("more than a scenario file has (at most 16 MiB)"), std::string::npos)
      << r.status.message();
}

TEST(ScenarioLoader, OverlappingBlocksAreRefusedAsImpossible) {
  const std::string m =
      RefusalAfter([](json& d) { d["blocks"][1]["position"] = d["blocks"][0]["position"]; });
  EXPECT_NE(m.find("blocks[1].position"), std::string::npos) << m;
  EXPECT_NE(m.find("overlaps block"), std::string::npos) << m;
  // Touching is allowed: side by side at exactly one edge apart.
  json doc = ExampleJson();
  const double edge = (doc["blocks"][0]["size"].get<double>() + doc["blocks"][1]["size"].get<double>()) / 2;
  doc["blocks"][1]["position"] = {doc["blocks"][0]["position"][0].get<double>() + edge,
                                  doc["blocks"][0]["position"][1]};
  const ScenarioLoadResult touching = ParseScenario(doc.dump(), "touching.json");
  EXPECT_EQ(touching.status.message().find("overlaps"), std::string::npos) << touching.status.message();
}

TEST(ScenarioLoader, ABlockOffTheTableIsRefusedAsImpossible) {
  const std::string m = RefusalAfter([](json& d) { d["blocks"][2]["position"] = {0.59, 0.0}; });
  EXPECT_NE(m.find("blocks[2].position"), std::string::npos) << m;
  EXPECT_NE(m.find("stands off the"), std::string::npos) << m;
}

TEST(ScenarioLoader, TwoTableMarkersOnOneSpotAreRefused) {
  const std::string m =
      RefusalAfter([](json& d) { d["table"]["markers"][1]["center"] = d["table"]["markers"][0]["center"]; });
  EXPECT_NE(m.find("table.markers[1].center"), std::string::npos) << m;
  EXPECT_NE(m.find("overlaps table.markers[0]"), std::string::npos) << m;
}

TEST(ScenarioLoader, EveryShippedScenarioIsWithinTheLimitsAndPossible) {
  // The limits refuse only what no real desk has: every file the project
  // ships (examples, both development sets) still loads.
  int loaded = 0;
  for (const char* sub : {"/scenarios", "/devset", "/devset-distraction", "/devset-webcam"}) {
    const std::string dir = std::string(HEED_RESOURCE_DIR) + sub;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
      if (e.path().extension() != ".json") continue;
      const ScenarioLoadResult r = LoadScenarioFile(e.path().string());
      EXPECT_TRUE(r.status.ok()) << r.status.message();
      ++loaded;
    }
  }
  EXPECT_GT(loaded, 50);
}

}  // namespace
}  // namespace heed
