#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/pipeline/pipeline.h"
#include "engine/session/sqlite_db.h"
#include "engine/task/review_sink.h"
#include "engine/task/task_draft.h"

namespace heed {

// A session's edit log as a ReviewSink (engine/task/review_sink.h): each
// undo step's edits go in one SQLite transaction, begun in Prepare and
// committed in Commit, so the review folder and the session keep an edit
// both or neither. One connection for the review's life; the recorder, if
// it is still writing, is waited for (busy timeout) rather than failed.
class SessionEditSink : public ReviewSink {
 public:
  SessionEditSink() = default;
  ~SessionEditSink() override;

  // Opens the edit log of the session in `dir` (open or finished, recorded
  // by this process or another). Fails with the folder named when it is
  // not a session or cannot be written.
  Status Open(const std::string& dir);

  Status Prepare(const std::vector<TaskEdit>& edits) override;
  Status Commit() override;
  void Abort() override;
  std::string where() const override;

  const std::string& dir() const { return dir_; }
  // Edits this sink has committed to the log.
  int written() const { return written_; }

 private:
  std::string dir_;
  SqliteDb db_;
  int prepared_ = 0;
  bool in_transaction_ = false;
  int written_ = 0;
};

// What a recorded session holds of its review, read back for reopening it
// (`heed gui --session DIR`).
struct SessionReview {
  // The final recognition as RecognitionSummaryToJson wrote it: the
  // review's origin. Null when the session was cut off before it ended.
  nlohmann::json summary;
  // The teacher's edit log, oldest first, undo and redo included.
  std::vector<TaskEdit> edits;
  // Where each edit is ("DIR/session.sqlite: edit 3"), for messages.
  std::vector<std::string> where;
  // The pipeline options the session was recorded with
  // (SessionPipelineOptions).
  PipelineOptions options;
  // SessionReader::message(): how many frames, finished or recovered.
  std::string message;
};

// Reads the session in `dir` for reopening its review: its metadata, its
// recognition and its edit log. Fails naming the folder, or the edit and
// its field ("DIR/session.sqlite: edit 4: action.args: ..."), when the
// session or an edit cannot be read.
Status ReadSessionReview(const std::string& dir, SessionReview* out);

}  // namespace heed
