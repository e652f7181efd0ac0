#pragma once

#include <map>

#include "engine/hammer/block_episodes.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/lead_candidates.h"
#include "engine/hammer/recognized_action.h"
#include "engine/hammer/reference_preference.h"

namespace heed {

// Which reference a pending place names, and when that is settled
// (docs/recognition.md, "Relevance over an episode"). A set-down between
// two blocks ties their place models (Fig. 5(d)); every tied reference is
// kept, and the place is settled once each has been relevant, or at its
// deadline, with the preferred one among those that have been.
class PlaceResolver {
 public:
  PlaceResolver(const HammerOptions& options, const ReferencePreference& preference)
      : options_(options), preference_(preference) {}

  // The preferred alternative among those whose reference has been
  // relevant since `from_frame` (or among all, with `any`); nullptr when
  // none qualifies.
  const PlaceAlternative* Best(const std::map<ModelKey, PlaceAlternative>& alternatives, int from_frame,
                               bool any, const BlockEpisodes& episodes) const;

  // The preferred alternative among those the set-down itself credits
  // (the actor came to rest on the table within place_set_down_credit_m of
  // its spot, PlaceAlternative::set_down_m): the reference of a set-down
  // none of whose tied references has been relevant. A block set down
  // aligned beside one nobody touched was placed beside it; its TRV, which
  // the arm's saliency never raises for a still block, is no evidence
  // either way. Nullptr when it credits none.
  const PlaceAlternative* BestSetDown(const std::map<ModelKey, PlaceAlternative>& alternatives) const;

  // RecognizedAction::place_choice and place_gap_m: which rule of the
  // tie-break put `best` before the next relevant alternative of the
  // set-down (kRelevance when the others tied but were never relevant;
  // kNone when no other tied). With `by_set_down` (best came from
  // BestSetDown), before the next alternative the set-down credits
  // (kSetDown when it credits no other).
  void SetChoice(const std::map<ModelKey, PlaceAlternative>& alternatives, int from_frame,
                 const PlaceAlternative& best, const BlockEpisodes& episodes, RecognizedAction* action,
                 bool by_set_down = false) const;

  // When the relevance of the references of `actor`'s place, set down at
  // `set_down_frame`, is settled: the end of the next manipulation of
  // another block starting after the set-down; kEpisodeOpen until then.
  // Only a manipulation of the task counts: one that travelled, not a
  // shake, not an impulse, of a block relevant in it. A knock of a block
  // nobody handled would otherwise settle the place before its reference,
  // grasped next, became relevant.
  double Deadline(int actor, int set_down_frame, const BlockEpisodes& episodes) const;

 private:
  // The set-down credits `alt`'s reference (see BestSetDown).
  bool Credited(const PlaceAlternative& alt) const;

  const HammerOptions& options_;
  const ReferencePreference& preference_;
};

}  // namespace heed
