#include "engine/hammer/place_resolver.h"

#include <map>

#include <gtest/gtest.h>

#include "engine/hammer/reference_preference.h"

namespace heed {
namespace {

const ModelKey kRightOf4{Primitive::kPlaceRightOf, 1, 4};
const ModelKey kLeftOf3{Primitive::kPlaceLeftOf, 1, 3};

// Fig. 5(d): registered first, then the closer spot (beyond
// place_distance_tie_m), then the higher TRV, then the lower id; the rule
// that decided is reported.
TEST(ReferencePreference, RegisteredThenCloserThenTrvThenId) {
  ReferencePreference p(0.005);
  PlaceRule rule = PlaceRule::kNone;
  p.Observe({4}, {{3, 80}, {4, 15}});
  EXPECT_TRUE(p.Prefers(kRightOf4, 0.02, kLeftOf3, 0.001, &rule));  // though 3's spot is nearer
  EXPECT_EQ(rule, PlaceRule::kRegistered);
  EXPECT_FALSE(p.Prefers(kLeftOf3, 0.001, kRightOf4, 0.02));
  p.Observe({}, {{3, 80}, {4, 15}});
  EXPECT_TRUE(p.Prefers(kRightOf4, 0.002, kLeftOf3, 0.010, &rule));
  EXPECT_EQ(rule, PlaceRule::kCloser);
  EXPECT_TRUE(p.Prefers(kLeftOf3, 0.002, kRightOf4, 0.006, &rule));  // 4 mm: a tie of distance
  EXPECT_EQ(rule, PlaceRule::kTrv);
  EXPECT_EQ(p.Trv(3), 80);
  EXPECT_EQ(p.Trv(7), 0);
  p.Observe({}, {});
  EXPECT_TRUE(p.Prefers(kLeftOf3, 0.002, kRightOf4, 0.002, &rule));
  EXPECT_EQ(rule, PlaceRule::kId);
  EXPECT_FALSE(p.Prefers(kRightOf4, 0.002, kLeftOf3, 0.002));
}

// Blocks 1 (the actor), 3 and 4, with relevance histories set by hand.
struct Desk {
  HammerOptions options;
  ReferencePreference preference{options.place_distance_tie_m};
  BlockEpisodes episodes{options};
  PlaceResolver places{options, preference};
  std::map<ModelKey, PlaceAlternative> tied = {{kRightOf4, {kRightOf4, 0.010, 60}},
                                               {kLeftOf3, {kLeftOf3, 0.004, 70}}};
  Desk() {
    for (int id : {1, 3, 4}) episodes.Track(id);
  }
};

TEST(PlaceResolver, BestIsThePreferredRelevantReference) {
  Desk d;
  EXPECT_EQ(d.places.Best(d.tied, 100, false, d.episodes), nullptr);       // none relevant yet
  EXPECT_EQ(d.places.Best(d.tied, 100, true, d.episodes)->key, kLeftOf3);  // its spot is nearer
  d.episodes.UpdateRelevance({4}, 150, 5.0);
  EXPECT_EQ(d.places.Best(d.tied, 100, false, d.episodes)->key, kRightOf4);
  EXPECT_EQ(d.places.Best(d.tied, 160, false, d.episodes), nullptr);  // relevant before, not since
  d.episodes.UpdateRelevance({3}, 170, 5.7);
  EXPECT_EQ(d.places.Best(d.tied, 100, false, d.episodes)->key, kLeftOf3);
}

TEST(PlaceResolver, ChoiceSaysWhichRuleDecided) {
  Desk d;
  RecognizedAction a;
  // Alone: no choice.
  const std::map<ModelKey, PlaceAlternative> alone = {{kRightOf4, d.tied.at(kRightOf4)}};
  d.places.SetChoice(alone, 100, alone.at(kRightOf4), d.episodes, &a);
  EXPECT_EQ(a.place_choice, PlaceRule::kNone);
  // The other tied but was never relevant.
  d.episodes.UpdateRelevance({4}, 150, 5.0);
  d.places.SetChoice(d.tied, 100, d.tied.at(kRightOf4), d.episodes, &a);
  EXPECT_EQ(a.place_choice, PlaceRule::kRelevance);
  EXPECT_EQ(a.place_gap_m, 0);
  // Both relevant, 4 registered: chosen though 3's spot is 6 mm nearer.
  d.episodes.UpdateRelevance({3}, 170, 5.7);
  d.preference.Observe({4}, {});
  d.places.SetChoice(d.tied, 100, d.tied.at(kRightOf4), d.episodes, &a);
  EXPECT_EQ(a.place_choice, PlaceRule::kRegistered);
  EXPECT_NEAR(a.place_gap_m, -0.006, 1e-12);
  d.preference.Observe({}, {});
  d.places.SetChoice(d.tied, 100, d.tied.at(kLeftOf3), d.episodes, &a);
  EXPECT_EQ(a.place_choice, PlaceRule::kCloser);
  EXPECT_NEAR(a.place_gap_m, 0.006, 1e-12);
}

// A place's references are settled by the end of the next manipulation of
// another block after the set-down: one that travelled, was no shake and
// no bump, and in which that block was relevant.
TEST(PlaceResolver, DeadlineIsTheNextManipulationOfTheTask) {
  Desk d;
  auto episode = [](int start_frame, double end_t_s, bool departed) {
    Episode e;
    e.start_frame = start_frame;
    e.start_t_s = start_frame / 30.0;
    e.end_t_s = end_t_s;
    e.departed = departed;
    return e;
  };
  BlockTrack& b4 = d.episodes.Track(4);
  b4.episodes.push_back(episode(50, 3.0, true));    // before the set-down at 100
  b4.episodes.push_back(episode(150, 7.0, false));  // never travelled
  b4.episodes.push_back(episode(300, 12.0, true));
  BlockTrack& b3 = d.episodes.Track(3);
  b3.episodes.push_back(episode(200, 9.0, true));  // 3 never relevant: a knock
  Episode shaken = episode(250, 10.0, true);
  shaken.shaken = true;
  b4.episodes.insert(b4.episodes.begin() + 2, shaken);
  d.episodes.UpdateRelevance({4}, 140, 4.7);
  // Block 4 relevant from frame 140 on: its episodes from 150 count when
  // they travelled and were no shake.
  for (int f = 141; f < 400; ++f) d.episodes.UpdateRelevance({4}, f, f / 30.0);
  EXPECT_EQ(d.places.Deadline(1, 100, d.episodes), 12.0);
  EXPECT_EQ(d.places.Deadline(1, 320, d.episodes), kEpisodeOpen);
  // The actor's own episodes never count.
  EXPECT_EQ(d.places.Deadline(4, 100, d.episodes), kEpisodeOpen);
}

}  // namespace
}  // namespace heed
