#include "engine/hammer/pending_resolver.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

const ModelKey kRightOf4{Primitive::kPlaceRightOf, 1, 4};
const ModelKey kLeftOf3{Primitive::kPlaceLeftOf, 1, 3};

// Block 1's manipulation episode 1 ran from frame 10 to 5 s; blocks 3 and
// 4 stood still. Relevance histories and accepted actions are set by hand.
struct Desk {
  HammerOptions options;
  ReferencePreference preference{options.place_distance_tie_m};
  BlockEpisodes episodes{options};
  ActionFilter filter{options, preference};
  PlaceResolver places{options, preference};
  PendingResolver resolver{options, places};
  ActionScript script;

  Desk() {
    for (int id : {1, 3, 4}) episodes.Track(id);
    BlockTrack& actor = episodes.Track(1);
    actor.episode = 1;
    Episode ep;
    ep.start_frame = 10;
    ep.end_t_s = 5.0;
    ep.end_frame = 150;
    actor.episodes.push_back(ep);
  }
  AcceptedAction& Accept(int lead, const char* name, std::vector<int> args) {
    AcceptedAction a;
    a.slot = ActionSlot::Led(lead);
    a.actor = 1;
    a.episode = 1;
    a.action.name = name;
    a.action.args = std::move(args);
    a.place = a.action.name.rfind("place", 0) == 0;
    filter.accepted().insert_or_assign(a.slot, a);
    return filter.accepted().at(a.slot);
  }
  AcceptedAction& AcceptPlace() {
    AcceptedAction& p = Accept(2, "placeRightOf", {1, 4});
    p.set_down_frame = 100;
    p.alternatives = {{kRightOf4, {kRightOf4, 0.010, 60}}, {kLeftOf3, {kLeftOf3, 0.004, 70}}};
    p.peak_readings = {{"placeRightOf(1,4)", 60}, {"placeLeftOf(1,3)", 70}};
    return p;
  }
  void Relevant(int block, int frame) { episodes.UpdateRelevance({block}, frame, frame / 30.0); }
  // Block `id` manipulated from `start_frame` to `end_t_s`, travelling.
  void Manipulate(int id, int start_frame, double end_t_s) {
    Episode e;
    e.start_frame = start_frame;
    e.end_t_s = end_t_s;
    e.departed = true;
    episodes.Track(id).episodes.push_back(e);
    episodes.Track(id).episode = static_cast<int>(episodes.Track(id).episodes.size());
  }
  HammerFrame Resolve(double t_s, bool force = false) {
    HammerFrame out;
    resolver.Resolve(force, t_s, episodes, &filter, &script, &out);
    return out;
  }
};

TEST(PendingResolver, AMoveIsRecordedOnceItsBlockWasRelevantInItsEpisode) {
  Desk d;
  d.Accept(1, "moveUp", {1});
  EXPECT_EQ(d.Resolve(1.0).pending.size(), 1u);
  d.Relevant(1, 40);
  const HammerFrame out = d.Resolve(1.5);
  ASSERT_EQ(out.recorded.size(), 1u);
  EXPECT_EQ(out.recorded[0].ToString(), "moveUp(1)");
  EXPECT_TRUE(out.pending.empty());
  ASSERT_EQ(d.script.actions().size(), 1u);
}

// Dropped once its episode ended relevance_grace_s ago without it; a block
// that became relevant only later (grasped after a bump slid it) does not
// make the bump a move.
TEST(PendingResolver, AMoveOfABlockNeverRelevantInItsEpisodeIsDropped) {
  Desk d;
  d.Accept(1, "moveRight", {1});
  d.Relevant(1, 400);  // 13.3 s: long after the episode and its grace
  EXPECT_EQ(d.Resolve(5.9).pending.size(), 1u);
  const HammerFrame out = d.Resolve(6.0);
  EXPECT_TRUE(out.recorded.empty());
  EXPECT_TRUE(out.pending.empty());
  EXPECT_TRUE(d.script.actions().empty());
}

