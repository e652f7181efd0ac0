#include "engine/hammer/action_filter.h"

#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace heed {
namespace {

// The filter over hand-made candidates of block 1 (and 2), whose
// manipulation episode 1 started at frame 10 and is open.
struct Filter {
  HammerOptions options;
  ReferencePreference preference{options.place_distance_tie_m};
  BlockEpisodes episodes{options};
  CandidateQueue candidates{options};
  ActionFilter filter{options, preference};
  ActionScript script;
  HammerFrame out;

  Filter() {
    for (int id : {1, 2}) {
      BlockTrack& track = episodes.Track(id);
      track.in_episode = true;
      track.episode = 1;
      Episode ep;
      ep.start_frame = 10;
      track.episodes.push_back(ep);
    }
  }
  // Block 1's episode ended at frame 200 (t 6.67 s).
  void EndEpisode() {
    BlockTrack& track = episodes.Track(1);
    track.in_episode = false;
    track.episodes.back().end_frame = 200;
    track.episodes.back().end_t_s = 200 / 30.0;
  }
  // A finished candidate of block 1 that took the lead `lead`-th, at frame
  // 10 * lead + 40.
  LeadCandidate& Add(int lead, Primitive primitive, double along_m, int reference = -1) {
    LeadCandidate c;
    c.slot = ActionSlot::Led(lead);
    c.key = ModelKey{primitive, 1, reference};
    c.episode = 1;
    c.begin_frame = 10 * lead + 35;
    c.lead_frame = 10 * lead + 40;
    c.lead_t_s = c.lead_frame / 30.0;
    c.end_frame = 10 * lead + 45;
    c.peak = 100;
    c.ratio = 2;
    c.max_along_m = along_m;
    c.finished = true;
    candidates.queue().push_back(c);
    return candidates.queue().back();
  }
  // Commits at 20 s (after every shake grace).
  void Commit(bool force = false) { filter.Commit(force, 20.0, &candidates, &episodes, &script, &out); }
  // The accepted actions in slot order, as "moveUp(1)" or "moveUp(1)*" when implied.
  std::vector<std::string> Accepted() {
    std::vector<std::string> names;
    for (const auto& [slot, a] : filter.accepted()) {
      if (!a.dropped) names.push_back(a.action.ToString() + (a.action.implied ? "*" : ""));
    }
    return names;
  }
};

using Names = std::vector<std::string>;

TEST(ActionFilter, AMoveShorterThanMinMoveIsAnAdjustment) {
  Filter f;
  f.Add(1, Primitive::kMoveRight, 0.015);
  f.Add(2, Primitive::kMoveRight, 0.025);
  f.Commit();
  EXPECT_TRUE(f.candidates.queue().empty());
  EXPECT_EQ(f.Accepted(), (Names{"moveRight(1)"}));
  EXPECT_EQ(f.filter.accepted().begin()->first, ActionSlot::Led(2));
}

TEST(ActionFilter, ACarryInTheAirImpliesTheLiftBeforeIt) {
  Filter f;
  f.Add(1, Primitive::kMoveRight, 0.20).rise_height_m = 0.08;
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)*", "moveRight(1)"}));
  const AcceptedAction& lift = f.filter.accepted().at(ActionSlot::Led(1).ImpliedBefore());
  EXPECT_EQ(lift.action.begin_frame, 10);  // the episode's start
  EXPECT_EQ(lift.action.end_frame, 45);    // the carry's rise
  EXPECT_EQ(lift.action.lead_frame, 50);
  EXPECT_EQ(lift.action.peak_confidence, 0);
  EXPECT_EQ(f.filter.LastAccepted(1)->slot, ActionSlot::Led(1));
  // A carry along the table implies nothing.
  Filter g;
  g.Add(1, Primitive::kMoveRight, 0.20).rise_height_m = 0.005;
  g.Commit();
  EXPECT_EQ(g.Accepted(), (Names{"moveRight(1)"}));
}

// Table I: a hesitation mid-move adds no action; the move resumed extends
// the earlier one, in the script too once it is recorded.
TEST(ActionFilter, TheSameMoveResumedExtendsTheEarlierOne) {
  Filter f;
  f.Add(1, Primitive::kMoveUp, 0.05);
  f.Commit();
  AcceptedAction& first = f.filter.accepted().at(ActionSlot::Led(1));
  first.recorded = true;
  f.script.Insert(first.slot, first.action);
  LeadCandidate& more = f.Add(2, Primitive::kMoveUp, 0.03);
  more.peak = 150;
  more.end_frame = 90;
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)"}));
  const AcceptedAction& lift = f.filter.accepted().at(ActionSlot::Led(1));
  EXPECT_DOUBLE_EQ(lift.travel_m, 0.08);
  EXPECT_EQ(lift.action.end_frame, 90);
  EXPECT_EQ(lift.action.peak_confidence, 150);
  EXPECT_EQ(f.out.extended, (std::vector<int>{0}));
  EXPECT_EQ(f.script.actions()[0].end_frame, 90);
  // A move back the other way in between makes the next one new.
  Filter g;
  g.Add(1, Primitive::kMoveUp, 0.05);
  g.Add(2, Primitive::kMoveDown, 0.05);
  g.Add(3, Primitive::kMoveUp, 0.05);
  g.Commit();
  EXPECT_EQ(g.Accepted(), (Names{"moveUp(1)", "moveDown(1)", "moveUp(1)"}));
}

