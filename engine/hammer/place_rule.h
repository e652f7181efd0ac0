#pragma once

namespace heed {

// Which rule of the Fig. 5(d) tie-break put a place's reference before the
// next reading of the same set-down (RecognizedAction::place_choice). The
// place resolver (engine/hammer/place_resolver.h) writes it; the questions
// (engine/hammer/questions.h) read it to tell a tie settled for a reason
// from one settled by chance.
enum class PlaceRule {
  // No other reading of the set-down tied with it.
  kNone,
  // Its reference is registered and the other's is not (the paper's rule).
  kRegistered,
  // Its spot is nearer, by RecognizedAction::place_gap_m
  // (more than HammerOptions::place_distance_tie_m).
  kCloser,
  // Its reference is the more task-relevant (higher TRV, eq. 1).
  kTrv,
  // Nothing else told them apart: the lower block id.
  kId,
  // The other tied readings' references were never relevant.
  kRelevance,
  // No tied reference was relevant: the set-down itself credited this one
  // (the actor came to rest on the table at its spot,
  // HammerOptions::place_set_down_credit_m), and no other it credited.
  kSetDown,
};

// "registered", "closer", "trv", "id", "relevance", "set-down"; "" for kNone. The names
// `heed recognize --json` and the review journal write as "place_choice".
const char* PlaceRuleName(PlaceRule rule);

}  // namespace heed
