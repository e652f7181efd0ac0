#pragma once

#include <vector>

#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/session_trace.h"

namespace heed {

// Recognises a recorded session again, from its recorded world states and
// relevance, with `options`' stale-gap bridge and HAMMER options, through
// the same LaggedRecognizer the live pipeline uses. Perception and saliency
// are not rerun. The relevance options' use_trv, use_registration and
// threshold are applied to the recorded TRVs and registrations (so the
// ablations of `heed eval` can be replayed from a trace recorded with both
// mechanisms on; a trace recorded with one off cannot bring it back).
RecognitionSummary RecognizeRecorded(const std::vector<RecordedFrame>& frames,
                                     const PipelineOptions& options);

// The recorded relevance of one frame under other relevance options (see
// RecognizeRecorded).
RelevanceFrame ReapplyRelevanceOptions(const RelevanceFrame& recorded, const RelevanceOptions& options);

}  // namespace heed
