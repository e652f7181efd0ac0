#include "engine/session/session_review.h"

#include "engine/session/session.h"
#include "engine/session/session_recording.h"

namespace heed {

SessionEditSink::~SessionEditSink() { Abort(); }

Status SessionEditSink::Open(const std::string& dir) {
  if (!IsSessionFolder(dir))
    return Status::Error(dir + ": not a session (no " + kSessionDatabaseName + " in it)");
  dir_ = dir;
  if (Status s = db_.Open(where(), false, false); !s.ok()) return s;
  // The recorder may be committing a batch: wait for it rather than fail.
  sqlite3_busy_timeout(db_.handle(), 5000);
  return db_.Exec("PRAGMA synchronous=FULL;");
}

std::string SessionEditSink::where() const { return dir_ + "/" + kSessionDatabaseName; }

Status SessionEditSink::Prepare(const std::vector<TaskEdit>& edits) {
  if (!db_.is_open()) return Status::Error(where() + ": the session's edit log is not open");
  if (in_transaction_) return Status::Error(where() + ": an earlier edit is neither kept nor taken back");
  // IMMEDIATE takes the write lock now, so Commit does not meet a busy
  // database after the review folder has written its lines.
  if (Status s = db_.Exec("BEGIN IMMEDIATE;"); !s.ok()) return s;
  in_transaction_ = true;
  for (const TaskEdit& e : edits) {
    const Status s = InsertSessionEdit(db_, EditKindName(e.kind), TaskEditToJson(e));
    if (!s.ok()) {
      Abort();
      return s;
    }
  }
  prepared_ = static_cast<int>(edits.size());
  return Status::Ok();
}

Status SessionEditSink::Commit() {
  if (!in_transaction_) return Status::Ok();
  const Status s = db_.Exec("COMMIT;");
  if (!s.ok()) {
    Abort();
    return s;
  }
  in_transaction_ = false;
  written_ += prepared_;
  prepared_ = 0;
  return Status::Ok();
}

void SessionEditSink::Abort() {
  if (!in_transaction_) return;
  db_.Exec("ROLLBACK;");
  in_transaction_ = false;
  prepared_ = 0;
}

Status ReadSessionReview(const std::string& dir, SessionReview* out) {
  SessionReader reader;
  if (Status opened = reader.Open(dir); !opened.ok()) return opened;
  std::vector<SessionEdit> edits;
  if (Status read = reader.ReadEdits(&edits); !read.ok()) return read;
  SessionReview review;
  if (!SessionPipelineOptions(reader.metadata(), &review.options)) {
    return Status::Error(dir + ": unknown ablation or invalid parameters " +
                         reader.metadata().parameters.dump());
  }
  review.summary = reader.finished() ? reader.summary() : nlohmann::json();
  review.message = reader.message();
  for (const SessionEdit& e : edits) {
    const std::string where =
        dir + "/" + kSessionDatabaseName + ": edit " + std::to_string(review.edits.size() + 1);
    const nlohmann::json detail = nlohmann::json::parse(e.detail, nullptr, false);
    if (detail.is_discarded()) return Status::Error(where + ": not JSON");
    TaskEdit edit;
    if (Status st = TaskEditFromJson(detail, where, &edit); !st.ok()) return st;
    review.edits.push_back(std::move(edit));
    review.where.push_back(where);
  }
  *out = std::move(review);
  return Status::Ok();
}

}  // namespace heed
