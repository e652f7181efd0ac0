#pragma once

#include <string>

#include "engine/consensus/consensus.h"
#include "engine/core/status.h"
#include "engine/task/task_export.h"
#include "engine/task/task_script.h"

namespace heed {

// The consensus as a recognition: each voted step as a recognised action
// whose frames, confidence and margin are those of its strongest source
// (the heaviest reading, then the higher confidence, then the earlier
// demonstration), and the voted registrations (at their first source's
// frame; the registered ids when the vote recorded no sources).
RecognitionRead ConsensusAsRecognition(const Consensus& consensus);

// The approved task script (heed-task/1) of a consensus, every step
// approved as voted: through ExportDraft (the one path to a task script),
// then each step's record gets its agreement (StepRecord::agreement, k of
// n). A step's frames and confidence are those of its strongest source
// (the heaviest reading, then the higher confidence, then the earlier
// demonstration).
// The open questions do not stop the export: their steps carry the
// agreement they have (1 of 2), which is what the robot's operator sees.
Status ExportConsensus(const Consensus& consensus, const std::string& name, const TaskDesk& desk,
                       const Approval& approval, ApprovedTask* task);

}  // namespace heed
