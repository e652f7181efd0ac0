#include "engine/hammer/questions.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace heed {
namespace {

RecognizedAction Action(const std::string& name, std::vector<int> args, double confidence,
                        const std::string& runner_up, double margin, int begin = 10, int end = 40) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.peak_confidence = confidence;
  a.runner_up = runner_up;
  a.margin = margin;
  a.begin_frame = begin;
  a.end_frame = end;
  return a;
}

const std::map<int, double> kHighTrv = {{1, 200}, {3, 90}, {4, 130}};

TEST(Questions, ClearReadingsAskNothing) {
  const std::vector<RecognizedAction> actions = {
      Action("moveUp", {1}, 60, "moveLeft(1)", 50),
      Action("placeRightOf", {1, 4}, 40, "", 40),
  };
  EXPECT_TRUE(AskQuestions(actions, {}, kHighTrv, {4}).empty());
}

// Fig. 5(d): the tie-break chose placeRightOf(1,4) over a higher
// placeLeftOf(1,3): asked, with the chosen reading first.
TEST(Questions, CloseOrTieBrokenPlaceIsAsked) {
  const std::vector<RecognizedAction> actions = {
      Action("moveUp", {1}, 60, "moveLeft(1)", 50),
      Action("placeRightOf", {1, 4}, 30, "placeLeftOf(1,3)", -5, 100, 130),
  };
  const auto q = AskQuestions(actions, {}, kHighTrv, {4});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "place");
  EXPECT_EQ(q[0].step, 1);
  EXPECT_EQ(q[0].begin_frame, 100);
  EXPECT_EQ(q[0].readings, (std::vector<std::string>{"placeRightOf(1,4)", "placeLeftOf(1,3)"}));
  // A place whose runner-up is a move of the block is not a Fig. 5(d) doubt.
  const std::vector<RecognizedAction> other = {Action("placeRightOf", {1, 4}, 30, "moveDown(1)", 2)};
  EXPECT_TRUE(AskQuestions(other, {}, kHighTrv, {4}).empty());
}

// A tie that a rule with a reason settled is not asked: a registered
// reference (the paper's Fig. 5(d) rule), the other reference not relevant,
// a spot clearly nearer. A tie settled by the TRV, by the ids, or by a spot
// nearer by less than place_doubt_gap_m is.
TEST(Questions, TiedPlaceIsAskedOnlyWhenNoRuleWithAReasonSettledIt) {
  auto tied = [](PlaceRule choice, double gap_m) {
    RecognizedAction a = Action("placeRightOf", {1, 4}, 30, "placeLeftOf(1,3)", 0, 100, 130);
    a.place_choice = choice;
    a.place_gap_m = gap_m;
    return std::vector<RecognizedAction>{a};
  };
  EXPECT_TRUE(AskQuestions(tied(PlaceRule::kRegistered, 0), {}, kHighTrv, {4}).empty());
  EXPECT_TRUE(AskQuestions(tied(PlaceRule::kRelevance, 0), {}, kHighTrv, {}).empty());
  EXPECT_TRUE(AskQuestions(tied(PlaceRule::kCloser, 0.03), {}, kHighTrv, {}).empty());
  for (const auto& [choice, gap_m] : std::vector<std::pair<PlaceRule, double>>{
           {PlaceRule::kCloser, 0.004}, {PlaceRule::kCloser, -0.006}, {PlaceRule::kTrv, 0}, {PlaceRule::kId, 0}}) {
    const auto q = AskQuestions(tied(choice, gap_m), {}, kHighTrv, {});
    ASSERT_EQ(q.size(), 1u) << PlaceRuleName(choice) << " " << gap_m;
    EXPECT_EQ(q[0].kind, "place");
    EXPECT_NE(q[0].why.find(choice == PlaceRule::kCloser ? "nearer" : "told them apart"), std::string::npos)
        << q[0].why;
  }
  QuestionOptions strict;
  strict.place_doubt_gap_m = 0.05;
  EXPECT_EQ(AskQuestions(tied(PlaceRule::kCloser, 0.03), {}, kHighTrv, {}, strict).size(), 1u);
}

TEST(Questions, MoveThatBarelyLedIsAskedWithNoneAsAnAnswer) {
  const std::vector<RecognizedAction> actions = {Action("moveLeft", {3}, 40, "moveUp(3)", 5)};
  const auto q = AskQuestions(actions, {}, kHighTrv, {});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "action");
  EXPECT_EQ(q[0].readings, (std::vector<std::string>{"moveLeft(3)", "moveUp(3)", "none"}));
  // Implied actions have no model to doubt.
  RecognizedAction implied = Action("moveUp", {3}, 0, "", 0);
  implied.implied = true;
  EXPECT_TRUE(AskQuestions({implied}, {}, kHighTrv, {}).empty());
}

