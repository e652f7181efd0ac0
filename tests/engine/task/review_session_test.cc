#include "engine/task/review_session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/pipeline/recognition_json.h"

namespace heed {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "heed_review_session_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  return dir;
}

RecognizedAction Rec(const std::string& name, std::vector<int> args, int begin,
                     const std::string& runner_up = "", double margin = 0) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.begin_frame = begin;
  a.lead_frame = begin + 5;
  a.end_frame = begin + 20;
  a.peak_confidence = 60;
  a.conf_ratio = 5;
  a.runner_up = runner_up;
  a.margin = margin;
  return a;
}

// The second shared example's shape: block 1 lifted, carried right,
// lowered and placed beside block 4 (registered by a shake). Margins as
// the recogniser leaves them: clear leads, except where a test wants one.
std::vector<RecognizedAction> Task2(double carry_margin = 40, double place_margin = 30) {
  return {Rec("moveUp", {1}, 10, "moveRight(1)", 45), Rec("moveRight", {1}, 40, "moveUp(1)", carry_margin),
          Rec("moveDown", {1}, 80, "moveLeft(1)", 50),
          Rec("placeRightOf", {1, 4}, 100, "placeLeftOf(1,3)", place_margin)};
}

nlohmann::json Recognition(const std::vector<RecognizedAction>& actions) {
  nlohmann::json j =
      RecognitionSummaryToJson(SummarizeRecognition(actions, {RegistrationEvent{4, 30, 1.0}}, 300));
  return j;
}

ReviewInfo Info() {
  ReviewInfo info;
  info.source_spec = "resources/scenarios/task2-example.json";
  info.name = "task2";
  return info;
}

TaskEdit Edit(EditKind kind, int step_id = -1) {
  TaskEdit e;
  e.kind = kind;
  e.step_id = step_id;
  return e;
}

std::string States(const TaskDraft& d) {
  std::string out;
  for (const TaskStep& s : d.steps()) out += s.action.ToString() + "/" + ReviewStateName(s.review) + " ";
  return out;
}

long long FileSize(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? -1 : static_cast<long long>(n);
}

// A sink that refuses at a chosen phase and counts what it kept.
class FakeSink : public ReviewSink {
 public:
  enum class FailAt { kNever, kPrepare, kCommit };
  explicit FakeSink(FailAt fail, int* kept) : fail_(fail), kept_(kept) {}
  Status Prepare(const std::vector<TaskEdit>& edits) override {
    if (fail_ == FailAt::kPrepare) return Status::Error("fake: disk full");
    prepared_ = static_cast<int>(edits.size());
    return Status::Ok();
  }
  Status Commit() override {
    if (fail_ == FailAt::kCommit) {
      prepared_ = 0;
      return Status::Error("fake: database is locked");
    }
    *kept_ += prepared_;
    prepared_ = 0;
    return Status::Ok();
  }
  void Abort() override { prepared_ = 0; }
  std::string where() const override { return "fake"; }

 private:
  FailAt fail_;
  int* kept_;
  int prepared_ = 0;
};

class ReviewSessionTest : public ::testing::Test {
 protected:
  void Begin(const std::vector<RecognizedAction>& actions = Task2()) {
    dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    const ReviewResult created = review_.Create(dir_, Info(), Recognition(actions));
    ASSERT_TRUE(created.ok()) << created.status.message;
    review_.SetObserver([this](const ReviewChange& change) { changes_.push_back(change); });
  }
  int Id(int row) const { return review_.draft().steps()[row].id; }
  std::string Journal() const { return dir_ + "/edits.jsonl"; }

  ReviewSession review_;
  std::string dir_;
  std::vector<ReviewChange> changes_;
};

