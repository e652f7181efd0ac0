#include "engine/hammer/block_episodes.h"

#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/hammer/hand_made_frames.h"

namespace heed {
namespace {

using hand_made::Desk;
using hand_made::kRestZ;

// Runs every frame of `desk` through `episodes` (no block relevant, no
// shake) and returns the events, in order.
std::vector<EpisodeEvent> Feed(BlockEpisodes& episodes, const Desk& desk, size_t from = 0) {
  std::vector<EpisodeEvent> all;
  for (size_t i = from; i < desk.frames().size(); ++i) {
    const WorldState& w = desk.frames()[i];
    for (const EpisodeEvent& e : episodes.Update(w, hand_made::Relevance(w, {}))) all.push_back(e);
  }
  return all;
}

// A lift, a carry and a set-down, then rest.
void LiftCarryLower(Desk& desk, int id) {
  desk.Move(id, {0, 0, 0.10}, 30);
  desk.Move(id, {0.20, 0, 0}, 30);
  desk.Move(id, {0, 0, -0.10}, 30);
  desk.Still(40);
}

TEST(BlockEpisodes, ABlockAtRestHasNoEpisode) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(60);
  EXPECT_TRUE(Feed(episodes, desk).empty());
  EXPECT_EQ(episodes.at(1).episode, 0);
  EXPECT_FALSE(episodes.at(1).manipulated);
}

TEST(BlockEpisodes, ALiftCarryAndSetDownIsOneEpisodeEndedAfterRest) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}, {2, {0.4, 0, kRestZ}}});
  desk.Still(15);
  LiftCarryLower(desk, 1);
  const std::vector<EpisodeEvent> events = Feed(episodes, desk);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, EpisodeEvent::Kind::kStarted);
  EXPECT_EQ(events[0].block, 1);
  EXPECT_EQ(events[1].kind, EpisodeEvent::Kind::kEnded);
  EXPECT_EQ(events[1].episode, 1);
  EXPECT_FALSE(events[1].is_impulse);
  const BlockTrack& track = episodes.at(1);
  ASSERT_EQ(track.episodes.size(), 1u);
  const Episode& ep = track.episodes[0];
  EXPECT_TRUE(ep.elevated);
  EXPECT_TRUE(ep.departed);
  // It starts within the lift's first motion window and ends once the
  // block has stayed within rest_radius_m (1 cm: the last 3 frames of the
  // set-down, which ends at frame 105) of one spot for rest_s (24 frames).
  EXPECT_GE(ep.start_frame, 15);
  EXPECT_LE(ep.start_frame, 22);
  EXPECT_GE(ep.end_frame, 105 - 3 + 24);
  EXPECT_LE(ep.end_frame, 105 + 24 + 2);
  EXPECT_EQ(track.EpisodeStart(1), ep.start_frame);
  EXPECT_EQ(track.EpisodeEnd(1), ep.end_t_s);
  EXPECT_EQ(track.EpisodeEnd(2), kEpisodeOpen);
  EXPECT_EQ(episodes.at(2).episode, 0);
}

TEST(BlockEpisodes, ABriefSlideOfAHandledBlockIsAnImpulse) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  LiftCarryLower(desk, 1);
  const size_t slide_from = desk.frames().size();
  desk.Move(1, {0.03, 0, 0}, 9);  // 3 cm in 0.3 s, never off the table
  desk.Still(40);
  const std::vector<EpisodeEvent> events = Feed(episodes, desk);
  ASSERT_EQ(events.size(), 4u);
  const EpisodeEvent& ended = events.back();
  EXPECT_EQ(ended.kind, EpisodeEvent::Kind::kEnded);
  EXPECT_EQ(ended.episode, 2);
  ASSERT_TRUE(ended.is_impulse);
  EXPECT_EQ(ended.impulse.block, 1);
  EXPECT_GE(ended.impulse.begin_frame, static_cast<int>(slide_from));
  // From where it was last seen settled: the slide's first centimetre
  // (rest_radius_m) is still inside the radius it rested in.
  EXPECT_NEAR(ended.impulse.displacement_m, 0.03, options.rest_radius_m);
  EXPECT_GT(ended.impulse.displacement_m, 0.015);
  EXPECT_LT(ended.impulse.duration_s, options.impulse_max_s);
  EXPECT_TRUE(episodes.at(1).episodes[1].impulse);
}

