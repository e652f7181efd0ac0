#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/consensus/demonstration.h"
#include "engine/core/status.h"
#include "engine/task/task_draft.h"

namespace heed {

// Reads one demonstration for a consensus from what `heed consensus`
// takes: a file of `heed recognize --json` output, a review folder of the
// teaching station (docs/review-folder.md: the draft as the teacher left
// it) or a session folder (docs/session-format.md: its recognition with
// its edit log replayed; a session cut off before its recognition was
// written is recognised again from its recorded stages). Every refusal
// names `path`: a file that is not a recognition, a folder that is neither
// a review nor a session, a journal that does not replay.
Status ReadDemonstration(const std::string& path, Demonstration* out);

// The same from a recognition's text (RecognitionSummaryToJson's keys),
// read by ParseRecognitionJson; `file` names it in messages.
Status DemonstrationFromRecognitionJson(const std::string& text, const std::string& file, Demonstration* out);

// A reviewed draft as a demonstration: its steps in order, rejected ones
// left out; a step the teacher confirmed, relabelled or inserted is
// vouched for; a pending one is doubted when `recognition`'s questions
// (RecognitionSummaryToJson's "questions") ask about it or about a block
// it names ("relevance"). `recognition` may be null (no questions).
Status DemonstrationFromDraft(const TaskDraft& draft, const nlohmann::json& recognition,
                              const std::string& file, Demonstration* out);

}  // namespace heed
