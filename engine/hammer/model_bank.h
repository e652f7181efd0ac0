#pragma once

#include <map>
#include <vector>

#include <Eigen/Core>

#include "engine/hammer/block_episodes.h"
#include "engine/hammer/confidence.h"
#include "engine/hammer/hammer_frame.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/primitive.h"
#include "engine/hammer/reference_preference.h"

namespace heed {

// One inverse model and its bookkeeping.
struct ModelState {
  ModelKey key;
  Confidence confidence;  // eq. (2)
  // Armed: may start a new episode of lead. Disarmed when it becomes a
  // candidate, armed again once its reported confidence is back at 0.
  bool armed = true;
  bool correct = false;  // last verdict of its forward model
  int last_update_frame = -1;
  // When the running value last rose from 0, and the actor's position then
  // (where the length of a move is counted from).
  int rise_frame = -1;
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  // Place models: the actor's distance to the spot beside the reference at
  // the last update (m).
  double spot_distance_m = 0;
  // ... and where that spot was (m).
  Eigen::Vector3d spot_m = Eigen::Vector3d::Zero();
};

// Eq. (3) over one actor's models in one frame.
struct ActorLead {
  // The models updated this frame, in the order they were made.
  std::vector<ModelState*> group;
  // Those compared by eq. (3) (group without the actions that have ended).
  std::vector<const ModelState*> compared;
  // The leader among the compared models (nullptr when none), and its
  // conf_ratio (0 without a leader).
  ModelState* leader = nullptr;
  double ratio = 0;
};

// The HAMMER inverse models (paper, section III-B): moveUp/Down/Left/
// Right(b) for every manipulated block b and placeLeftOf/RightOf(b, r) for
// every reference r that can be one now. Each frame, the models of a
// manipulated actor are verified against its motion by their forward
// models and updated by eq. (2); eq. (3) then finds the actor's leader.
class ModelBank {
 public:
  // `preference` breaks exact ties between place models (Fig. 5(d)).
  ModelBank(const HammerOptions& options, const ReferencePreference& preference)
      : options_(options), preference_(preference) {}

  // Eq. (2) for the models of `actor` (its track in `episodes`), then
  // eq. (3) within them. Lists the updated and correct models in `out`.
  // Place models are made only once the actor has departed (Fig. 5(c)),
  // with every other block that can be a reference now
  // (BlockEpisodes::ReferenceMotion).
  ActorLead Update(int actor, const BlockEpisodes& episodes, HammerFrame* out);

  // Eq. (2)'s reported value: 0 under epsilon.
  double Reported(const ModelState& model) const { return model.confidence.Reported(options_.epsilon); }

  // Leader order within an actor's group: higher reported confidence; on
  // an exact tie moves before places, places by the Fig. 5(d) preference.
  bool Leads(const ModelState& a, const ModelState& b) const;

  // The model of `key`; throws std::out_of_range when it was never made.
  ModelState& at(const ModelKey& key) { return models_.at(key); }
  const std::map<ModelKey, ModelState>& models() const { return models_; }

  // HammerFrame::confidence: the reported confidence of every model.
  void Report(HammerFrame* out) const;

 private:
  const HammerOptions& options_;
  const ReferencePreference& preference_;
  std::map<ModelKey, ModelState> models_;
};

}  // namespace heed
