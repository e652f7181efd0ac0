#include "engine/hammer/model_bank.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/hammer/hand_made_frames.h"

namespace heed {
namespace {

using hand_made::Desk;
using hand_made::kRestZ;

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Feeds `desk` frame by frame through the episodes and, for block 1 while
// it is manipulated, the bank; `each` sees every frame's result.
template <typename Each>
void Drive(const Desk& desk, BlockEpisodes& episodes, ModelBank& bank, Each each) {
  for (const WorldState& w : desk.frames()) {
    episodes.Update(w, hand_made::Relevance(w, {1}));
    if (!episodes.at(1).manipulated) continue;
    HammerFrame out;
    const ActorLead lead = bank.Update(1, episodes, &out);
    each(w, lead, out);
  }
}

const ModelKey kUp1{Primitive::kMoveUp, 1, -1};
const ModelKey kRight1{Primitive::kMoveRight, 1, -1};

// Eq. (2): each correct prediction adds 1 + N_r, so n of them in a row
// from 0 give n (n + 1) / 2; eq. (3) with the lift's model the only one
// with a reading among the four: conf_ratio = c / (2 c / 4) = 2.
TEST(ModelBank, ALiftRaisesMoveUpByEquationTwoAndLeadsByEquationThree) {
  HammerOptions options;
  ReferencePreference preference(options.place_distance_tie_m);
  BlockEpisodes episodes(options);
  ModelBank bank(options, preference);
  Desk desk({{1, {0, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  int correct = 0;
  ActorLead last;
  Drive(desk, episodes, bank, [&](const WorldState&, const ActorLead& lead, const HammerFrame& out) {
    EXPECT_EQ(out.updated.size(), 4u);  // moves only: no other block to be placed beside
    if (Contains(out.correct, "moveUp(1)")) ++correct;
    EXPECT_FALSE(Contains(out.correct, "moveRight(1)"));
    last = lead;
  });
  ASSERT_GE(correct, 10);
  const ModelState& up = bank.at(kUp1);
  EXPECT_EQ(up.confidence.running(), correct * (correct + 1) / 2.0);
  EXPECT_EQ(bank.at(kRight1).confidence.running(), 0);
  ASSERT_NE(last.leader, nullptr);
  EXPECT_EQ(last.leader->key, kUp1);
  EXPECT_DOUBLE_EQ(last.ratio, 2.0);
  EXPECT_EQ(last.compared.size(), 4u);
  HammerFrame report;
  bank.Report(&report);
  EXPECT_EQ(report.confidence.at("moveUp(1)"), up.confidence.running());
  EXPECT_EQ(report.confidence.at("moveLeft(1)"), 0);
}

// Fig. 5(c): place models are made only once the block has travelled
// place_min_travel_m from where it started.
TEST(ModelBank, PlaceModelsStartOnceTheBlockHasDeparted) {
  HammerOptions options;
  ReferencePreference preference(options.place_distance_tie_m);
  BlockEpisodes episodes(options);
  ModelBank bank(options, preference);
  Desk desk({{1, {0, 0, kRestZ}}, {2, {0.3, 0, kRestZ}}});
  desk.Still(15);
  desk.Move(1, {0, 0, 0.10}, 30);
  Drive(desk, episodes, bank, [&](const WorldState&, const ActorLead& lead, const HammerFrame& out) {
    const bool departed = episodes.at(1).departed;
    EXPECT_EQ(lead.group.size(), departed ? 6u : 4u);
    EXPECT_EQ(Contains(out.updated, "placeLeftOf(1,2)"), departed);
    EXPECT_EQ(Contains(out.updated, "placeRightOf(1,2)"), departed);
  });
  EXPECT_TRUE(episodes.at(1).departed);
}

// A model that already led and whose prediction has just failed is the
// action that has ended: it leaves eq. (3)'s comparison (docs/
// recognition.md), so the carry after a long lift leads at once.
TEST(ModelBank, AnEndedActionLeavesTheComparison) {
  int first_right_lead[2] = {-1, -1};  // disarmed, armed
  for (bool disarmed : {true, false}) {
    HammerOptions options;
    ReferencePreference preference(options.place_distance_tie_m);
    BlockEpisodes episodes(options);
    ModelBank bank(options, preference);
    Desk desk({{1, {0, 0, kRestZ}}});
    desk.Still(15);
    desk.Move(1, {0, 0, 0.10}, 30);
    desk.Move(1, {0.20, 0, 0}, 30);
    int left_out = 0;
    int& first = first_right_lead[disarmed ? 0 : 1];
    Drive(desk, episodes, bank, [&](const WorldState& w, const ActorLead& lead, const HammerFrame&) {
      // Becoming a candidate disarms a model (CandidateQueue::Follow).
      if (w.frame == 44 && disarmed) bank.at(kUp1).armed = false;
      if (w.frame <= 44) return;
      const ModelState& up = bank.at(kUp1);
      const bool compared = std::find(lead.compared.begin(), lead.compared.end(), &up) != lead.compared.end();
      if (!up.correct && up.confidence.running() > 0 && !compared) ++left_out;
      if (first < 0 && lead.leader && lead.leader->key == kRight1) first = w.frame;
    });
    EXPECT_EQ(left_out > 0, disarmed);
    EXPECT_GT(first, 44);
  }
  EXPECT_LT(first_right_lead[0], first_right_lead[1]);
}

// Exact ties: moves before places, places by the Fig. 5(d) preference.
TEST(ModelBank, ExactTiesGoToMovesThenToThePreferredReference) {
  HammerOptions options;
  ReferencePreference preference(options.place_distance_tie_m);
  preference.Observe({4}, {{3, 80}, {4, 15}});
  ModelBank bank(options, preference);
  auto model = [](ModelKey key, int correct) {
    ModelState m;
    m.key = key;
    for (int i = 0; i < correct; ++i) m.confidence.Update(true);
    return m;
  };
  const ModelState down = model({Primitive::kMoveDown, 1, -1}, 5);
  const ModelState right_of_4 = model({Primitive::kPlaceRightOf, 1, 4}, 5);
  const ModelState left_of_3 = model({Primitive::kPlaceLeftOf, 1, 3}, 5);
  const ModelState stronger = model({Primitive::kPlaceLeftOf, 1, 3}, 6);
  EXPECT_TRUE(bank.Leads(down, right_of_4));
  EXPECT_FALSE(bank.Leads(right_of_4, down));
  EXPECT_TRUE(bank.Leads(right_of_4, left_of_3));  // 4 is registered
  EXPECT_FALSE(bank.Leads(left_of_3, right_of_4));
  EXPECT_TRUE(bank.Leads(stronger, down));
  // Under epsilon both read 0: a tie.
  const ModelState weak_down = model({Primitive::kMoveDown, 1, -1}, 2);
  const ModelState weak_place = model({Primitive::kPlaceLeftOf, 1, 3}, 3);
  EXPECT_TRUE(bank.Leads(weak_down, weak_place));
}

}  // namespace
}  // namespace heed
