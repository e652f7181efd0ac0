// The consensus of several demonstrations on hand-made action sequences:
// an extra action, a missing one, a substitution, two demonstrations that
// disagree everywhere, and the refusals (issue 27).
#include "engine/consensus/consensus.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace heed {
namespace {

TaskAction A(const std::string& text) {
  TaskAction a;
  EXPECT_TRUE(ParseAction(text, &a).ok()) << text;
  return a;
}

// A demonstration whose every step its recogniser read clearly (margin =
// confidence: no runner-up close).
Demonstration Demo(const std::string& file, const std::vector<std::string>& script,
                   const std::vector<int>& registered = {}) {
  Demonstration d;
  d.file = file;
  d.kind = "recognition";
  int frame = 10;
  for (const std::string& text : script) {
    DemonstrationStep s;
    s.action = A(text);
    s.begin_frame = frame;
    s.end_frame = frame + 20;
    s.lead_frame = frame + 5;
    s.confidence = 50;
    s.margin = 50;
    s.runner_up = "moveUp(9)";
    d.steps.push_back(s);
    frame += 30;
  }
  for (int b : registered) d.registrations.push_back({b, 5});
  return d;
}

const std::vector<std::string> kTask1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                         "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};

Consensus Build(const std::vector<Demonstration>& demos) {
  Consensus c;
  const Status s = BuildConsensus(demos, ConsensusOptions{}, &c);
  EXPECT_TRUE(s.ok()) << s.message();
  return c;
}

std::vector<int> Agreements(const Consensus& c) {
  std::vector<int> k;
  for (const ConsensusStep& s : c.steps) k.push_back(s.agreement);
  return k;
}

TEST(Consensus, ThreeAgreeingDemonstrationsGiveTheScriptAllThreeOfThree) {
  const Consensus c = Build({Demo("a", kTask1), Demo("b", kTask1), Demo("c", kTask1)});
  EXPECT_EQ(c.Script(), kTask1);
  EXPECT_EQ(Agreements(c), std::vector<int>(8, 3));
  EXPECT_TRUE(c.questions.empty());
  EXPECT_TRUE(c.outvoted.empty());
  for (const ConsensusStep& s : c.steps) {
    EXPECT_EQ(s.of, 3);
    ASSERT_EQ(s.sources.size(), 3u);
    EXPECT_TRUE(s.others.empty());
  }
  // Where each step came from: demonstration and step, with its frames.
  EXPECT_EQ(c.steps[3].sources[1].demonstration, 1);
  EXPECT_EQ(c.steps[3].sources[1].step, 3);
  EXPECT_EQ(c.steps[3].sources[1].begin_frame, 100);
}

TEST(Consensus, AnExtraActionInOneOfThreeIsOutvoted) {
  // A hesitation mid-carry: the block goes back and on again.
  std::vector<std::string> hesitant = kTask1;
  hesitant.insert(hesitant.begin() + 2, {"moveRight(1)", "moveLeft(1)"});
  const Consensus c = Build({Demo("a", kTask1), Demo("b", hesitant), Demo("c", kTask1)});
  EXPECT_EQ(c.Script(), kTask1);
  EXPECT_EQ(Agreements(c), std::vector<int>(8, 3));
  EXPECT_TRUE(c.questions.empty());
  // The two extra moves are kept as outvoted, demonstration b's steps 2-3
  // (which of the two moveLeft(1) is the extra one the alignment decides).
  int outvoted_actions = 0;
  for (const OutvotedColumn& o : c.outvoted) {
    for (const ConsensusSource& s : o.sources) {
      EXPECT_EQ(s.demonstration, 1);
      ++outvoted_actions;
    }
  }
  EXPECT_EQ(outvoted_actions, 2);
}

TEST(Consensus, AMissingPlaceInOneOfThreeIsTwoOfThree) {
  std::vector<std::string> lost = kTask1;
  lost.erase(lost.begin() + 3);  // placeRightOf(1,4) not recognised
  const Consensus c = Build({Demo("a", kTask1), Demo("b", kTask1), Demo("c", lost)});
  EXPECT_EQ(c.Script(), kTask1);
  EXPECT_EQ(Agreements(c), (std::vector<int>{3, 3, 3, 2, 3, 3, 3, 3}));
  EXPECT_TRUE(c.questions.empty());
  const ConsensusStep& place = c.steps[3];
  ASSERT_EQ(place.others.size(), 1u);
  EXPECT_EQ(place.others[0].demonstration, 2);
  EXPECT_EQ(place.others[0].step, -1);
  // The steps after the gap point to demonstration c's own indices.
  EXPECT_EQ(c.steps[4].sources[2].step, 3);
}

TEST(Consensus, ASubstitutionInOneOfThreeIsTwoOfThreeWithTheOtherReadingKept) {
  std::vector<std::string> confused = kTask1;
  confused[3] = "placeLeftOf(1,3)";  // Fig. 5(d): the neighbour on the other side
  const Consensus c = Build({Demo("a", confused), Demo("b", kTask1), Demo("c", kTask1)});
  EXPECT_EQ(c.Script(), kTask1);
  EXPECT_EQ(c.steps[3].agreement, 2);
  ASSERT_EQ(c.steps[3].others.size(), 1u);
  EXPECT_EQ(c.steps[3].others[0].action, A("placeLeftOf(1,3)"));
  EXPECT_EQ(c.steps[3].others[0].demonstration, 0);
  EXPECT_TRUE(c.questions.empty());
}

TEST(Consensus, AMajorityTheRecognisersDoubtedAgainstAClearReadingIsAsked) {
  std::vector<std::string> confused = kTask1;
  confused[3] = "placeLeftOf(1,3)";
  Demonstration a = Demo("a", kTask1), b = Demo("b", kTask1), c3 = Demo("c", confused);
  a.steps[3].doubted = true;
  b.steps[3].doubted = true;
  const Consensus c = Build({a, b, c3});
  EXPECT_EQ(c.Script(), kTask1);  // the majority's reading stays until answered
  ASSERT_EQ(c.questions.size(), 1u);
  EXPECT_EQ(c.questions[0].kind, "close");
  EXPECT_EQ(c.questions[0].step, 3);
  EXPECT_EQ(c.questions[0].readings, (std::vector<std::string>{"placeRightOf(1,4)", "placeLeftOf(1,3)"}));
  EXPECT_EQ(c.steps[3].question, 0);
}

TEST(Consensus, TwoDemonstrationsThatDisagreeOnAStepGiveAQuestionThere) {
  std::vector<std::string> other = kTask1;
  other[3] = "placeLeftOf(1,3)";
  const Consensus c = Build({Demo("a", kTask1), Demo("b", other)});
  ASSERT_EQ(c.steps.size(), 8u);
  ASSERT_EQ(c.questions.size(), 1u);
  const ConsensusQuestion& q = c.questions[0];
  EXPECT_EQ(q.kind, "split");
  EXPECT_EQ(q.step, 3);
  EXPECT_EQ(q.votes, (std::vector<int>{1, 1}));
  EXPECT_EQ(q.readings.size(), 2u);
  EXPECT_NE(std::find(q.readings.begin(), q.readings.end(), "placeLeftOf(1,3)"), q.readings.end());
  EXPECT_NE(std::find(q.readings.begin(), q.readings.end(), "placeRightOf(1,4)"), q.readings.end());
  EXPECT_EQ(c.steps[3].agreement, 1);
  EXPECT_EQ(c.steps[3].question, 0);
}

TEST(Consensus, ATieIsKeptByTheHeavierReadingButStillAsked) {
  std::vector<std::string> other = kTask1;
  other[3] = "placeLeftOf(1,3)";
  Demonstration a = Demo("a", kTask1), b = Demo("b", other);
  a.steps[3].margin = 0;  // a's place barely led its runner-up
  const Consensus c = Build({a, b});
  EXPECT_EQ(c.steps[3].action, A("placeLeftOf(1,3)"));
  ASSERT_EQ(c.questions.size(), 1u);
  EXPECT_EQ(c.questions[0].readings[0], "placeLeftOf(1,3)");
  // And with the weights the other way round, the other reading.
  a.steps[3].margin = 50;
  b.steps[3].margin = 0;
  EXPECT_EQ(Build({a, b}).steps[3].action, A("placeRightOf(1,4)"));
}

TEST(Consensus, AStepOneOfTwoHasIsAPresenceQuestion) {
  std::vector<std::string> extra = kTask1;
  extra.insert(extra.begin() + 4, "moveRight(1)");
  const Consensus c = Build({Demo("a", kTask1), Demo("b", extra)});
  ASSERT_EQ(c.questions.size(), 1u);
  EXPECT_EQ(c.questions[0].kind, "presence");
  EXPECT_EQ(c.questions[0].readings, (std::vector<std::string>{"moveRight(1)", kNoStep}));
  EXPECT_EQ(c.steps.size(), 9u);
  EXPECT_EQ(c.steps[c.questions[0].step].action, A("moveRight(1)"));
  EXPECT_EQ(c.steps[c.questions[0].step].agreement, 1);
}

TEST(Consensus, TwoDemonstrationsThatDisagreeEverywhereAskAtEveryStep) {
  // The same blocks, not one action in common.
  const Consensus c =
      Build({Demo("a", kTask1),
             Demo("b", {"moveRight(1)", "placeLeftOf(1,4)", "moveLeft(4)", "placeLeftOf(4,1)"})});
  ASSERT_FALSE(c.steps.empty());
  for (size_t i = 0; i < c.steps.size(); ++i) {
    EXPECT_EQ(c.steps[i].agreement, 1) << i;
    EXPECT_GE(c.steps[i].question, 0)
        << "step " << i << " " << c.steps[i].action.ToString() << " has no question";
  }
  EXPECT_EQ(c.questions.size(), c.steps.size());
}

TEST(Consensus, TheOrderOfTheDemonstrationsDoesNotChangeTheScript) {
  std::vector<std::string> lost = kTask1, hesitant = kTask1;
  lost.erase(lost.begin() + 7);
  hesitant.insert(hesitant.begin() + 5, "moveLeft(4)");
  const Consensus abc = Build({Demo("a", kTask1), Demo("b", lost), Demo("c", hesitant)});
  const Consensus cba = Build({Demo("c", hesitant), Demo("b", lost), Demo("a", kTask1)});
  EXPECT_EQ(abc.Script(), kTask1);
  EXPECT_EQ(cba.Script(), kTask1);
  EXPECT_EQ(Agreements(abc), Agreements(cba));
}

TEST(Consensus, RegistrationsByTheSameVote) {
  const Consensus three = Build({Demo("a", kTask1, {4}), Demo("b", kTask1, {4}), Demo("c", kTask1, {4, 2})});
  EXPECT_EQ(three.registered, std::vector<int>{4});
  ASSERT_EQ(three.registrations.size(), 2u);
  EXPECT_EQ(three.registrations[0].block, 2);
  EXPECT_FALSE(three.registrations[0].registered);
  EXPECT_EQ(three.registrations[1].agreement, 3);
  EXPECT_TRUE(three.questions.empty());
  const Consensus two = Build({Demo("a", kTask1, {4}), Demo("b", kTask1)});
  EXPECT_EQ(two.registered, std::vector<int>{4});
  ASSERT_EQ(two.questions.size(), 1u);
  EXPECT_EQ(two.questions[0].kind, "registration");
  EXPECT_EQ(two.questions[0].block, 4);
}

TEST(Consensus, RefusesFewerThanTwoAnEmptyOneAndAnotherDesksBlocks) {
  Consensus c;
  Status s = BuildConsensus({Demo("only.json", kTask1)}, {}, &c);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("two or more"), std::string::npos) << s.message();
  s = BuildConsensus({Demo("a.json", kTask1), Demo("empty.json", {})}, {}, &c);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("empty.json: no recognised step"), std::string::npos) << s.message();
  s = BuildConsensus({Demo("a.json", kTask1), Demo("b.json", kTask1),
                      Demo("other-desk.json", {"moveUp(7)", "moveLeft(7)", "placeRightOf(7,8)"})},
                     {}, &c);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("other-desk.json: names blocks 7,8"), std::string::npos) << s.message();
  EXPECT_EQ(s.message().find("a.json"), std::string::npos) << s.message();
  // An extra block in one demonstration (a bump read as a move) is not
  // another desk.
  std::vector<std::string> bumped = kTask1;
  bumped.insert(bumped.begin() + 4, "moveRight(2)");
  EXPECT_TRUE(BuildConsensus({Demo("a", kTask1), Demo("b", bumped)}, {}, &c).ok());
}

TEST(Consensus, WeightsFollowTheLeadOverTheRunnerUp) {
  ConsensusOptions o;
  DemonstrationStep s;
  s.confidence = 100;
  s.runner_up = "moveLeft(1)";
  s.margin = 100;
  EXPECT_DOUBLE_EQ(ReadingWeight(s, o), 1.0);
  s.margin = 25;  // half of full_lead_fraction
  EXPECT_DOUBLE_EQ(ReadingWeight(s, o), 0.75);
  s.margin = -10;  // a tie-break chose it
  EXPECT_DOUBLE_EQ(ReadingWeight(s, o), 0.5);
  s.margin = 100;
  s.doubted = true;
  EXPECT_DOUBLE_EQ(ReadingWeight(s, o), 0.5);
  s.vouched = true;  // the teacher confirmed it
  EXPECT_DOUBLE_EQ(ReadingWeight(s, o), 1.0);
  o.doubted_weight = 0;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("doubted_weight"), std::string::npos);
}

}  // namespace
}  // namespace heed
