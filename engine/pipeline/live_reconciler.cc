#include "engine/pipeline/live_reconciler.h"

#include <algorithm>
#include <iterator>

#include "engine/core/options_check.h"

namespace heed {

bool LiveReconcilerOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (confirm_window_frames < 0) {
    *error = "LiveReconcilerOptions.confirm_window_frames must be >= 0";
    return false;
  }
  if (match_slack_frames < 0) {
    *error = "LiveReconcilerOptions.match_slack_frames must be >= 0";
    return false;
  }
  return true;
}

bool SameLiveAction(const RecognizedAction& a, const RecognizedAction& b, int slack_frames) {
  if (a.name != b.name || a.args != b.args) return false;
  return a.begin_frame - slack_frames <= b.end_frame + slack_frames &&
         b.begin_frame - slack_frames <= a.end_frame + slack_frames;
}

LiveReconciler::LiveReconciler(const LiveReconcilerOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "LiveReconciler");
}

namespace {

// Task order: by lead frame; each input keeps its own order at equal lead
// frames (an implied lowering stays just before its place).
std::vector<LiveAction> MergeByLead(const std::vector<LiveAction>& a, const std::vector<LiveAction>& b) {
  std::vector<LiveAction> out;
  out.reserve(a.size() + b.size());
  std::merge(
      a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out),
      [](const LiveAction& x, const LiveAction& y) { return x.action.lead_frame < y.action.lead_frame; });
  return out;
}

}  // namespace

LiveRecognitionFrame LiveReconciler::Update(const HammerFrame& live,
                                            const std::vector<RecognizedAction>& live_actions,
                                            int lagged_frame,
                                            const std::vector<RecognizedAction>& confirmed) {
  LiveRecognitionFrame out;
  out.frame = live.frame;
  out.confidence = live.confidence;

  // The zero-lag recogniser's actions: recorded ones, then pending ones.
  std::vector<LiveAction> provisional;
  for (const RecognizedAction& a : live_actions) {
    first_seen_.emplace(std::make_pair(a.ToString(), a.lead_frame), live.frame);
    provisional.push_back({a, LiveActionStatus::kProvisional, false});
  }
  const size_t recorded_count = provisional.size();
  for (const RecognizedAction& a : live.pending)
    provisional.push_back({a, LiveActionStatus::kProvisional, true});
  for (const RecognizedAction& a : live.leading)
    provisional.push_back({a, LiveActionStatus::kProvisional, true});

  // Each confirmed action hides the first provisional one it matches, in
  // task order (one to one).
  std::vector<bool> matched(provisional.size(), false);
  std::vector<LiveAction> decided;
  for (const RecognizedAction& c : confirmed) {
    decided.push_back({c, LiveActionStatus::kConfirmed, false});
    for (size_t i = 0; i < provisional.size(); ++i) {
      if (!matched[i] && SameLiveAction(c, provisional[i].action, options_.match_slack_frames)) {
        matched[i] = true;
        break;
      }
    }
  }

  std::vector<LiveAction> recorded_open, pending_open;
  for (size_t i = 0; i < provisional.size(); ++i) {
    if (matched[i]) continue;
    if (i < recorded_count) {
      const RecognizedAction& a = provisional[i].action;
      const auto key = std::make_pair(a.ToString(), a.lead_frame);
      if (lagged_frame >= first_seen_.at(key) + options_.confirm_window_frames) {
        // The lagged recogniser has gone past it without recording it.
        if (!counted_revised_[key]) {
          counted_revised_[key] = true;
          revised_.push_back(a);
        }
        continue;
      }
      recorded_open.push_back(provisional[i]);
    } else {
      pending_open.push_back(provisional[i]);
    }
  }
  // Pending actions and leading candidates are each in lead order.
  std::stable_sort(pending_open.begin(), pending_open.end(), [](const LiveAction& x, const LiveAction& y) {
    return x.action.lead_frame < y.action.lead_frame;
  });
  out.actions = MergeByLead(decided, MergeByLead(recorded_open, pending_open));
  return out;
}

}  // namespace heed
