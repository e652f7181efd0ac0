#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/hammer/hammer.h"
#include "engine/pipeline/live_recognition.h"

namespace heed {

struct LiveReconcilerOptions {
  // A provisional action (recorded by the zero-lag HAMMER at perception
  // frame F) that the lagged recogniser has not confirmed once its own
  // frame has reached F + this is dropped from the live list (revised):
  // the lagged recogniser judged the same frames (bridged) and decided
  // otherwise. Both recognisers record an action at about the same frame
  // of the demonstration when the bridge changed nothing; the window
  // covers the bridge shifting a set-down or a lift by a few frames and
  // the relevance and shake graces (default 90 frames, 3 s at 30 fps).
  int confirm_window_frames = 90;
  // A confirmed action matches a provisional one with the same primitive
  // and blocks whose frames [begin, end] overlap its own widened by this
  // many frames on each side (the bridge moves begin and end a little)
  // (default 15).
  int match_slack_frames = 15;
  bool Check(std::string* error) const;
};

// Merges what a zero-lag HAMMER knows now (provisional) with what the
// lagged recogniser has decided (confirmed) into the list a teacher sees at
// the newest frame (issue 10, "Live, not 10 s late"). It never changes the
// lagged recogniser's decisions: the confirmed actions are listed as they
// are; a provisional action is hidden once a confirmed one matches it, and
// dropped when the lagged recogniser passed it without confirming it.
class LiveReconciler {
 public:
  explicit LiveReconciler(const LiveReconcilerOptions& options = {});

  // One perception frame. `live` is the zero-lag HAMMER's frame (its
  // confidences, its pending actions and leading candidates) and `live_actions` its recorded
  // actions so far; `lagged_frame` is the frame the lagged recogniser has
  // reached (HammerFrame::frame, -1 while its window fills) and
  // `confirmed` its recorded actions so far.
  LiveRecognitionFrame Update(const HammerFrame& live, const std::vector<RecognizedAction>& live_actions,
                              int lagged_frame, const std::vector<RecognizedAction>& confirmed);

  // Provisional actions dropped so far because the lagged recogniser did
  // not confirm them (for benchmarks and logs).
  const std::vector<RecognizedAction>& revised() const { return revised_; }

 private:
  LiveReconcilerOptions options_;
  // Perception frame at which each provisional action was first seen
  // recorded, by (script text, lead frame).
  std::map<std::pair<std::string, int>, int> first_seen_;
  std::map<std::pair<std::string, int>, bool> counted_revised_;
  std::vector<RecognizedAction> revised_;
};

// True when `a` and `b` name the same action (primitive and blocks) and
// their frames overlap, each widened by `slack_frames`.
bool SameLiveAction(const RecognizedAction& a, const RecognizedAction& b, int slack_frames);

}  // namespace heed
