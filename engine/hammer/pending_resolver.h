#pragma once

#include "engine/hammer/action_filter.h"
#include "engine/hammer/action_script.h"
#include "engine/hammer/block_episodes.h"
#include "engine/hammer/hammer_frame.h"
#include "engine/hammer/hammer_options.h"
#include "engine/hammer/place_resolver.h"

namespace heed {

// Relevance over an action's episode (docs/recognition.md): an accepted
// action is pending until its blocks' relevance is settled. A move is
// recorded once its block has been relevant in the manipulation episode it
// belongs to (up to relevance_grace_s after it ended), and dropped once that
// episode ended relevance_grace_s ago without it; a place also needs its
// reference, settled by the PlaceResolver: relevant by the place's
// deadline, or else credited by the set-down beside it.
class PendingResolver {
 public:
  PendingResolver(const HammerOptions& options, const PlaceResolver& places)
      : options_(options), places_(places) {}

  // Records (into `script`, listed in out->recorded) or drops the pending
  // actions of `filter` whose relevance is settled at `t_s` (all of them
  // with `force`, at the end of the stream); forgets the settled ones no
  // rule reaches any more; lists those still pending in out->pending.
  void Resolve(bool force, double t_s, const BlockEpisodes& episodes, ActionFilter* filter,
               ActionScript* script, HammerFrame* out) const;

 private:
  const HammerOptions& options_;
  const PlaceResolver& places_;
};

}  // namespace heed
