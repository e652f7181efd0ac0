#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/hammer/place_rule.h"

namespace heed {

// One action of the task demo representation (paper, section III-B.3).
struct RecognizedAction {
  std::string name;            // "moveUp", ..., "placeRightOf"
  std::vector<int> args;       // block ids: {b} for moves, {a, b} for places
  int begin_frame = 0;         // the model's confidence started rising
  int end_frame = 0;           // its last correct prediction
  int lead_frame = 0;          // it took the lead (eq. 3)
  double peak_confidence = 0;  // eq. (2), running value
  double conf_ratio = 0;       // eq. (3), highest while leading
  // What a teacher can judge the reading by: when the action was recorded,
  // the best other model compared with it (the same actor's other models,
  // by reported confidence at its lead frame; empty when none had a
  // reported confidence) and how far ahead this model was there
  // (confidence minus the runner-up's; the whole confidence when there is
  // no runner-up). 0 for implied actions.
  std::string runner_up;
  double margin = 0;
  // Not led by its model but implied by the motion around it (a carry in
  // the air implies the lift before it, and a place after it the lowering);
  // confidence and ratio are 0.
  bool implied = false;
  // Places: what chose this reference over the next reading of the same
  // set-down whose reference was relevant too (the Fig. 5(d) tie-break,
  // engine/hammer/place_rule.h); kNone when no other reading tied. What a
  // question about the place reads (engine/hammer/questions.h).
  PlaceRule place_choice = PlaceRule::kNone;
  double place_gap_m = 0;
  // "moveUp(1)", "placeRightOf(1,4)".
  std::string ToString() const;
};

// The runner-up reading of an action: the best other model among those
// compared with its model at its peak (`readings`: reported confidence by
// model name, eq. 3's group), and how far ahead the action's model was
// (its reported confidence minus the runner-up's; negative when a place
// tie-break, Fig. 5(d), chose a reference whose model read lower). With no
// other reading the margin is the whole confidence.
void SetRunnerUp(const std::map<std::string, double>& readings, RecognizedAction* action);

}  // namespace heed
