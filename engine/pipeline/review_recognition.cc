#include "engine/pipeline/review_recognition.h"

#include <algorithm>
#include <set>

#include "engine/core/options_check.h"
#include "engine/pipeline/recorded_replay.h"
#include "engine/relevance/trv_integrator.h"

namespace heed {

namespace {

void SortUnique(std::vector<int>* ids) {
  std::sort(ids->begin(), ids->end());
  ids->erase(std::unique(ids->begin(), ids->end()), ids->end());
}

// Eq. (1) again over the recorded stimulus, through the TrvIntegrator the
// relevance stage uses, fed the same inputs (each listed block's recorded
// stimulus and tracked state; a block perception did not list decays), so
// the recording's options give its TRVs bit for bit.
void RecomputeTrv(std::vector<RecordedFrame>* frames, const RelevanceOptions& options) {
  TrvIntegrator integrator(options);
  for (RecordedFrame& f : *frames) {
    RelevanceFrame& r = f.relevance;
    if (r.stimulus.empty() && !r.trv.empty()) {
      // Recorded before the stimulus was: keep what was recorded.
      continue;
    }
    std::set<int> listed;
    for (const TrackedBlock& b : f.world.blocks) {
      const auto s = r.stimulus.find(b.id);
      if (s == r.stimulus.end()) continue;
      integrator.Update(b, s->second, f.world.t_s);
      listed.insert(b.id);
    }
    std::vector<int> absent;
    for (const auto& [id, value] : integrator.trv()) {
      if (!listed.count(id)) absent.push_back(id);
    }
    for (int id : absent) integrator.Decay(id);
    r.trv = integrator.trv();
  }
}

void OverrideRegistrations(std::vector<RecordedFrame>* frames, const RegistrationOverride& o) {
  const std::set<int> removed(o.removed.begin(), o.removed.end());
  std::vector<bool> announced(o.added.size(), false);
  for (RecordedFrame& f : *frames) {
    RelevanceFrame& r = f.relevance;
    r.registered.erase(
        std::remove_if(r.registered.begin(), r.registered.end(), [&](int b) { return removed.count(b) > 0; }),
        r.registered.end());
    r.new_registrations.erase(
        std::remove_if(r.new_registrations.begin(), r.new_registrations.end(),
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
