#pragma once

#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "engine/hammer/block_motion.h"
#include "engine/hammer/confidence.h"
#include "engine/hammer/forward_models.h"
#include "engine/hammer/primitive.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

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

// One action of the task demo representation (paper, section III-B.3).
struct RecognizedAction {
  std::string name;       // "moveUp", ..., "placeRightOf"
  std::vector<int> args;  // block ids: {b} for moves, {a, b} for places
  int begin_frame = 0;    // the model's confidence started rising
  int end_frame = 0;      // its last correct prediction
  int lead_frame = 0;     // it took the lead (eq. 3)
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
  // set-down whose reference was relevant too (the Fig. 5(d) tie-break):
  // "registered", "closer" (its spot nearer by place_gap_m), "trv" (the
  // more task-relevant reference), "id" (nothing else told them apart);
  // "relevance" when the other tied readings' references were not relevant;
  // empty when no other reading tied. What a question about the place
  // reads (engine/hammer/questions.h).
  std::string place_choice;
  double place_gap_m = 0;
  // "moveUp(1)", "placeRightOf(1,4)".
  std::string ToString() const;
};

// A block that slid without being lifted, briefly (HammerOptions::
// impulse_max_s): a bump, not a manipulation. Reported so the teacher can
// be asked whether it was meant.
struct ImpulseEvent {
  int block = -1;
  int begin_frame = 0;
  int end_frame = 0;  // the last frame it was moving
  double displacement_m = 0;  // how far it slid
  double duration_s = 0;      // how long it was moving
  // It had actions waiting (it would have made a move without the rule),
  // and which ("moveLeft(3)"), in lead order.
  bool had_actions = false;
  std::vector<std::string> dropped;
};

// What the recogniser says about one frame.
struct HammerFrame {
  int frame = 0;
  double t_s = 0;
  // Reported confidence (eq. 2, 0 under epsilon) of every model that
  // exists, by name ("placeRightOf(1,4)" -> 57).
  std::map<std::string, double> confidence;
  // Models updated this frame (their actor being manipulated, relevant at
  // this frame or not), and those of them whose prediction was correct.
  std::vector<std::string> updated;
  std::vector<std::string> correct;
  // Blocks being manipulated this frame.
  std::vector<int> manipulated;
  // The leader of eq. (3) with the highest reported confidence this frame
  // (empty when no updated model has a reported confidence), its
  // confidence and its conf_ratio.
  std::string leader;
  double leader_confidence = 0;
  double leader_conf_ratio = 0;
  // Actions added to actions() this frame (resolved pending actions are
  // inserted at their place in lead order, so they need not be the last
  // ones), and indices (at this frame) of earlier actions extended by a
  // continuation (a hesitation inside one move).
  std::vector<RecognizedAction> recorded;
  std::vector<int> extended;
  // Actions recognised but pending, after this frame, in lead order: their
  // blocks' relevance is not settled yet (docs/recognition.md). A pending
  // place shows its currently preferred reference. For display (greyed);
  // each ends up in `recorded` of a later frame or is dropped.
  std::vector<RecognizedAction> pending;
  // Candidates leading now (eq. 3) that are not accepted yet: waiting for
  // their block's manipulation episode to end or for shake_grace_s, and
  // passing, so far, the checks of Table I that can already be judged
  // (a move long enough, not settling, not the continuation of an earlier
  // move; a place rested at its spot, not a second place of one set-down).
  // A place shows its preferred tied reference. For display only (the live
  // view shows what is known as soon as it is known); no decision reads it.
  std::vector<RecognizedAction> leading;
  // Manipulated blocks whose models were not updated this frame because
  // they have not been relevant (gate_models).
  std::vector<int> gated;
  // Impulses (impulse_max_s) that ended this frame: their blocks' motions
  // recorded nothing.
  std::vector<ImpulseEvent> impulses;
};

// HAMMER inverse/forward models (paper, section III-B):
// moveUp/Down/Left/Right(b) for each block b and placeLeftOf/RightOf(a, b)
// for each ordered pair. Each frame, the models whose actor is being
// manipulated (moving, held in the air, or just set down; not shaking) are
// verified against the observed motion and updated by eq. (2); per actor,
// the model with the highest confidence that leads by eq. (3) becomes a
// candidate action, once per episode of lead. Relevance (TRV or
// registration) is judged over the action's episode: an action is recorded
// once its blocks have been relevant in it, and dropped if they never were
// (docs/recognition.md). Never reads simulator truth.
class Hammer {
 public:
  // Throws std::invalid_argument when the options fail Check().
  explicit Hammer(const HammerOptions& options = HammerOptions());
  ~Hammer();
  Hammer(const Hammer&) = delete;
  Hammer& operator=(const Hammer&) = delete;

  // Processes one frame. `relevance` is the relevance stage's output for
  // the same frame.
  // `relevant_ahead`: blocks known to be relevant at a later frame than
  // this one (the lagged recogniser's look-ahead; see gate_models).
  HammerFrame Update(const WorldState& world, const RelevanceFrame& relevance,
                     const std::set<int>& relevant_ahead = {});

  // Ends the stream: finishes every open lead episode, then records each
  // pending action whose blocks have been relevant and drops the others.
  // Returns the actions recorded by it.
  std::vector<RecognizedAction> Finish();

  // The task demo representation so far (recorded actions, not pending
  // ones), in the order the actions took the lead.
  const std::vector<RecognizedAction>& actions() const;
  // Every impulse (a bump's slide) so far, in order.
  const std::vector<ImpulseEvent>& impulses() const;

  const HammerOptions& options() const { return options_; }

 private:
  struct Impl;
  HammerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
