#pragma once

#include <deque>
#include <limits>
#include <map>
#include <string>

#include <Eigen/Core>

#include "engine/hammer/action_slot.h"
#include "engine/hammer/block_episodes.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/model_bank.h"
#include "engine/hammer/primitive.h"

namespace heed {

// A place model that tied with a place candidate (Fig. 5(d)): one of the
// references the set-down may have meant.
struct PlaceAlternative {
  ModelKey key;
  double spot_distance_m = 0;  // at the last frame it tied
  double peak = 0;             // eq. (2), running value
  // The smallest horizontal distance from the actor's centre to this
  // reference's spot at a frame the model was correct and the actor was
  // still on the table (HammerOptions::place_set_down_credit_m); +inf
  // while it never was (m).
  double set_down_m = std::numeric_limits<double>::infinity();
};

// A model that took the lead (eq. 3), followed until its episode of lead
// is finished.
struct LeadCandidate {
  ActionSlot slot = ActionSlot::Led(0);  // lead order
  ModelKey key;
  int episode = 0;  // the actor's manipulation episode
  int lead_frame = 0;
  double lead_t_s = 0;
  int begin_frame = 0;  // its model's confidence rose from 0
  int end_frame = 0;    // its model's last correct prediction
  double peak = 0;      // eq. (2), running value
  double ratio = 0;     // eq. (3), the highest while leading
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  double rise_height_m = 0;  // the block's height above the table there
  double max_along_m = 0;    // moves: furthest travel along the direction
  int rest_frames = 0;       // places: still frames at the spot
  Eigen::Vector3d rest_position_m = Eigen::Vector3d::Zero();
  // Places: the tied references, the candidate's own included.
  std::map<ModelKey, PlaceAlternative> alternatives;
  // The reported confidence (eq. 2) of every model of the actor compared
  // with it (eq. 3), at the frame its own reported confidence was highest
  // while it was the candidate: what the runner-up and margin are read
  // from. Its own value is `peak_reported`.
  std::map<std::string, double> peak_readings;
  double peak_reported = 0;
  bool finished = false;
  bool dropped = false;
};

// The episodes of lead (eq. 3, "record once per episode of lead"): a
// model that leads its actor's models with conf_ratio > 1 and is armed
// becomes a candidate action; it stays its actor's open candidate until
// another model takes the lead, its reported confidence falls to 0 or its
// actor's episode ends. Candidates wait, in the order they took the lead,
// for the Table I filter (engine/hammer/action_filter.h).
class CandidateQueue {
 public:
  explicit CandidateQueue(const HammerOptions& options) : options_(options) {}

  // Follows this frame's eq. (3) result for `actor` (`lead`, with a leader
  // whose reported confidence is > 0): opens a candidate for a new episode
  // of lead, and brings the open one up to date (frames, peak, runner-up
  // readings, rest at a place's spot, tied references, travel of a move).
  // `first_of_episode`: the actor has no accepted action in its current
  // episode yet, so a lift counts from the table.
  void Follow(int actor, const BlockTrack& track, const ActorLead& lead, ModelBank& bank,
              bool first_of_episode);

  // The actor's open candidate, or nullptr.
  LeadCandidate* Open(int actor);
  // Finishes the actor's open candidate, if any.
  void Finish(int actor);
  // Finishes every open candidate (the end of the stream).
  void FinishAll();
  // A shake or a bump: the actor's candidates of that episode are dropped.
  void DropEpisode(int actor, int episode);
  // True when a candidate of the actor's episode is waiting (not dropped).
  bool HasWaiting(int actor, int episode) const;

  // The candidates in lead order (the Table I filter takes them from the
  // front).
  std::deque<LeadCandidate>& queue() { return queue_; }
  const std::deque<LeadCandidate>& queue() const { return queue_; }

 private:
  const HammerOptions& options_;
  ActionSlotCounter slots_;
  std::deque<LeadCandidate> queue_;
  std::map<int, ActionSlot> open_;  // by actor
};

}  // namespace heed
