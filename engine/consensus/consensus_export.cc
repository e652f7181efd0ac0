#include "engine/consensus/consensus_export.h"

namespace heed {

RecognitionRead ConsensusAsRecognition(const Consensus& consensus) {
  RecognitionRead read;
  for (const ConsensusStep& step : consensus.steps) {
    const ConsensusSource* best = nullptr;
    for (const ConsensusSource& s : step.sources) {
      if (!best || s.weight > best->weight + 1e-9 ||
          (s.weight > best->weight - 1e-9 && s.confidence > best->confidence)) {
        best = &s;
      }
    }
    RecognizedAction a;
    a.name = step.action.name;
    a.args = step.action.args;
    if (best) {
      a.begin_frame = best->begin_frame;
      a.end_frame = best->end_frame;
      a.lead_frame = best->lead_frame;
      a.peak_confidence = best->confidence;
      a.margin = best->margin;
    }
    read.actions.push_back(a);
  }
  for (const ConsensusRegistration& r : consensus.registrations) {
    if (!r.registered) continue;
    RegistrationEvent e;
    e.block = r.block;
    e.frame = r.sources.empty() ? -1 : r.sources.front().frame;
    read.registrations.push_back(e);
  }
  if (read.registrations.empty()) {
    for (int block : consensus.registered) read.registrations.push_back({block, -1, 0});
  }
  return read;
}

Status ExportConsensus(const Consensus& consensus, const std::string& name, const TaskDesk& desk,
                       const Approval& approval, ApprovedTask* task) {
  const RecognitionRead read = ConsensusAsRecognition(consensus);
  const TaskDraft draft = DraftApprovedAsRecognized(name, read);
  ApprovedTask out;
  if (Status s = ExportDraft(draft, desk, approval, &out); !s.ok()) return s;
  for (size_t i = 0; i < out.records.size() && i < consensus.steps.size(); ++i) {
    out.records[i].agreement = consensus.steps[i].agreement;
    out.records[i].agreement_of = consensus.steps[i].of;
  }
  *task = std::move(out);
  return Status::Ok();
}

}  // namespace heed
