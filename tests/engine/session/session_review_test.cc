// The review's side of a session (engine/session/session_review.h): the
// edit log as a ReviewSink kept with the review folder all or none, and
// the log read back for reopening the review.
#include "engine/session/session_review.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/pipeline/recognition_json.h"
#include "engine/session/session.h"
#include "engine/task/review_session.h"
#include "tests/engine/session/session_test_util.h"
#include "tests/support/temp_dir.h"

namespace heed {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::WriteTinySession;

nlohmann::json Recognition() {
  std::vector<RecognizedAction> actions(2);
  actions[0].name = "moveUp";
  actions[0].args = {1};
  actions[0].begin_frame = 0, actions[0].end_frame = 5, actions[0].lead_frame = 3;
  actions[1].name = "moveDown";
  actions[1].args = {1};
  actions[1].begin_frame = 5, actions[1].end_frame = 9, actions[1].lead_frame = 7;
  return RecognitionSummaryToJson(SummarizeRecognition(actions, {}, 10));
}

TaskEdit Edit(EditKind kind, int step_id = -1) {
  TaskEdit e;
  e.kind = kind;
  e.step_id = step_id;
  return e;
}

std::vector<SessionEdit> EditsOf(const std::string& dir) {
  SessionReader reader;
  EXPECT_TRUE(reader.Open(dir).ok());
  std::vector<SessionEdit> edits;
  EXPECT_TRUE(reader.ReadEdits(&edits).ok());
  return edits;
}

// Every undo step's edits reach the session's log and the review folder's
// journal together, and the log reads back to the same draft.
TEST(SessionEditSink, KeepsEachUndoStepWithTheReviewFolderAndReadsBack) {
  const std::string root = FreshTempDir("review_sink");
  const std::string session_dir = root + "/session";
  ASSERT_TRUE(WriteTinySession(session_dir, 2).ok());
  ReviewSession review;
  ASSERT_TRUE(review.Create(root + "/review", ReviewInfo{}, Recognition()).ok());
  auto sink = std::make_unique<SessionEditSink>();
  ASSERT_TRUE(sink->Open(session_dir).ok());
  const SessionEditSink* kept = sink.get();
  review.AddSink(std::move(sink));
  ASSERT_TRUE(review.Apply("Confirm both", {Edit(EditKind::kConfirm, 1), Edit(EditKind::kConfirm, 2)}).ok());
  ASSERT_TRUE(review.Undo().ok());
  EXPECT_EQ(kept->written(), 4);
  EXPECT_EQ(review.folder()->journal_lines(), 4);
  const std::vector<SessionEdit> edits = EditsOf(session_dir);
  ASSERT_EQ(edits.size(), 4u);
  EXPECT_EQ(edits[0].kind, "confirm");
  EXPECT_EQ(edits[3].kind, "undo");

  SessionReview read;
  const Status st = ReadSessionReview(session_dir, &read);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(read.edits.size(), 4u);
  EXPECT_EQ(read.edits[1].step_id, 2);
  EXPECT_EQ(read.where[2], session_dir + "/session.sqlite: edit 3");
  ReviewSession restored;
  ASSERT_TRUE(restored.Restore(root + "/restored", ReviewInfo{}, Recognition(), read.edits, nullptr).ok());
  EXPECT_EQ(restored.draft().steps()[0].review, review.draft().steps()[0].review);
  EXPECT_TRUE(restored.CanRedo());
  fs::remove_all(root);
}

// All or none: a session whose log cannot be written (the database locked
// by another writer past the busy timeout is the same path) refuses the
// edit, and the review folder's journal does not keep it either.
TEST(SessionEditSink, AnEditTheSessionCannotKeepIsNotInTheReviewFolder) {
  const std::string root = FreshTempDir("review_sink_refused");
  const std::string session_dir = root + "/session";
  ASSERT_TRUE(WriteTinySession(session_dir, 2).ok());
  ReviewSession review;
  ASSERT_TRUE(review.Create(root + "/review", ReviewInfo{}, Recognition()).ok());
  auto sink = std::make_unique<SessionEditSink>();
  ASSERT_TRUE(sink->Open(session_dir).ok());
  review.AddSink(std::move(sink));
  {
    // The edit log made unwritable behind the sink's back.
    SqliteDb db;
    ASSERT_TRUE(db.Open(session_dir + "/session.sqlite", false, false).ok());
    ASSERT_TRUE(db.Exec("DROP TABLE edits;").ok());
  }
  const ReviewResult r = review.Apply("Confirm", {Edit(EditKind::kConfirm, 1)});
  EXPECT_EQ(r.status.code, ReviewCode::kNotKept);
  EXPECT_NE(r.status.message.find(session_dir + "/session.sqlite"), std::string::npos) << r.status.message;
  EXPECT_EQ(review.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(review.folder()->journal_lines(), 0);
  EXPECT_EQ(fs::file_size(root + "/review/edits.jsonl"), 0u);
  fs::remove_all(root);
}

TEST(SessionReview, AFolderThatIsNotASessionOrABadEditIsNamed) {
  const std::string root = FreshTempDir("review_read");
  SessionReview read;
  Status st = ReadSessionReview(root, &read);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(root), std::string::npos) << st.message();
  SessionEditSink sink;
  EXPECT_FALSE(sink.Open(root).ok());

  const std::string session_dir = root + "/session";
  ASSERT_TRUE(WriteTinySession(session_dir, 2).ok());
  ASSERT_TRUE(AppendSessionEdit(session_dir, "confirm", TaskEditToJson(Edit(EditKind::kConfirm, 1))).ok());
  ASSERT_TRUE(AppendSessionEdit(session_dir, "confirm", {{"kind", "confirm"}}).ok());
  st = ReadSessionReview(session_dir, &read);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(session_dir + "/session.sqlite: edit 2"), std::string::npos) << st.message();
  fs::remove_all(root);
}

}  // namespace
}  // namespace heed
