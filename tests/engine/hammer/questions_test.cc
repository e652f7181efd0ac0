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
  for (const auto& [choice, gap_m] : std::vector<std::pair<PlaceRule, double>>{{PlaceRule::kCloser, 0.004},
                                                                               {PlaceRule::kCloser, -0.006},
                                                                               {PlaceRule::kTrv, 0},
                                                                               {PlaceRule::kId, 0}}) {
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

// A reference the set-down credited (PlaceRule::kSetDown) was never moved,
// so its TRV is about 0: that is not a doubt about the place, and it is not
// asked about. The same reference named by a place settled by its TRV is.
TEST(Questions, AReferenceTheSetDownCreditedIsNotAskedAboutItsTrv) {
  RecognizedAction place = Action("placeLeftOf", {2, 5}, 60, "", 60);
  place.place_choice = PlaceRule::kSetDown;
  const std::map<int, double> trv = {{2, 120}};
  EXPECT_TRUE(AskQuestions({Action("moveRight", {2}, 60, "", 60), place}, {}, trv, {}).empty());
  place.place_choice = PlaceRule::kNone;
  const auto q = AskQuestions({Action("moveRight", {2}, 60, "", 60), place}, {}, trv, {});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "relevance");
  EXPECT_EQ(q[0].block, 5);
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

// A block slid one way, let go, and slid back seconds later (two steps,
// with no lowering, as the spec writes a slide) is not a carry that turned
// back (QuestionOptions::turn_back_gap_s); the same turn within a second
// is asked.
TEST(Questions, ASlideBackLongAfterASlideIsNotAReversal) {
  const std::vector<RecognizedAction> apart = {
      Action("moveRight", {1}, 190, "", 190, 1317, 1339),
      Action("moveLeft", {1}, 222, "", 222, 1670, 1735),
  };
  EXPECT_TRUE(AskQuestions(apart, {}, kHighTrv, {}).empty());
  const std::vector<RecognizedAction> turned = {
      Action("moveRight", {1}, 190, "", 190, 1317, 1339),
      Action("moveLeft", {1}, 222, "", 222, 1360, 1420),
  };
  const auto q = AskQuestions(turned, {}, kHighTrv, {});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "reversal");
  EXPECT_EQ(q[0].step, 0);
}

// Evidence of a desk where block `id` is seen as `seen_by` (0: stale) from
// frame b to e, at rest elsewhere and in the frames around.
struct Desk {
  std::map<int, Eigen::Vector3d> at;  // each block's position
  QuestionEvidence evidence;
  void Frames(int from, int to, const std::map<int, std::pair<int, Eigen::Vector3d>>& override = {}) {
    for (int f = from; f <= to; ++f) {
      WorldState w;
      w.frame = f;
      w.t_s = f / 30.0;
      RelevanceFrame r;
      for (const auto& [id, p] : at) {
        TrackedBlock b;
        b.id = id;
        b.size_m = 0.06;
        b.seen_by = 2;
        b.position_in_world = p;
        const auto o = override.find(id);
        if (o != override.end()) {
          b.seen_by = o->second.first;
          b.stale = b.seen_by == 0;
          b.position_in_world = o->second.second;
        }
        w.blocks.push_back(b);
        r.relevant.push_back(id);
      }
      evidence.Add(w, r);
    }
  }
};

Desk RowOfThree() {
  Desk d;
  d.at = {{1, {0.2, 0.05, 0.03}}, {3, {0.0, 0.05, 0.03}}, {4, {-0.2, 0.05, 0.03}}};
  return d;
}

// Relevance near the threshold (TRV 20 against 10) is asked about a block
// slid 3 cm (a knock's reach), not about one slid 15 cm along the table
// (QuestionOptions::knock_reach_m): nothing but a deliberate hand moves a
// block that far. Before, both were asked.
TEST(Questions, ABlockSlidFartherThanAKnockIsNotAskedAboutItsRelevance) {
  const std::map<int, double> low_trv = {{1, 20}};
  for (double slid_m : {0.03, 0.15}) {
    const std::vector<RecognizedAction> actions = {Action("moveLeft", {1}, 300, "", 300, 40, 70)};
    Desk d = RowOfThree();
    d.Frames(0, 39);
    for (int f = 40; f <= 70; ++f) {
      d.Frames(f, f, {{1, {2, {0.2 - slid_m * (f - 40) / 30.0, 0.05, 0.03}}}});
    }
    d.at[1] = {0.2 - slid_m, 0.05, 0.03};
    d.Frames(71, 200);
    const auto q = AskQuestions(actions, {}, low_trv, {}, {}, &d.evidence);
    if (slid_m > 0.08) {
      EXPECT_TRUE(q.empty()) << q.front().why;
      continue;
    }
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].kind, "relevance");
    EXPECT_EQ(q[0].block, 1);
  }
}

