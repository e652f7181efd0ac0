#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/task/task_draft.h"

namespace heed {

// Somewhere a review's edits are kept as they are made: the review folder's
// journal (ReviewFolder), a session's edit log (SessionEditSink,
// engine/session/session_review.h). A ReviewSession writes each undo step's
// edits to every sink it has, all or none, in two phases:
//   Prepare(edits) on every sink in order; if one fails, Abort on those
//   prepared before it; else Commit on every sink, the last one first; if a
//   Commit fails, Abort on those not committed yet.
// So a failure a sink reports leaves no sink with the edits, provided at
// most one sink's Commit can fail and it comes last in the session's list
// (the folder's Commit cannot fail: its lines are written and flushed in
// Prepare, and Abort cuts them off again).
class ReviewSink {
 public:
  virtual ~ReviewSink() = default;
  // Writes `edits` (one undo step's, in order; TaskEditToJson each) so that
  // Abort can still take them back. Fails, saying where and why, with
  // nothing written.
  virtual Status Prepare(const std::vector<TaskEdit>& edits) = 0;
  // Makes what Prepare wrote final. Fails with nothing kept (the sink has
  // taken the prepared edits back itself).
  virtual Status Commit() = 0;
  // Takes back what Prepare wrote and Commit did not make final; nothing
  // when nothing is prepared.
  virtual void Abort() = 0;
  // Where the edits go, for messages ("DIR/edits.jsonl").
  virtual std::string where() const = 0;
};

}  // namespace heed