TEST(Questions, BlockJustOverTheThresholdIsAskedUnlessRegistered) {
  const std::vector<RecognizedAction> actions = {Action("moveUp", {2}, 60, "", 60),
                                                 Action("placeLeftOf", {2, 4}, 60, "", 60)};
  const std::map<int, double> trv = {{2, 14}, {4, 12}};
  const auto q = AskQuestions(actions, {}, trv, {4});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "relevance");
  EXPECT_EQ(q[0].block, 2);
  EXPECT_EQ(q[0].step, 0);
  QuestionOptions options;
  options.relevance_band = 1.2;
  EXPECT_TRUE(AskQuestions(actions, {}, trv, {4}, options).empty());
}

TEST(Questions, BumpThatWouldHaveMadeAnActionIsAsked) {
  ImpulseEvent quiet;
  quiet.block = 2;
  ImpulseEvent loud;
  loud.block = 3;
  loud.begin_frame = 200;
  loud.end_frame = 210;
  loud.displacement_m = 0.04;
  loud.duration_s = 0.5;
  loud.had_actions = true;
  loud.dropped = {"moveRight(3)"};
  ImpulseEvent knock = loud;  // a quick knock: clearly a bump, not asked
  knock.duration_s = 0.2;
  const auto q = AskQuestions({}, {quiet, knock, loud}, kHighTrv, {});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "bump");
  EXPECT_EQ(q[0].block, 3);
  EXPECT_EQ(q[0].readings, (std::vector<std::string>{"bump", "moveRight(3)"}));
  QuestionOptions options;
  options.ask_impulses = false;
  EXPECT_TRUE(AskQuestions({}, {loud}, kHighTrv, {}, options).empty());
}

TEST(Questions, JsonRoundTripAndRefusals) {
  Question q;
  q.kind = "place";
  q.begin_frame = 5;
  q.end_frame = 9;
  q.step = 2;
  q.readings = {"placeRightOf(1,4)", "placeLeftOf(1,3)"};
  q.why = "close";
  Question back;
  std::string error;
  ASSERT_TRUE(QuestionFromJson(QuestionToJson(q), &back, &error)) << error;
  EXPECT_EQ(back.kind, q.kind);
  EXPECT_EQ(back.step, 2);
  EXPECT_EQ(back.block, -1);
  EXPECT_EQ(back.readings, q.readings);
  nlohmann::json bad = QuestionToJson(q);
  bad.erase("step");
  EXPECT_FALSE(QuestionFromJson(bad, &back, &error));
  EXPECT_NE(error.find("step"), std::string::npos) << error;
  bad = QuestionToJson(q);
  bad["frames"] = {1};
  EXPECT_FALSE(QuestionFromJson(bad, &back, &error));
  EXPECT_NE(error.find("frames"), std::string::npos) << error;
}

TEST(Questions, OptionsAreChecked) {
  QuestionOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.relevance_band = 0.5;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("relevance_band"), std::string::npos);
}

// A carry that turns back with no lowering between (devset
// task2-slow-r3-distract: moveRight(1) at confidence 55, then moveLeft(1)
// at 6328): the weaker move is asked about, "none" among the readings. A
// move back after a place is a new carry, not asked; nor with the option
// off.
TEST(Questions, ACarryThatTurnsBackIsAskedAboutItsWeakerMove) {
  const std::vector<RecognizedAction> actions = {
      Action("moveUp", {1}, 150, "", 150, 100, 130),
      Action("moveRight", {1}, 55, "", 55, 140, 150),
      Action("moveLeft", {1}, 6328, "", 6328, 160, 260),
      Action("moveDown", {1}, 400, "placeLeftOf(1,4)", 340, 300, 330),
      Action("placeLeftOf", {1, 4}, 435, "", 435, 320, 350),
      Action("moveUp", {1}, 150, "", 150, 500, 530),
      Action("moveRight", {1}, 1378, "", 1378, 540, 600),
  };
  const auto questions = AskQuestions(actions, {}, kHighTrv, {4});
  ASSERT_EQ(questions.size(), 1u);
  EXPECT_EQ(questions[0].kind, "reversal");
  EXPECT_EQ(questions[0].step, 1);
  EXPECT_EQ(questions[0].block, 1);
  EXPECT_EQ(questions[0].begin_frame, 140);
  EXPECT_EQ(questions[0].readings, (std::vector<std::string>{"moveRight(1)", "none"}));
  EXPECT_NE(questions[0].why.find("moveLeft(1)"), std::string::npos) << questions[0].why;
  QuestionOptions off;
  off.ask_reversals = false;
  EXPECT_TRUE(AskQuestions(actions, {}, kHighTrv, {4}, off).empty());
}

}  // namespace
}  // namespace heed