// A slide along the table stopped mid-way long enough to end its episode
// (HammerOptions::slide_resume_gap_s) and pushed on the same way within
// 1 s is one move; pushed on after 3 s (let go and taken up again), or
// lifted in either episode, it is a second one.
TEST(ActionFilter, ASlideStoppedAndPushedOnSoonIsOneMove) {
  auto run = [](double gap_s, bool lifted) {
    Filter f;
    f.Add(1, Primitive::kMoveRight, 0.06);
    f.EndEpisode();  // at 6.67 s
    f.Commit();
    BlockTrack& track = f.episodes.Track(1);
    track.episodes.back().elevated = lifted;
    Episode next;
    next.start_t_s = 200 / 30.0 + gap_s;
    next.start_frame = 200 + static_cast<int>(30 * gap_s);
    track.episodes.push_back(next);
    track.episode = 2;
    track.in_episode = true;
    LeadCandidate& on = f.Add(2, Primitive::kMoveRight, 0.07);
    on.episode = 2;
    on.end_frame = 260;
    f.Commit();
    return f;
  };
  Filter resumed = run(0.4, false);
  EXPECT_EQ(resumed.Accepted(), (Names{"moveRight(1)"}));
  const AcceptedAction& slide = resumed.filter.accepted().at(ActionSlot::Led(1));
  EXPECT_DOUBLE_EQ(slide.travel_m, 0.13);
  EXPECT_EQ(slide.action.end_frame, 260);
  EXPECT_EQ(run(3.0, false).Accepted(), (Names{"moveRight(1)", "moveRight(1)"}));
  EXPECT_EQ(run(0.4, true).Accepted(), (Names{"moveRight(1)", "moveRight(1)"}));
}

// Table I: settling back after an overshoot (less than settle_fraction of
// the move it takes back) is an adjustment; a real move back is not.
TEST(ActionFilter, SettlingBackIsAnAdjustment) {
  Filter f;
  f.Add(1, Primitive::kMoveRight, 0.20);
  f.Add(2, Primitive::kMoveDown, 0.05);  // at right angles: does not hide it
  f.Add(3, Primitive::kMoveLeft, 0.05);  // 0.05 < 0.35 * 0.20
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveRight(1)", "moveDown(1)"}));
  Filter g;
  g.Add(1, Primitive::kMoveRight, 0.20);
  g.Add(2, Primitive::kMoveLeft, 0.10);
  g.Commit();
  EXPECT_EQ(g.Accepted(), (Names{"moveRight(1)", "moveLeft(1)"}));
}

TEST(ActionFilter, APlaceNeedsRestAtItsSpotAndImpliesTheLoweringAfterACarry) {
  Filter f;
  f.Add(1, Primitive::kMoveRight, 0.20).rise_height_m = 0.08;
  LeadCandidate& brief = f.Add(2, Primitive::kPlaceRightOf, 0, 2);
  brief.rest_frames = 2;
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)*", "moveRight(1)"}));
  LeadCandidate& place = f.Add(3, Primitive::kPlaceRightOf, 0, 2);
  place.rest_frames = 3;
  place.rest_position_m = Eigen::Vector3d(0.3, 0, 0.025);
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)*", "moveRight(1)", "moveDown(1)*", "placeRightOf(1,2)"}));
  const AcceptedAction& lowering = f.filter.accepted().at(ActionSlot::Led(3).ImpliedBefore());
  EXPECT_EQ(lowering.action.begin_frame, 55);  // the carry's end
  EXPECT_EQ(lowering.action.end_frame, 65);    // the place's rise
  const AcceptedAction& accepted = f.filter.accepted().at(ActionSlot::Led(3));
  EXPECT_TRUE(accepted.place);
  EXPECT_EQ(accepted.set_down_frame, 70);
  ASSERT_EQ(accepted.alternatives.size(), 1u);  // its own reference
  EXPECT_EQ(accepted.alternatives.begin()->first, place.key);
  // Its place models count travel from the spot again.
  EXPECT_TRUE(f.episodes.at(1).anchor_m == place.rest_position_m);
}

