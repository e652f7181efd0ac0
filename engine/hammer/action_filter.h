#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/hammer/action_script.h"
#include "engine/hammer/action_slot.h"
#include "engine/hammer/block_episodes.h"
#include "engine/hammer/hammer_frame.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/lead_candidates.h"
#include "engine/hammer/primitive.h"
#include "engine/hammer/reference_preference.h"

namespace heed {

// A recognised action that passed the Table I filter: pending until its
// blocks' relevance is settled (engine/hammer/pending_resolver.h), then
// recorded (in the ActionScript) or dropped.
struct AcceptedAction {
  ActionSlot slot = ActionSlot::Led(0);  // lead order
  RecognizedAction action;
  int actor = -1;
  int episode = 0;
  bool place = false;
  std::map<ModelKey, PlaceAlternative> alternatives;  // places
  std::map<std::string, double> peak_readings;        // the candidate's
  int set_down_frame = 0;                             // places: the frame the place took the lead
  Primitive primitive = Primitive::kMoveUp;
  double travel_m = 0;  // moves: how far the block went along the move
  double height_m = 0;  // moves: the block's height above the table at its start
  bool recorded = false;
  bool dropped = false;
};

// The checks of Table I (the paper's failure cases) on finished candidates,
// in the order they took the lead (docs/recognition.md, "Task generation"):
// a move shorter than min_move_m is an adjustment; a move straight back a
// short way is settling; the same move resumed after a hesitation extends
// the earlier one; a place needs rest at its spot, and a set-down makes one
// place. A carry in the air implies the lift before it, and the lowering
// before a place or at the end of its manipulation.
class ActionFilter {
 public:
  explicit ActionFilter(const HammerOptions& options, const ReferencePreference& preference)
      : options_(options), preference_(preference) {}

  // Accepts (or drops) finished candidates from the front of `candidates`,
  // keeping the order in which they took the lead, once their block's
  // episode has ended or shake_grace_s has passed since they took the lead
  // (all of them with `force`, at the end of the stream). An extended
  // action that is recorded already is updated in `script`, its index
  // listed in out->extended.
  void Commit(bool force, double t_s, CandidateQueue* candidates, BlockEpisodes* episodes,
              ActionScript* script, HammerFrame* out);

  // A manipulation that ended with the block at rest on the table, whose
  // last move since its last place was a carry in the air, was lowered at
  // its end though no lowering was seen: the moveDown is implied. Waits
  // until the episode's candidates are all accepted.
  void ImplyEndLowering(int actor, int episode, const CandidateQueue& candidates,
                        const BlockEpisodes& episodes);

  // The actor started a new episode: the place it rests at no longer holds.
  void OnEpisodeStart(int actor);
  // A shake or a bump: the episode's pending actions are dropped.
  void DropEpisode(int actor, int episode);
  // The names of the episode's pending actions, by slot.
  void PendingNames(int actor, int episode, std::map<ActionSlot, std::string>* names) const;

  // The actor's last accepted action (the newest slot), or nullptr.
  const AcceptedAction* LastAccepted(int actor) const;

  // HammerFrame::leading: the waiting candidates that pass the checks that
  // can already be judged, as they stand (a place with its preferred tied
  // reference). Changes no state.
  void ShowLeading(const CandidateQueue& candidates, const BlockEpisodes& episodes, HammerFrame* out) const;

  // Accepted actions by slot, pending or settled.
  std::map<ActionSlot, AcceptedAction>& accepted() { return accepted_; }
  // Settled actions are kept for the hesitation and set-down rules until
  // their block has moved on; this forgets the ones no rule can reach.
  void ForgetSettled(const BlockEpisodes& episodes);

 private:
  struct ActorState {
    std::optional<ActionSlot> last;  // its last accepted action
    // The place accepted where it rests, and that rest position.
    std::optional<ActionSlot> place_lock;
    Eigen::Vector3d place_lock_position_m = Eigen::Vector3d::Zero();
  };

  // The Table I checks; a candidate that passes becomes a pending action
  // (or extends / joins an earlier one).
  void Accept(const LeadCandidate& c, BlockEpisodes* episodes, ActionScript* script, HammerFrame* out);
  // True when a place candidate rests within place_min_travel_m of the
  // place already accepted where its actor rests (one place per set-down).
  bool SameSetDown(const LeadCandidate& c) const;
  // The same move resumed after a hesitation, or nullptr.
  const AcceptedAction* MoveResumed(const LeadCandidate& c, const BlockEpisodes& episodes) const;
  // The same slide resumed in the next episode (slide_resume_gap_s), or
  // nullptr.
  const AcceptedAction* SlideResumed(const LeadCandidate& c, const BlockEpisodes& episodes) const;
  // Straight back a short way: settling, an adjustment.
  bool SettlesBack(const LeadCandidate& c) const;
  // The actor's moves in the episode since its last place, newest first
  // (not dropped ones).
  std::vector<const AcceptedAction*> MovesSinceSetDown(int actor, int episode) const;
  // The lift before a carry in the air, the lowering before a place after
  // one (at the slot before the candidate's).
  void AddImpliedLift(const LeadCandidate& c, const BlockEpisodes& episodes);
  void AddImpliedLowering(const LeadCandidate& c);
  // An implied move (no model led it: confidence 0) at `slot`.
  void AddImplied(ActionSlot slot, int actor, int episode, Primitive primitive, double travel_m,
                  int begin_frame, int end_frame, int lead_frame);
  const ActorState* Actor(int actor) const;

  const HammerOptions& options_;
  const ReferencePreference& preference_;
  std::map<ActionSlot, AcceptedAction> accepted_;
  std::map<int, ActorState> actors_;
};

}  // namespace heed
