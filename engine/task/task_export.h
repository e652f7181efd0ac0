#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/hammer/hammer.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/perceived_desk.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/task/task_draft.h"
#include "engine/task/task_script.h"

namespace heed {

// Who approved a task and when.
struct Approval {
  std::string by;  // the teacher's name; must not be empty
  std::string at;  // ISO 8601 UTC; empty = now (NowUtcIso8601())
};

// "2026-12-15T01:20:07Z".
std::string NowUtcIso8601();

// The desk of a desk layout: its markers, blocks and tags, no positions (a
// layout does not say where the blocks stand), the default table and gap.
TaskDesk TaskDeskFromLayout(const DeskLayout& layout);

// `description` (what was known of the desk before the cameras looked: a
// desk layout, or a scenario's table and layout) with every block where
// perception saw it in `perceived`, on the table (x, y); a block it never
// saw has no position. The table, markers, tags and gap stay the
// description's.
TaskDesk PerceivedTaskDesk(const TaskDesk& description, const PerceivedDesk& perceived);

// The approved task of a reviewed draft: its confirmed, relabelled and
// inserted steps in order (rejected ones left out), each with its evidence
// and provenance (a relabelled recognised step is "corrected", a teacher's
// step "inserted", a recognised step marked implied that the teacher did
// not relabel "implied", every other "confirmed"), its registrations and the
// desk. Fails, naming the step, while a step is pending, and when the
// approval has no name or a step names a block not on the desk. This is the
// one path from review to task script: `heed export` of a recognition and
// of a teaching-station review both end here.
Status ExportDraft(const TaskDraft& draft, const TaskDesk& desk, const Approval& approval,
                   ApprovedTask* task);

// The recognised demonstration in `heed recognize --json` output
// (engine/pipeline/recognition_json.h) read back. Every failure names
// `source`, the JSON path and what was expected.
struct RecognitionRead {
  Status status;
  std::vector<RecognizedAction> actions;
  std::vector<RegistrationEvent> registrations;
  // The desks perception saw at the demonstration's start and end (its
  // "desks"; empty in a recognition written without them).
  PerceivedDesk start_desk = {};
  PerceivedDesk end_desk = {};
  // Why the source failed before the demonstration's end ("ended_early",
  // `heed recognize` over a file cut short); empty for a whole one.
  std::string ended_early = {};
};
RecognitionRead ParseRecognitionJson(const std::string& text, const std::string& source);

// A draft of a recognition with every step confirmed as recognised: the
// export of a demonstration nobody reviewed step by step (the person who
// runs `heed export` approves it whole).
TaskDraft DraftApprovedAsRecognized(const std::string& name, const RecognitionRead& recognition);

}  // namespace heed
