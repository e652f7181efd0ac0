#pragma once

#include <vector>

#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/session_trace.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {

// The teacher's corrections of the registrations (section III-C) the
// relevance stage recognised.
struct RegistrationOverride {
  // Blocks whose recognised registration is undone: they are not
  // registered in any frame (their shake still is not an action).
  std::vector<int> removed;
  // Registrations the teacher added: `block` is registered from the first
  // recorded frame at or after `frame` on (t_s is taken from that frame
  // when 0).
  std::vector<RegistrationEvent> added;
};

// Decides a recorded demonstration again after the teacher changed what
// recognition depends on: the registrations (so eq. 3's place tie-break of
// Fig. 5(d), which prefers a registered reference, is decided again), the
// TRV of eq. (1) recomputed from the recorded per-block stimulus with
// options.relevance's alpha, gamma and threshold, and recognition with
// options.hammer (epsilon of eq. 2 etc.) and options.gap_bridge, through
// the same LaggedRecognizer the live pipeline uses. Shake detection is not
// rerun (it does not depend on these options). Frames recorded without the
// stimulus (old traces) keep their recorded TRV, judged with the new
// threshold. With the recording's options and an empty override it gives
// the recorded recognition exactly.
RecognitionSummary RecognizeAgain(const std::vector<RecordedFrame>& frames, const PipelineOptions& options,
                                  const RegistrationOverride& registrations);

// The frames' relevance with the override applied and the TRV recomputed
// (the first step of RecognizeAgain; for views that show the new TRVs).
std::vector<RecordedFrame> ApplyRelevanceChanges(const std::vector<RecordedFrame>& frames,
                                                 const RelevanceOptions& options,
                                                 const RegistrationOverride& registrations);

// A frame of the pipeline as the trace records it.
RecordedFrame ToRecordedFrame(const FrameResult& result);

}  // namespace heed