// The impulse rule covers handled blocks only, unless told otherwise.
TEST(BlockEpisodes, ASlideOfANeverHandledBlockIsLeftToRelevance) {
  for (bool handled_only : {true, false}) {
    HammerOptions options;
    options.impulse_handled_only = handled_only;
    BlockEpisodes episodes(options);
    Desk desk({{1, {0, 0, kRestZ}}});
    desk.Still(15);
    desk.Move(1, {0.03, 0, 0}, 9);
    desk.Still(40);
    const std::vector<EpisodeEvent> events = Feed(episodes, desk);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[1].is_impulse, !handled_only);
  }
}

TEST(BlockEpisodes, ARecognisedShakeEndsTheManipulationButNotTheEpisode) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  std::vector<EpisodeEvent> events;
  bool manipulated_before = false;
  for (const WorldState& w : desk.frames()) {
    RelevanceFrame r = hand_made::Relevance(w, {});
    if (w.frame >= 30) r.shaking = {1};
    if (w.frame == 40) r.shakes_recognised = {1};
    for (const EpisodeEvent& e : episodes.Update(w, r)) events.push_back(e);
    if (w.frame == 39) manipulated_before = episodes.at(1).manipulated;
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, EpisodeEvent::Kind::kStarted);
  EXPECT_EQ(events[1].kind, EpisodeEvent::Kind::kShakeRecognised);
  EXPECT_EQ(events[1].episode, 1);
  EXPECT_TRUE(manipulated_before);  // flagged frames stay evidence
  EXPECT_FALSE(episodes.at(1).manipulated);
  EXPECT_TRUE(episodes.at(1).in_episode);
  EXPECT_TRUE(episodes.at(1).episodes[0].shaken);
}

TEST(BlockEpisodes, RelevanceHistoryIsRunsOfFrames) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  for (int frame : {1, 2, 3, 7}) episodes.UpdateRelevance({4}, frame, frame / 30.0);
  const BlockTrack& track = episodes.at(4);
  ASSERT_EQ(track.relevant_runs.size(), 2u);
  EXPECT_EQ(track.relevant_runs[0].first, 1);
  EXPECT_EQ(track.relevant_runs[0].last, 3);
  EXPECT_EQ(track.relevant_runs[1].first, 7);
  EXPECT_TRUE(track.RelevantSince(5));
  EXPECT_FALSE(track.RelevantSince(8));
  EXPECT_TRUE(episodes.Relevant(4, 7));
  EXPECT_FALSE(episodes.Relevant(5, 0));  // no track
  // Relevant at a frame >= 4 no later than frame 5's time: no (3 < 4, 7 later).
  EXPECT_FALSE(track.RelevantBetween(4, 5 / 30.0));
  EXPECT_TRUE(track.RelevantBetween(2, 5 / 30.0));
  EXPECT_TRUE(track.RelevantBetween(4, 7 / 30.0));
}

// A reference the hand hides is where it last rested; one being moved is
// none.
TEST(BlockEpisodes, AHiddenReferenceIsWhereItLastRested) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}, {2, {0.1, 0, kRestZ}}});
  desk.Still(20);
  desk.Hide(2, 5);
  Feed(episodes, desk);
  const BlockMotion& now = episodes.at(1).tracker.current();
  const BlockMotion* hidden = BlockEpisodes::ReferenceMotion(episodes.at(2), now);
  ASSERT_NE(hidden, nullptr);
  EXPECT_NEAR(hidden->position_m.x(), 0.1, 1e-6);
  EXPECT_LT(hidden->frame, now.frame);
  const size_t from = desk.frames().size();
  desk.Move(2, {0, 0, 0.1}, 15);
  Feed(episodes, desk, from);
  EXPECT_EQ(BlockEpisodes::ReferenceMotion(episodes.at(2), episodes.at(1).tracker.current()), nullptr);
}

// A place accepted where the block rests: its place models wait until it
// has travelled place_min_travel_m from there.
TEST(BlockEpisodes, RestBesideResetsTheAnchor) {
  HammerOptions options;
  BlockEpisodes episodes(options);
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0.10, 0, 0}, 20);
  Feed(episodes, desk);
  ASSERT_TRUE(episodes.at(1).departed);
  episodes.RestBeside(1, desk.position(1));
  EXPECT_FALSE(episodes.at(1).departed);
  EXPECT_NEAR((episodes.at(1).anchor_m - desk.position(1)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace heed
