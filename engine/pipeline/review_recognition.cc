#include "engine/pipeline/review_recognition.h"

#include <algorithm>
#include <set>

#include "engine/core/options_check.h"
#include "engine/pipeline/recorded_replay.h"

namespace heed {

namespace {

void SortUnique(std::vector<int>* ids) {
  std::sort(ids->begin(), ids->end());
  ids->erase(std::unique(ids->begin(), ids->end()), ids->end());
}

// Eq. (1) again over the recorded stimulus: TRV_t = max(0, TRV_{t-1} +
// alpha * I_m/S - gamma); a block perception did not list decays. The same
// operations in the same order as RelevanceTracker::Update, so the
// recording's alpha and gamma give its TRVs bit for bit.
void RecomputeTrv(std::vector<RecordedFrame>* frames, const RelevanceOptions& options) {
  std::map<int, double> trv;
  for (RecordedFrame& f : *frames) {
    RelevanceFrame& r = f.relevance;
    if (r.stimulus.empty() && !r.trv.empty()) {
      // Recorded before the stimulus was: keep what was recorded.
      trv = r.trv;
      continue;
    }
    for (const auto& [id, stimulus] : r.stimulus) {
      double& value = trv[id];
      value = std::max(0.0, value + options.alpha * stimulus - options.gamma);
    }
    for (auto& [id, value] : trv) {
      if (r.stimulus.count(id) == 0) value = std::max(0.0, value - options.gamma);
    }
    r.trv = trv;
  }
}

void OverrideRegistrations(std::vector<RecordedFrame>* frames, const RegistrationOverride& o) {
  const std::set<int> removed(o.removed.begin(), o.removed.end());
  std::vector<bool> announced(o.added.size(), false);
  for (RecordedFrame& f : *frames) {
    RelevanceFrame& r = f.relevance;
    r.registered.erase(std::remove_if(r.registered.begin(), r.registered.end(),
                                      [&](int b) { return removed.count(b) > 0; }),
                       r.registered.end());
    r.new_registrations.erase(std::remove_if(r.new_registrations.begin(), r.new_registrations.end(),
                                             [&](const RegistrationEvent& e) { return removed.count(e.block) > 0; }),
                              r.new_registrations.end());
    for (size_t i = 0; i < o.added.size(); ++i) {
      const RegistrationEvent& e = o.added[i];
      if (r.frame < e.frame) continue;
      r.registered.push_back(e.block);
      if (!announced[i]) {
        announced[i] = true;
        // A block registered already (by its own shake) is not registered
        // twice.
        const bool already = std::any_of(r.new_registrations.begin(), r.new_registrations.end(),
                                          [&](const RegistrationEvent& n) { return n.block == e.block; });
        if (!already) r.new_registrations.push_back({e.block, r.frame, e.t_s != 0 ? e.t_s : r.t_s});
      }
    }
    SortUnique(&r.registered);
  }
}

}  // namespace

std::vector<RecordedFrame> ApplyRelevanceChanges(const std::vector<RecordedFrame>& frames,
                                                 const RelevanceOptions& options,
                                                 const RegistrationOverride& registrations) {
  CheckOptionsOrThrow(options, "RelevanceOptions");
  std::vector<RecordedFrame> out = frames;
  OverrideRegistrations(&out, registrations);
  RecomputeTrv(&out, options);
  for (RecordedFrame& f : out) f.relevance = ReapplyRelevanceOptions(f.relevance, options);
  return out;
}

RecognitionSummary RecognizeAgain(const std::vector<RecordedFrame>& frames, const PipelineOptions& options,
                                  const RegistrationOverride& registrations) {
  CheckOptionsOrThrow(options, "PipelineOptions");
  return RecognizeRecorded(ApplyRelevanceChanges(frames, options.relevance, registrations), options);
}

RecordedFrame ToRecordedFrame(const FrameResult& result) {
  RecordedFrame f;
  f.world = result.world;
  f.relevance = result.relevance;
  f.measurements = result.measurements;
  return f;
}

}  // namespace heed
