#pragma once

#include <string>

#include "engine/hammer/block_motion.h"
#include "engine/hammer/forward_models.h"

namespace heed {

// Options of the HAMMER recogniser (paper, section III-B). The paper's
// constants are the defaults of epsilon (eq. 2) and lead_factor (eq. 3);
// the rest are Heed's readings, documented in docs/recognition.md.
struct HammerOptions {
  MotionOptions motion;
  ForwardModelOptions forward;
  // Eq. (2): a confidence under this reads as 0 (default 10).
  double epsilon = 10.0;
  // Eq. (3): conf_ratio = conf_max / (lead_factor * mu); an action is
  // recorded when its model leads with conf_ratio > 1 (default 2).
  double lead_factor = 2.0;
  // Ablation: treat every tracked block as relevant, ignoring the TRV and
  // registrations in RelevanceFrame (shakes are still not actions)
  // (default false).
  bool ignore_relevance = false;
  // A block that has stayed within rest_radius_m of one position (or the
  // motion noise margin, when larger), not in the air, this long is no
  // longer being manipulated: its manipulation episode ends (s, default
  // 0.8). It must be long enough for a place model to take over from the
  // moveDown after a set-down.
  double rest_s = 0.8;
  // A slide stopped mid-way and resumed: a block pushed along the table
  // (never in the air) that a hesitant teacher stops for up to 0.8 s
  // comes to rest long enough (rest_s, with the slowing before the stop)
  // to end its episode, and the slide then goes on in a new one. When the
  // same move of the same block goes on in an episode that starts less
  // than this after the last one ended, neither in the air and no place
  // between, it is the same move, extended (Table I's hesitation). Letting
  // go and taking hold again withdraws the hand and reaches back, seconds
  // of rest. Measured on the novel set's tune traces: hesitant and slow
  // slides restarted 0.1-0.6 s after their episode ended (s, default 1.0;
  // 0 turns the rule off).
  double slide_resume_gap_s = 1.0;
  // Radius of "staying at one position" for rest_s (m, default 0.01).
  double rest_radius_m = 0.01;
  // A block whose centre is more than this above its resting height on the
  // table (half its size) is in the air, hence held (m, default 0.01).
  double elevated_margin_m = 0.01;
  // Place models of a block are updated only once it has travelled this far
  // from where it started (or last came to rest beside a block): a place
  // action belongs to where a block comes to rest, not where it starts
  // (Fig. 5(c)) (m, default 0.04).
  double place_min_travel_m = 0.04;
  // A move action is recorded only when the block went at least this far
  // along the move's direction while its model was rising and leading;
  // shorter motions (nudges, aligning, settling after an overshoot) are
  // adjustments (Table I) (m, default 0.02).
  double min_move_m = 0.02;
  // A move straight back the way the block's previous move along that line
  // in the same manipulation went (moves at right angles in between, such
  // as a lowering begun, do not count), shorter than this fraction of that
  // move, is settling after an overshoot (or a bob at the top of a lift):
  // an adjustment, not an action (Table I) (default 0.35).
  double settle_fraction = 0.35;
  // A place action needs the block to have been still, at the spot, on at
  // least this many frames (default 3).
  int place_min_rest_frames = 3;
  // Place models of the same block whose confidence is at least this
  // fraction of the leading place model's, and that are also correct, tie
  // with it; the tie goes to the preferred reference: registered first,
  // then the closer spot, then the higher TRV (Fig. 5(d)) (default 0.5).
  double place_tie_fraction = 0.5;
  // Spot distances closer than this are equal for the tie-break
  // (m, default 0.005).
  double place_distance_tie_m = 0.005;
  // A place's reference is credited by the set-down itself when the actor
  // came to rest on the table (not moving, centre within elevated_margin_m
  // of its resting height) with its centre this close to the spot beside
  // it (the spot is at the reference's y, place_gap_m from its face):
  // placed there, the block was aligned with the reference, which is the
  // physical evidence of a place whether or not the reference was ever
  // moved (the spec's rule: a block set down beside another gets a place).
  // The credit is used only when none of the set-down's tied references
  // was relevant by the place's deadline; it does not make the reference
  // relevant for anything else. A carry to a free spot ends at least two
  // block widths from every block, far outside it; on the novel
  // development traces the intended places came to rest 1-7 mm from their
  // spot (the format's gap is 1.5-2.5 cm, the model's 2 cm) (m, default
  // 0.015; 0 turns the credit off).
  double place_set_down_credit_m = 0.015;
  // A recognised action waits this long after its model took the lead
  // before it is recorded (unless its block's episode has ended), so a
  // shake that the relevance stage recognises a little late still cancels
  // the motions that began it: the lift before a registration shake leads
  // 1-2 s before the shake is recognised (s, default 2.0).
  double shake_grace_s = 2.0;
  // Relevance is judged over an action's episode, not frame by frame
  // (docs/recognition.md): a recognised action whose block has not been
  // relevant yet is pending, and is dropped once the block's manipulation
  // episode has ended this long ago without it ever being relevant in it;
  // the same grace follows the end of the manipulation that settles a
  // place's reference. It covers the relevance stage's lag (eq. 1's TRV
  // rises over a few hundred ms) (s, default 1.0).
  double relevance_grace_s = 1.0;
  // Paper, section III-B: models exist only for relevant blocks. When true,
  // a manipulated block's inverse/forward models are made and updated only
  // while the block is relevant (TRV over threshold or registered) at some
  // frame of its current manipulation episode so far, or at a later frame
  // the caller already knows of (Update's `relevant_ahead`: the lagged
  // recogniser decides a frame lag_frames after perception saw it, so the
  // relevance of those frames is known at the time of the decision). A
  // block that becomes relevant has its models start then. False updates
  // every manipulated block's models (the live view's zero-lag HAMMER,
  // which knows no later frame; its actions are provisional)
  // (default true).
  bool gate_models = true;
  // A manipulation episode in which the block never left the table (its
  // centre never elevated_margin_m above resting height) and that was
  // moving for less than this is an impulse, not a manipulation: the empty
  // hand brushed the block (a bump) and it slid. Like a shake, it records
  // no action; the block is tracked where it came to rest. A deliberate
  // move of the tasks lifts the block, and a drag along the table lasts
  // longer (s, default 0.7; 0 turns the rule off).
  double impulse_max_s = 0.7;
  // ... and that took the block no farther along the table than this: the
  // format's bump slides a block at most 6 cm, while a grasped block slid
  // along the table (the format's `slide`, 10-13 cm at 0.15-0.45 m/s)
  // moves for about as long as a knock but farther. The 2 cm over the
  // bump's longest are the tracker's error on a block seen by one camera
  // (m, default 0.08, as RelevanceOptions::knock_reach_m).
  double impulse_max_travel_m = 0.08;
  // The impulse rule covers only blocks the demonstrator has handled (lifted
  // or shaken) in an earlier episode. Their TRV is high from that handling,
  // so relevance cannot tell a knock from a deliberate nudge; a block never
  // handled is left to the paper's means (its TRV stays under the threshold
  // through a brief slide, RelevanceOptions::persist_s, and gate_models
  // gives it no models). With TRV ablated such a slide is recorded as a
  // move, which is what `heed eval --ablate trv` measures. False applies the
  // rule to every block (default true).
  bool impulse_handled_only = true;

  bool Check(std::string* error) const;
};

}  // namespace heed