// One place action per set-down: a second place at the same rest position
// adds its references to the first.
TEST(ActionFilter, OneSetDownMakesOnePlace) {
  Filter f;
  const Eigen::Vector3d spot(0.3, 0, 0.025);
  LeadCandidate& first = f.Add(1, Primitive::kPlaceRightOf, 0, 2);
  first.rest_frames = 5;
  first.rest_position_m = spot;
  LeadCandidate& second = f.Add(2, Primitive::kPlaceLeftOf, 0, 3);
  second.rest_frames = 5;
  second.rest_position_m = spot + Eigen::Vector3d(0.01, 0, 0);
  const ModelKey left_of_3 = second.key;
  second.alternatives[left_of_3] = PlaceAlternative{left_of_3, 0.004, 80};
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"placeRightOf(1,2)"}));
  const AcceptedAction& place = f.filter.accepted().at(ActionSlot::Led(1));
  EXPECT_EQ(place.alternatives.size(), 2u);
  EXPECT_EQ(place.alternatives.at(left_of_3).peak, 80);
  // A new episode: the block rests elsewhere, so a place counts again.
  f.filter.OnEpisodeStart(1);
  LeadCandidate& third = f.Add(3, Primitive::kPlaceLeftOf, 0, 3);
  third.rest_frames = 5;
  third.rest_position_m = spot;
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"placeRightOf(1,2)", "placeLeftOf(1,3)"}));
}

TEST(ActionFilter, ACarryEndingOnTheTableImpliesTheLowering) {
  Filter f;
  f.Add(1, Primitive::kMoveUp, 0.08);
  f.Add(2, Primitive::kMoveRight, 0.20).rise_height_m = 0.08;
  f.EndEpisode();
  f.Commit();
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)", "moveRight(1)", "moveDown(1)*"}));
  const AcceptedAction& lowering = f.filter.accepted().at(ActionSlot::Led(2).ImpliedAfter());
  EXPECT_EQ(lowering.action.begin_frame, 65);  // the carry's end
  EXPECT_EQ(lowering.action.end_frame, 200);   // the episode's end
  // Not after a shaken (or bumped) episode.
  Filter g;
  g.Add(1, Primitive::kMoveRight, 0.20).rise_height_m = 0.08;
  g.EndEpisode();
  g.episodes.Track(1).episodes.back().shaken = true;
  g.Commit();
  EXPECT_EQ(g.Accepted(), (Names{"moveUp(1)*", "moveRight(1)"}));
}

// A candidate of an open episode waits shake_grace_s from its lead.
TEST(ActionFilter, ACandidateWaitsOutTheShakeGrace) {
  Filter f;
  f.Add(1, Primitive::kMoveUp, 0.08);  // lead at 1.67 s
  f.filter.Commit(false, 2.0, &f.candidates, &f.episodes, &f.script, &f.out);
  EXPECT_TRUE(f.Accepted().empty());
  EXPECT_EQ(f.candidates.queue().size(), 1u);
  f.filter.Commit(false, 3.7, &f.candidates, &f.episodes, &f.script, &f.out);
  EXPECT_EQ(f.Accepted(), (Names{"moveUp(1)"}));
  // An unfinished one waits for its end, unless forced.
  Filter g;
  g.Add(1, Primitive::kMoveUp, 0.08).finished = false;
  g.Commit();
  EXPECT_TRUE(g.Accepted().empty());
  g.Commit(true);
  EXPECT_EQ(g.Accepted(), (Names{"moveUp(1)"}));
}

TEST(ActionFilter, AShakeOrABumpDropsTheEpisodesPendingActions) {
  Filter f;
  f.Add(1, Primitive::kMoveUp, 0.08);
  f.Add(2, Primitive::kMoveRight, 0.20);
  f.Commit();
  std::map<ActionSlot, std::string> names;
  f.filter.PendingNames(1, 1, &names);
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names.begin()->second, "moveUp(1)");
  f.filter.DropEpisode(1, 1);
  names.clear();
  f.filter.PendingNames(1, 1, &names);
  EXPECT_TRUE(names.empty());
  EXPECT_TRUE(f.Accepted().empty());
}

// HammerFrame::leading shows what already passes, without accepting it.
TEST(ActionFilter, LeadingShowsCandidatesThatPassSoFar) {
  Filter f;
  f.Add(1, Primitive::kMoveUp, 0.08).finished = false;
  f.Add(2, Primitive::kMoveRight, 0.01).finished = false;
  f.filter.ShowLeading(f.candidates, f.episodes, &f.out);
  ASSERT_EQ(f.out.leading.size(), 1u);
  EXPECT_EQ(f.out.leading[0].ToString(), "moveUp(1)");
  EXPECT_TRUE(f.Accepted().empty());
}

}  // namespace
}  // namespace heed
