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
#include "engine/hammer/hammer_frame.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/primitive.h"
#include "engine/hammer/recognized_action.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {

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
//
// Hammer coordinates the units of engine/hammer, each frame in this order:
// BlockEpisodes (block tracks, manipulation episodes, the impulse rule),
// ModelBank (eq. 2 and eq. 3 per actor), CandidateQueue (episodes of lead),
// ActionFilter (the Table I checks and implied moves), PendingResolver with
// PlaceResolver (relevance over the episode, the Fig. 5(d) tie-break), into
// an ActionScript.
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