// Perception: a lift whose block only one camera saw above the table,
// never both cameras within 10 s (a slide under the hand reads so), is
// asked about; the same lift seen in the air by both cameras, then or a
// few seconds later in its carry, is not, nor one the hand hid (the bridge
// filled in its path). Before, nothing was asked.
TEST(Questions, ALiftOnlyOneCameraSawIsAskedAboutPerception) {
  const std::vector<RecognizedAction> actions = {Action("moveUp", {1}, 300, "", 300, 10, 40),
                                                 Action("moveLeft", {1}, 900, "", 900, 45, 90),
                                                 Action("moveDown", {1}, 400, "", 400, 95, 120)};
  for (int seen_by : {0, 1, 2}) {
    for (bool later_by_two : {false, true}) {
      Desk d = RowOfThree();
      d.Frames(0, 9);
      d.Frames(10, 40, {{1, {seen_by, {0.2, 0.05, 0.08}}}});
      d.Frames(41, 60, {{1, {later_by_two ? 2 : 1, {0.15, 0.05, 0.08}}}});
      d.Frames(61, 400);
      const auto q = AskQuestions(actions, {}, kHighTrv, {}, {}, &d.evidence);
      if (seen_by != 1 || later_by_two) {
        EXPECT_TRUE(q.empty()) << seen_by << " " << q.front().why;
        continue;
      }
      ASSERT_EQ(q.size(), 1u) << seen_by;
      EXPECT_EQ(q[0].kind, "perception");
      EXPECT_EQ(q[0].step, 0);
      EXPECT_EQ(q[0].readings, (std::vector<std::string>{"moveUp(1)", "none"}));
      EXPECT_NE(q[0].why.find("one camera only"), std::string::npos) << q[0].why;
    }
  }
}

// The camera's line tells a lift from a slide. Block 1 goes from x 0.2 to
// x 0 along y 0.05, seen by both cameras at rest before and after, by one
// camera (its line running down and away, towards +x +y) at 5 cm above the
// table in between. Lifted, it is over its path and the line meets the
// table 2.8 cm off it: the lift is what the camera saw, nothing is asked.
// Slid, the line meets the table on the path and the one-camera position
// hangs 2.8 cm off it towards the camera: asked. Before, both were asked.
TEST(Questions, AOneCameraLiftOverItsPathIsNotAskedASlideIs) {
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.45, -0.8).normalized();
  auto ask = [&](bool slid) {
    QuestionEvidence evidence;
    for (int f = 0; f <= 80; ++f) {
      WorldState w;
      w.frame = f;
      w.t_s = f / 30.0;
      TrackedBlock b;
      b.id = 1;
      b.size_m = 0.06;
      b.seen_by = 2;
      b.position_in_world = {f <= 9 ? 0.2 : 0.0, 0.05, 0.03};
      if (f >= 10 && f <= 60) {
        const double x = 0.2 - 0.2 * (f - 10) / 50.0;
        const Eigen::Vector3d on_path(x, 0.05, 0.08);  // lifted 5 cm over the path
        const Eigen::Vector3d on_table(x, 0.05, 0.03);
        b.seen_by = 1;
        b.single_camera_line = line;
        // Slid: on the table, seen 5 cm up along the camera's line.
        b.position_in_world = slid ? Eigen::Vector3d(on_table + 0.05 / line.z() * line) : on_path;
      }
      w.blocks.push_back(b);
      RelevanceFrame r;
      r.relevant = {1};
      evidence.Add(w, r);
    }
    const std::vector<RecognizedAction> actions = {Action("moveUp", {1}, 300, "", 300, 10, 20),
                                                   Action("moveLeft", {1}, 900, "", 900, 21, 50),
                                                   Action("moveDown", {1}, 400, "", 400, 51, 60)};
    return AskQuestions(actions, {}, kHighTrv, {}, {}, &evidence);
  };
  EXPECT_TRUE(ask(false).empty()) << ask(false).front().why;
  const auto slid = ask(true);
  ASSERT_EQ(slid.size(), 2u);  // the lift and the lowering
  EXPECT_EQ(slid[0].kind, "perception");
  EXPECT_EQ(slid[0].readings, (std::vector<std::string>{"moveUp(1)", "none"}));
  EXPECT_EQ(slid[1].readings, (std::vector<std::string>{"moveDown(1)", "none"}));
  EXPECT_NE(slid[0].why.find("meets the table 0.0 cm from its path"), std::string::npos) << slid[0].why;
}

