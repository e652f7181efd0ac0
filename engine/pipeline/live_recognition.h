#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/hammer/hammer.h"

namespace heed {

// Whether the lagged recogniser (the stale-gap bridge's window behind
// perception) has decided an action yet.
enum class LiveActionStatus {
  // Seen by the zero-lag HAMMER only: what is known now; the lagged
  // recogniser may still confirm it or drop it (revised).
  kProvisional,
  // Recorded by the lagged recogniser: part of the final task.
  kConfirmed,
};

// One action as a teacher sees it while the demonstration goes on.
struct LiveAction {
  RecognizedAction action;
  LiveActionStatus status = LiveActionStatus::kProvisional;
  // Not settled even by the zero-lag HAMMER: its blocks' relevance is not
  // settled yet (HammerFrame::pending), or its model is still leading and
  // the action not accepted yet (HammerFrame::leading). Shown greyed. Only
  // provisional actions are pending.
  bool pending = false;
};

// What recognition knows at the newest perception frame.
struct LiveRecognitionFrame {
  int frame = -1;  // the newest perception frame
  // Every model's reported eq. (2) confidence at `frame` (zero-lag HAMMER),
  // no lag: the live Fig. 5 series.
  std::map<std::string, double> confidence;
  // Everything known so far, in task order (lead frame): the confirmed
  // actions and the provisional ones not yet confirmed or dropped.
  std::vector<LiveAction> actions;
};

}  // namespace heed