// A place waits until every tied reference has been relevant; the
// registered one then wins (Fig. 5(d)).
TEST(PendingResolver, APlaceWaitsForItsReferencesThenTakesThePreferredOne) {
  Desk d;
  d.AcceptPlace();
  d.Relevant(1, 20);
  d.Relevant(4, 150);
  d.preference.Observe({4}, {});
  HammerFrame out = d.Resolve(7.0);
  EXPECT_TRUE(out.recorded.empty());
  ASSERT_EQ(out.pending.size(), 1u);
  EXPECT_EQ(out.pending[0].ToString(), "placeRightOf(1,4)");  // the relevant one so far
  d.Relevant(3, 250);
  out = d.Resolve(8.4);
  ASSERT_EQ(out.recorded.size(), 1u);
  const RecognizedAction& place = out.recorded[0];
  EXPECT_EQ(place.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(place.place_choice, PlaceRule::kRegistered);
  EXPECT_EQ(place.peak_confidence, 60);  // the chosen reference's
  EXPECT_EQ(place.runner_up, "placeLeftOf(1,3)");
  EXPECT_EQ(place.margin, -10);
}

// ... or until its deadline, the end of the next manipulation of the task
// (plus relevance_grace_s): then a reference never relevant is out.
TEST(PendingResolver, APlaceIsSettledAtItsDeadline) {
  Desk d;
  d.AcceptPlace();
  d.Relevant(1, 20);
  d.Relevant(4, 150);
  d.Manipulate(4, 240, 8.0);
  for (int f = 240; f < 280; ++f) d.Relevant(4, f);
  EXPECT_TRUE(d.Resolve(8.9).recorded.empty());
  const HammerFrame out = d.Resolve(9.0);
  ASSERT_EQ(out.recorded.size(), 1u);
  EXPECT_EQ(out.recorded[0].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(out.recorded[0].place_choice, PlaceRule::kRelevance);
}

// A reference nobody touched is never relevant; block 1 came to rest on
// the table 4 mm from the spot beside block 4 (PlaceAlternative::set_down_m):
// at the end the set-down credits block 4, the place is recorded and says
// so (PlaceRule::kSetDown). Block 3's spot, 2 cm off, is not credited.
TEST(PendingResolver, APlaceWithNoRelevantReferenceIsCreditedByItsSetDown) {
  Desk d;
  AcceptedAction& p = d.AcceptPlace();
  p.alternatives.at(kRightOf4).set_down_m = 0.004;
  p.alternatives.at(kLeftOf3).set_down_m = 0.02;
  d.Relevant(1, 20);
  EXPECT_EQ(d.Resolve(7.0).pending.size(), 1u);
  const HammerFrame out = d.Resolve(7.0, true);
  ASSERT_EQ(out.recorded.size(), 1u);
  EXPECT_EQ(out.recorded[0].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(out.recorded[0].place_choice, PlaceRule::kSetDown);
  ASSERT_EQ(d.script.actions().size(), 1u);
}

// The credit is only for a set-down none of whose references was relevant:
// a relevant tied reference is still preferred to a credited one.
TEST(PendingResolver, ARelevantReferenceIsPreferredToOneTheSetDownCredits) {
  Desk d;
  AcceptedAction& p = d.AcceptPlace();
  p.alternatives.at(kRightOf4).set_down_m = 0.004;
  d.Relevant(1, 20);
  d.Relevant(3, 150);
  const HammerFrame out = d.Resolve(7.0, true);
  ASSERT_EQ(out.recorded.size(), 1u);
  EXPECT_EQ(out.recorded[0].ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(out.recorded[0].place_choice, PlaceRule::kRelevance);
}

TEST(PendingResolver, APlaceWithNoRelevantReferenceIsDroppedAtTheEnd) {
  Desk d;
  d.AcceptPlace();
  d.Relevant(1, 20);
  EXPECT_EQ(d.Resolve(7.0).pending.size(), 1u);
  const HammerFrame out = d.Resolve(7.0, true);
  EXPECT_TRUE(out.recorded.empty());
  EXPECT_TRUE(out.pending.empty());
}

}  // namespace
}  // namespace heed