// Sequence: a lift of block 3 with nothing after it (the hand letting go
// after a set-down beside block 1), and a lowering with no lift before it
// (a lost first lift). Both asked, with the readings to choose from.
TEST(Questions, ALiftWithNothingAfterItAndALoweringWithNoLiftAreAsked) {
  Desk d = RowOfThree();
  d.Frames(0, 400);
  const std::vector<RecognizedAction> hanging = {
      Action("moveUp", {3}, 300, "", 300, 10, 40), Action("moveRight", {3}, 900, "", 900, 45, 90),
      Action("moveDown", {3}, 400, "", 400, 95, 120), Action("placeRightOf", {3, 1}, 400, "", 400, 110, 130),
      Action("moveUp", {3}, 200, "", 200, 200, 220)};
  const auto q = AskQuestions(hanging, {}, kHighTrv, {}, {}, &d.evidence);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "sequence");
  EXPECT_EQ(q[0].step, 4);
  EXPECT_EQ(q[0].readings, (std::vector<std::string>{"moveUp(3)", "none"}));
  const std::vector<RecognizedAction> lost = {Action("moveLeft", {3}, 900, "", 900, 45, 90),
                                              Action("moveDown", {3}, 400, "", 400, 95, 120)};
  const auto q2 = AskQuestions(lost, {}, kHighTrv, {}, {}, &d.evidence);
  ASSERT_EQ(q2.size(), 1u);
  EXPECT_EQ(q2[0].kind, "sequence");
  EXPECT_EQ(q2[0].step, 1);
  EXPECT_EQ(q2[0].readings, (std::vector<std::string>{"moveDown(3)", "moveUp(3) before it"}));
  // Without the evidence (no recogniser's view), nothing is asked.
  EXPECT_TRUE(AskQuestions(lost, {}, kHighTrv, {}).empty());
}

// HAMMER: a lift 0.3 s after the same block's lowering, no place between
// (an extra moveUp(3) right after moveDown(3)): asked about the lift. The
// same lift 5 s later (the block moved again) is not.
TEST(Questions, ALiftStraightAfterItsLoweringIsAsked) {
  Desk d = RowOfThree();
  d.Frames(0, 600);
  auto script = [](int lift_begin) {
    return std::vector<RecognizedAction>{
        Action("moveUp", {3}, 300, "", 300, 10, 40),
        Action("moveLeft", {3}, 900, "", 900, 45, 90),
        Action("moveDown", {3}, 400, "", 400, 95, 120),
        Action("moveUp", {3}, 300, "", 300, lift_begin, lift_begin + 20),
        Action("moveLeft", {3}, 900, "", 900, lift_begin + 25, lift_begin + 60),
        Action("moveDown", {3}, 400, "", 400, lift_begin + 65, lift_begin + 90)};
  };
  const auto q = AskQuestions(script(129), {}, kHighTrv, {}, {}, &d.evidence);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].kind, "reversal");
  EXPECT_EQ(q[0].step, 3);
  EXPECT_TRUE(AskQuestions(script(270), {}, kHighTrv, {}, {}, &d.evidence).empty());
}

// Sequence: block 1 set down 1 cm from the spot right of block 3 with no
// place recorded (a hesitant teacher's last place lost): asked, the place
// among the readings. Set down 6 cm from it, in free space: not asked.
TEST(Questions, ASetDownBesideABlockWithNoPlaceIsAsked) {
  for (double off : {0.01, 0.06}) {
    Desk d = RowOfThree();
    d.at[1] = {0.0 + 0.08 + off, 0.05, 0.03};  // right of block 3 (0.06 blocks, 2 cm gap)
    d.Frames(0, 300);
    const std::vector<RecognizedAction> actions = {Action("moveUp", {1}, 300, "", 300, 10, 40),
                                                   Action("moveLeft", {1}, 900, "", 900, 45, 90),
                                                   Action("moveDown", {1}, 400, "", 400, 95, 120)};
    const auto q = AskQuestions(actions, {}, kHighTrv, {}, {}, &d.evidence);
    if (off > 0.05) {
      EXPECT_TRUE(q.empty()) << q.front().why;
      continue;
    }
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].kind, "sequence");
    EXPECT_EQ(q[0].block, 1);
    EXPECT_EQ(q[0].readings, (std::vector<std::string>{"no place", "placeRightOf(1,3)"}));
  }
}

}  // namespace
}  // namespace heed