TEST_F(ReviewSessionTest, AnUndoStepOfManyEditsIsUndoneAndRedoneAsOne) {
  Begin();
  const ReviewResult r = review_.Apply("Reject block 1's first two",
                                       {Edit(EditKind::kReject, Id(0)), Edit(EditKind::kReject, Id(1))});
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(r.change.edits, 2);
  EXPECT_EQ(r.change.step_ids, std::vector<int>({Id(0), Id(1)}));
  ASSERT_EQ(changes_.size(), 1u);
  EXPECT_EQ(review_.undo_text(), "Reject block 1's first two");
  EXPECT_EQ(review_.history_index(), 1);

  const ReviewResult undone = review_.Undo();
  ASSERT_TRUE(undone.ok()) << undone.status.message;
  EXPECT_EQ(undone.change.edits, 2);
  EXPECT_EQ(States(review_.draft()),
            "moveUp(1)/pending moveRight(1)/pending moveDown(1)/pending placeRightOf(1,4)/pending ");
  EXPECT_FALSE(review_.CanUndo());
  EXPECT_EQ(review_.Undo().status.code, ReviewCode::kNothingToUndo);
  ASSERT_TRUE(review_.Redo().ok());
  EXPECT_EQ(review_.draft().steps()[1].review, ReviewState::kRejected);
  EXPECT_EQ(review_.Redo().status.code, ReviewCode::kNothingToRedo);
  // Two edits, two undos, two redos: one journal line each.
  EXPECT_EQ(review_.folder()->journal_lines(), 6);

  // Reopened: the same draft; the history is one step per edit.
  ReviewSession reopened;
  ASSERT_TRUE(reopened.Open(dir_).ok());
  EXPECT_EQ(States(reopened.draft()), States(review_.draft()));
  EXPECT_EQ(reopened.history_index(), 2);
  ASSERT_TRUE(reopened.Undo().ok());
  ASSERT_TRUE(reopened.Undo().ok());
  EXPECT_EQ(reopened.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(reopened.history_size(), 2);
}

TEST_F(ReviewSessionTest, ARefusedEditChangesNothingAndJournalsNothing) {
  Begin();
  const long long before = FileSize(Journal());
  const ReviewResult r =
      review_.Apply("Confirm two", {Edit(EditKind::kConfirm, Id(0)), Edit(EditKind::kConfirm, 999)});
  EXPECT_EQ(r.status.code, ReviewCode::kRefused);
  EXPECT_NE(r.status.message.find("999"), std::string::npos) << r.status.message;
  EXPECT_EQ(r.change.edits, 0);
  EXPECT_TRUE(changes_.empty());
  EXPECT_EQ(review_.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(FileSize(Journal()), before);
  EXPECT_FALSE(review_.CanUndo());
}

// All or none: a sink that cannot keep the edit (at either phase) leaves
// the draft, the history and the review folder's journal as they were.
TEST_F(ReviewSessionTest, AnEditASinkCannotKeepIsKeptNowhere) {
  for (const auto fail : {FakeSink::FailAt::kPrepare, FakeSink::FailAt::kCommit}) {
    Begin();
    int kept = 0;
    review_.AddSink(std::make_unique<FakeSink>(fail, &kept));
    const long long before = FileSize(Journal());
    const ReviewResult r = review_.Apply("Confirm", {Edit(EditKind::kConfirm, Id(0))});
    EXPECT_EQ(r.status.code, ReviewCode::kNotKept);
    EXPECT_NE(r.status.message.find("fake:"), std::string::npos) << r.status.message;
    EXPECT_EQ(review_.draft().steps()[0].review, ReviewState::kPending);
    EXPECT_FALSE(review_.CanUndo());
    EXPECT_EQ(FileSize(Journal()), before);
    EXPECT_EQ(review_.folder()->journal_lines(), 0);
    EXPECT_EQ(kept, 0);
    ReviewFolder reopened;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Open(dir_, &reopened, &draft).ok());
    EXPECT_EQ(draft.edit_log().size(), 0u);
  }
  // A sink that keeps: both have every line.
  Begin();
  int kept = 0;
  review_.AddSink(std::make_unique<FakeSink>(FakeSink::FailAt::kNever, &kept));
  ASSERT_TRUE(review_.Apply("Confirm", {Edit(EditKind::kConfirm, Id(0))}).ok());
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(kept, 2);
  EXPECT_EQ(review_.folder()->journal_lines(), 2);
}

TEST_F(ReviewSessionTest, AnAnswerIsOneUndoStepAndUndoingItAsksAgain) {
  Begin();
  Question place;
  place.kind = "place";
  place.step = 3;
  place.begin_frame = 100;
  place.readings = {"placeRightOf(1,4)", "placeLeftOf(1,3)"};
  Question relevance;
  relevance.kind = "relevance";
  relevance.block = 1;
  relevance.step = 0;
  relevance.readings = {"relevant", "not relevant"};
  review_.SetQuestions({place, relevance});
  EXPECT_EQ(review_.open_questions(), 2);

  ReviewResult r = review_.Answer(0, 1);
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_TRUE(r.change.questions);
  EXPECT_EQ(review_.draft().steps()[3].action.ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(review_.draft().steps()[3].review, ReviewState::kEdited);
  EXPECT_EQ(review_.Answer(0, 0).status.code, ReviewCode::kAnswered);
  EXPECT_EQ(review_.Answer(7, 0).status.code, ReviewCode::kNoSuchQuestion);
  EXPECT_EQ(review_.Answer(1, 5).status.code, ReviewCode::kNoSuchQuestion);

  // "not relevant": every step naming block 1, in one undo step.
  r = review_.Answer(1, 1);
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(r.change.edits, 4);
  for (const TaskStep& s : review_.draft().steps()) EXPECT_EQ(s.review, ReviewState::kRejected);
  EXPECT_EQ(review_.open_questions(), 0);
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(review_.open_questions(), 1);
  EXPECT_FALSE(review_.questions()[1].answered);
  EXPECT_EQ(review_.draft().steps()[0].review, ReviewState::kPending);
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(review_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(review_.open_questions(), 2);
  ASSERT_TRUE(review_.Redo().ok());
  EXPECT_TRUE(review_.questions()[0].answered);
}

// A question about motion that made no step (a set-down beside a block
// with no place after it) is answered without a step: the first reading
// keeps the task, an action reading goes in after the steps before it.
TEST_F(ReviewSessionTest, AQuestionWithNoStepOfItsOwnIsAnsweredByKeepingOrInserting) {
  Begin({Rec("moveUp", {1}, 10, "moveRight(1)", 45), Rec("moveRight", {1}, 40, "moveUp(1)", 40),
         Rec("moveDown", {1}, 80, "moveLeft(1)", 50)});
  Question set_down;
  set_down.kind = "sequence";
  set_down.block = 1;
  set_down.begin_frame = 100;
  set_down.readings = {"as recognised", "placeRightOf(1,4)"};
  review_.SetQuestions({set_down, set_down});
  ASSERT_EQ(review_.NeedingAttention().size(), 2u);
  ReviewResult kept = review_.Answer(0, 0);
  ASSERT_TRUE(kept.ok()) << kept.status.message;
  EXPECT_EQ(review_.draft().steps().size(), 3u);
  ReviewResult placed = review_.Answer(1, 1);
  ASSERT_TRUE(placed.ok()) << placed.status.message;
  ASSERT_EQ(review_.draft().steps().size(), 4u);
  EXPECT_EQ(review_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_TRUE(review_.NeedingAttention().empty() || review_.NeedingAttention().front().question < 0);
}

TEST_F(ReviewSessionTest, ARedecisionSaysWhatChangedAndIsOneUndoStep) {
  Begin();
  EXPECT_EQ(review_.Redecide().status.code, ReviewCode::kNotRedecided);  // no recogniser
  std::vector<int> seen_removed;
  review_.SetRecognizer([&](const std::vector<int>& removed, const std::vector<RegistrationEvent>&,
                            std::vector<RecognizedAction>* actions) {
    seen_removed = removed;
    // Without block 4 registered, eq. (3)'s tie-break picks block 3.
    *actions = Task2();
    if (!removed.empty()) actions->back() = Rec("placeLeftOf", {1, 3}, 100, "placeRightOf(1,4)", 5);
    return Status::Ok();
  });
  ReviewResult r = review_.Redecide();
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(r.change.recognized_before, r.change.recognized_after);

  // A registration removed and the re-decision it causes: one undo step.
  TaskEdit remove = Edit(EditKind::kUndoRegistration);
  remove.block = 4;
  r = review_.Apply("Remove the registration of block 4", {remove}, /*redecide=*/true);
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(seen_removed, std::vector<int>({4}));
  EXPECT_TRUE(r.change.registrations);
  EXPECT_EQ(r.change.edits, 2);
  EXPECT_EQ(r.change.recognized_before, "moveUp(1) moveRight(1) moveDown(1) placeRightOf(1,4)");
  EXPECT_EQ(r.change.recognized_after, "moveUp(1) moveRight(1) moveDown(1) placeLeftOf(1,3)");
  EXPECT_EQ(review_.draft().steps()[3].action.ToString(), "placeLeftOf(1,3)");
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(review_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(review_.draft().registered(), std::vector<int>({4}));

  // A recogniser that fails: the registration edit stands, the result says
  // the task was not decided again.
  review_.SetRecognizer([](const std::vector<int>&, const std::vector<RegistrationEvent>&,
                           std::vector<RecognizedAction>*) { return Status::Error("no recorded frames"); });
  r = review_.Apply("Remove the registration of block 4", {remove}, true);
  EXPECT_EQ(r.status.code, ReviewCode::kNotRedecided);
  EXPECT_EQ(r.status.message, "no recorded frames");
  EXPECT_EQ(r.change.edits, 1);
  EXPECT_TRUE(review_.draft().registered().empty());
  EXPECT_EQ(review_.Redecide().status.code, ReviewCode::kNotRedecided);
}

// Review navigation: questions first, then small margins and place ties a
// rule settled, in step order; the rest confirmed in one undo step once
// none is left.
TEST_F(ReviewSessionTest, AttentionGoesToQuestionsThenMarginsAndTiesAndThenTheRestIsOneStep) {
  // moveRight leads by 12 of 60 (under half), the place by 0.0 (a tie).
  Begin(Task2(/*carry_margin=*/12, /*place_margin=*/0));
  Question action;
  action.kind = "action";
  action.step = 2;
  action.begin_frame = 80;
  action.readings = {"moveDown(1)", "moveLeft(1)", "none"};
  action.why = "its model barely led";
  review_.SetQuestions({action});
  const std::vector<Attention> all = review_.NeedingAttention();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].reason, AttentionReason::kQuestion);
  EXPECT_EQ(all[0].step_id, Id(2));
  EXPECT_EQ(all[0].question, 0);
  EXPECT_EQ(all[1].reason, AttentionReason::kSmallMargin);
  EXPECT_EQ(all[1].step_id, Id(1));
  EXPECT_EQ(all[2].reason, AttentionReason::kRuleTie);
  EXPECT_EQ(all[2].step_id, Id(3));
  EXPECT_EQ(all[2].why.rfind("+0.0 over placeLeftOf(1,3)", 0), 0u) << all[2].why;
  EXPECT_EQ(all[2].frame, 100);

  Attention next;
  ASSERT_TRUE(review_.NextNeedingAttention(-1, &next));
  EXPECT_EQ(next.step_id, Id(2));
  ASSERT_TRUE(review_.NextNeedingAttention(Id(2), &next));
  EXPECT_EQ(next.step_id, Id(1));
  ASSERT_TRUE(review_.NextNeedingAttention(Id(3), &next));  // wraps round
  EXPECT_EQ(next.step_id, Id(2));

  ReviewResult r = review_.ConfirmRemaining();
  EXPECT_EQ(r.status.code, ReviewCode::kNeedsAttention);
  EXPECT_NE(r.status.message.find("3 steps need a look first: step 3"), std::string::npos)
      << r.status.message;
  EXPECT_FALSE(review_.CanUndo());

  // The question answered, the two others looked at and confirmed.
  ASSERT_TRUE(review_.Answer(0, 0).ok());
  ASSERT_TRUE(review_.Apply("Confirm", {Edit(EditKind::kConfirm, Id(1))}).ok());
  ASSERT_TRUE(review_.Apply("Confirm", {Edit(EditKind::kConfirm, Id(3))}).ok());
  EXPECT_TRUE(review_.NeedingAttention().empty());
  EXPECT_FALSE(review_.NextNeedingAttention(-1, &next));

  r = review_.ConfirmRemaining();
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(r.change.edits, 1);  // moveUp(1), the only one left
  EXPECT_EQ(r.status.message, "Confirm the remaining 1 step");
  ApprovedTask task;
  EXPECT_TRUE(review_.draft().Approve(&task).ok());
  EXPECT_EQ(review_.ConfirmRemaining().status.code, ReviewCode::kNothingPending);
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(review_.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(review_.draft().steps()[1].review, ReviewState::kConfirmed);
}

TEST_F(ReviewSessionTest, ConfirmingTheRestIsOneUndoStepOfEveryPendingStep) {
  Begin();
  ASSERT_TRUE(review_.NeedingAttention().empty());
  ASSERT_TRUE(review_.Apply("Reject", {Edit(EditKind::kReject, Id(1))}).ok());
  const ReviewResult r = review_.ConfirmRemaining();
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(r.change.edits, 3);
  EXPECT_EQ(States(review_.draft()),
            "moveUp(1)/confirmed moveRight(1)/rejected moveDown(1)/confirmed placeRightOf(1,4)/confirmed ");
  ASSERT_TRUE(review_.Undo().ok());
  EXPECT_EQ(States(review_.draft()),
            "moveUp(1)/pending moveRight(1)/rejected moveDown(1)/pending placeRightOf(1,4)/pending ");
}

// A session's edit log replayed into a new review folder: the draft where
// the teacher left it, undo included; an edit that does not replay is
// named.
TEST_F(ReviewSessionTest, ARestoredReviewReplaysTheLogIntoANewFolder) {
  const std::string dir = FreshDir("restored");
  std::vector<TaskEdit> log = {Edit(EditKind::kConfirm, 1), Edit(EditKind::kReject, 2),
                               Edit(EditKind::kUndo)};
  ReviewSession review;
  ReviewResult r = review.Restore(dir, Info(), Recognition(Task2()), log,
                                  [](size_t i) { return "session.sqlite: edit " + std::to_string(i + 1); });
  ASSERT_TRUE(r.ok()) << r.status.message;
  EXPECT_EQ(review.draft().steps()[0].review, ReviewState::kConfirmed);
  EXPECT_EQ(review.draft().steps()[1].review, ReviewState::kPending);
  EXPECT_TRUE(review.CanRedo());
  EXPECT_EQ(review.folder()->journal_lines(), 3);
  ASSERT_TRUE(review.Redo().ok());
  EXPECT_EQ(review.draft().steps()[1].review, ReviewState::kRejected);

  log.push_back(Edit(EditKind::kConfirm, 99));
  ReviewSession broken;
  r = broken.Restore(FreshDir("restored-broken"), Info(), Recognition(Task2()), log,
                     [](size_t i) { return "session.sqlite: edit " + std::to_string(i + 1); });
  EXPECT_EQ(r.status.code, ReviewCode::kNotOpened);
  EXPECT_EQ(r.status.message.rfind("session.sqlite: edit 4: ", 0), 0u) << r.status.message;
  // What replayed is there to review.
  EXPECT_TRUE(broken.reviewing());
  EXPECT_EQ(broken.draft().steps()[0].review, ReviewState::kConfirmed);
}

TEST(ReviewSession, NothingIsDoneBeforeTheReviewBegins) {
  ReviewSession review;
  EXPECT_FALSE(review.reviewing());
  EXPECT_EQ(review.Apply("Confirm", {Edit(EditKind::kConfirm, 1)}).status.code, ReviewCode::kNotReviewing);
  EXPECT_EQ(review.Undo().status.code, ReviewCode::kNotReviewing);
  EXPECT_EQ(review.ConfirmRemaining().status.code, ReviewCode::kNotReviewing);
  EXPECT_EQ(review.Open("/nonexistent/review").status.code, ReviewCode::kNotOpened);
  EXPECT_STREQ(ReviewCodeName(ReviewCode::kNotKept), "not-kept");
  AttentionOptions bad;
  bad.small_margin_fraction = 2;
  std::string error;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_NE(error.find("small_margin_fraction"), std::string::npos);
  EXPECT_THROW(ReviewSession{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace heed
