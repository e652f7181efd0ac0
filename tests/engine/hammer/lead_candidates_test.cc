#include "engine/hammer/lead_candidates.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/hammer/hand_made_frames.h"

namespace heed {
namespace {

using hand_made::Desk;
using hand_made::kRestZ;

const ModelKey kUp1{Primitive::kMoveUp, 1, -1};
const ModelKey kRight1{Primitive::kMoveRight, 1, -1};

struct Recogniser {
  HammerOptions options;
  ReferencePreference preference{options.place_distance_tie_m};
  BlockEpisodes episodes{options};
  ModelBank bank{options, preference};
  CandidateQueue candidates{options};

  // Feeds every frame of `desk` (block 1 relevant); `each` runs after
  // every frame block 1 was manipulated in.
  template <typename Each>
  void Run(const Desk& desk, Each each) {
    for (const WorldState& w : desk.frames()) {
      episodes.Update(w, hand_made::Relevance(w, {1}));
      if (!episodes.at(1).manipulated) continue;
      HammerFrame out;
      const ActorLead lead = bank.Update(1, episodes, &out);
      if (lead.leader && bank.Reported(*lead.leader) > 0)
        candidates.Follow(1, episodes.at(1), lead, bank, true);
      each(w);
    }
  }
};

// Eq. (3): a model becomes a candidate once per episode of lead, when it
// leads with conf_ratio > 1; the candidate follows its model while it leads.
TEST(CandidateQueue, AModelThatTakesTheLeadIsOneCandidateUntilAnotherLeads) {
  Recogniser r;
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  size_t most = 0;
  r.Run(desk, [&](const WorldState&) { most = std::max(most, r.candidates.queue().size()); });
  ASSERT_EQ(most, 1u);
  const LeadCandidate& lift = r.candidates.queue().front();
  EXPECT_EQ(lift.key, kUp1);
  EXPECT_EQ(lift.slot, ActionSlot::Led(1));
  EXPECT_EQ(lift.episode, 1);
  EXPECT_EQ(lift.begin_frame, r.bank.at(kUp1).rise_frame);
  EXPECT_GT(lift.lead_frame, lift.begin_frame);
  EXPECT_DOUBLE_EQ(lift.ratio, 2.0);
  EXPECT_EQ(lift.peak, r.bank.at(kUp1).confidence.running());
  EXPECT_FALSE(r.bank.at(kUp1).armed);
  // The first lift of a manipulation counts from the table: 10 cm.
  EXPECT_NEAR(lift.max_along_m, 0.10, 0.005);
  EXPECT_EQ(r.candidates.Open(1), &r.candidates.queue().front());
  EXPECT_FALSE(lift.finished);

  Desk carry({{1, {0, 0, kRestZ}}});
  carry.Still(15);
  carry.Move(1, {0, 0, 0.10}, 30);
  carry.Move(1, {0.20, 0, 0}, 30);
  Recogniser again;
  again.Run(carry, [](const WorldState&) {});
  ASSERT_EQ(again.candidates.queue().size(), 2u);
  EXPECT_TRUE(again.candidates.queue().front().finished);
  const LeadCandidate& right = again.candidates.queue().back();
  EXPECT_EQ(right.key, kRight1);
  EXPECT_EQ(right.slot, ActionSlot::Led(2));
  EXPECT_NEAR(right.max_along_m, 0.20, 0.03);
  EXPECT_EQ(again.candidates.Open(1), &again.candidates.queue().back());
  EXPECT_TRUE(again.candidates.HasWaiting(1, 1));
}

TEST(CandidateQueue, AShakeOrABumpDropsTheEpisodesCandidates) {
  Recogniser r;
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  desk.Move(1, {0.20, 0, 0}, 30);
  r.Run(desk, [](const WorldState&) {});
  ASSERT_EQ(r.candidates.queue().size(), 2u);
  r.candidates.DropEpisode(1, 2);  // another episode: nothing
  EXPECT_TRUE(r.candidates.HasWaiting(1, 1));
  r.candidates.DropEpisode(1, 1);
  EXPECT_FALSE(r.candidates.HasWaiting(1, 1));
  EXPECT_EQ(r.candidates.Open(1), nullptr);
  for (const LeadCandidate& c : r.candidates.queue()) {
    EXPECT_TRUE(c.dropped);
    EXPECT_TRUE(c.finished);
  }
}

// Block 1 carried to 4 mm right of the spot beside block 4 and lowered
// onto the table: its place candidate keeps how near the spot it came to
// rest (PlaceAlternative::set_down_m, what the set-down credit reads).
// Held still 1.8 cm above the spot (inside the place model's band), it
// never came to rest on the table there: nothing is kept.
double SetDownDistance(double end_height_m) {
  const ModelKey right_of_4{Primitive::kPlaceRightOf, 1, 4};
  Recogniser r;
  Desk desk({{1, {0, 0, kRestZ}}, {4, {-0.2, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  desk.Move(1, {-0.126, 0, 0}, 45);
  desk.Move(1, {0, 0, end_height_m - 0.10}, 30);
  desk.Still(40);
  r.Run(desk, [](const WorldState&) {});
  for (const LeadCandidate& c : r.candidates.queue()) {
    const auto it = c.alternatives.find(right_of_4);
    if (it != c.alternatives.end()) return it->second.set_down_m;
  }
  ADD_FAILURE() << "no place candidate beside block 4";
  return -1;
}

TEST(CandidateQueue, APlaceKeepsHowNearItsSpotTheBlockCameToRestOnTheTable) {
  EXPECT_NEAR(SetDownDistance(0), 0.004, 0.001);
  EXPECT_TRUE(std::isinf(SetDownDistance(0.018)));
}

TEST(CandidateQueue, FinishClosesTheOpenCandidate) {
  Recogniser r;
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  r.Run(desk, [](const WorldState&) {});
  ASSERT_NE(r.candidates.Open(1), nullptr);
  r.candidates.FinishAll();
  EXPECT_EQ(r.candidates.Open(1), nullptr);
  EXPECT_TRUE(r.candidates.queue().front().finished);
  EXPECT_FALSE(r.candidates.queue().front().dropped);
}

}  // namespace
}  // namespace heed
