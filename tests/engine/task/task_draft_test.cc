#include "engine/task/task_draft.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

RecognizedAction Rec(const std::string& name, std::vector<int> args, int begin) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.begin_frame = begin;
  a.lead_frame = begin + 3;
  a.end_frame = begin + 10;
  a.peak_confidence = 100;
  a.conf_ratio = 2.5;
  return a;
}

TaskDraft Task1Draft() {
  return TaskDraft::FromRecognition(
      "task1",
      {Rec("moveUp", {1}, 10), Rec("moveLeft", {1}, 30), Rec("moveDown", {1}, 60),
       Rec("placeRightOf", {1, 3}, 80)},
      {RegistrationEvent{4, 5, 0.2}});
}

TEST(TaskDraft, FromRecognitionKeepsProvenance) {
  TaskDraft d = Task1Draft();
  ASSERT_EQ(d.steps().size(), 4u);
  EXPECT_EQ(d.steps()[1].action.ToString(), "moveLeft(1)");
  EXPECT_EQ(d.steps()[1].review, ReviewState::kPending);
  EXPECT_TRUE(d.steps()[1].provenance.recognized);
  EXPECT_EQ(d.steps()[1].provenance.begin_frame, 30);
  EXPECT_EQ(d.steps()[1].provenance.conf_ratio, 2.5);
  EXPECT_EQ(d.registered(), std::vector<int>({4}));
}

TEST(TaskDraft, EditsChangeStepsAndAreLogged) {
  TaskDraft d = Task1Draft();
  const int up = d.steps()[0].id, left = d.steps()[1].id, down = d.steps()[2].id,
            place = d.steps()[3].id;
  ASSERT_TRUE(d.Confirm(up).ok());
  ASSERT_TRUE(d.Confirm(left).ok());
  ASSERT_TRUE(d.Relabel(place, TaskAction{"placeRightOf", {1, 4}}).ok());
  int inserted = -1;
  ASSERT_TRUE(d.Insert(4, TaskAction{"moveUp", {4}}, &inserted).ok());
  ASSERT_TRUE(d.Reject(down).ok());
  ASSERT_TRUE(d.Move(inserted, 0).ok());
  ASSERT_TRUE(d.Delete(inserted).ok());
  EXPECT_EQ(d.edit_log().size(), 7u);
  const TaskStep* relabelled = d.Find(place);
  ASSERT_NE(relabelled, nullptr);
  EXPECT_EQ(relabelled->action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(relabelled->recognized_action.ToString(), "placeRightOf(1,3)");
  EXPECT_EQ(relabelled->review, ReviewState::kEdited);
  EXPECT_EQ(d.Find(inserted), nullptr);

  ApprovedTask task;
  ASSERT_TRUE(d.Approve(&task).ok());
  ASSERT_EQ(task.steps.size(), 3u);  // the rejected moveDown is left out
  EXPECT_EQ(task.steps[2].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(task.registered, std::vector<int>({4}));
}

TEST(TaskDraft, FailedEditChangesNothingAndSaysWhy) {
  TaskDraft d = Task1Draft();
  Status s = d.Confirm(99);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no step with id 99"), std::string::npos);
  s = d.Relabel(d.steps()[0].id, TaskAction{"placeRightOf", {1}});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("takes 2 block ids"), std::string::npos);
  s = d.Insert(9, TaskAction{"moveUp", {1}});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("index 9"), std::string::npos);
  EXPECT_FALSE(d.UndoRegistration(2).ok());
  EXPECT_TRUE(d.edit_log().empty());
  EXPECT_EQ(d.steps()[0].review, ReviewState::kPending);
}

TEST(TaskDraft, ApproveRefusesPendingSteps) {
  TaskDraft d = Task1Draft();
  ASSERT_TRUE(d.Confirm(d.steps()[0].id).ok());
  ApprovedTask task;
  Status s = d.Approve(&task);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("step 2 (moveLeft(1)"), std::string::npos);
}

TEST(TaskDraft, RegistrationUndoAndRedo) {
  TaskDraft d = Task1Draft();
  ASSERT_TRUE(d.UndoRegistration(4).ok());
  EXPECT_TRUE(d.registered().empty());
  EXPECT_EQ(d.registrations().size(), 1u);
  EXPECT_TRUE(d.registrations()[0].undone);
  ASSERT_TRUE(d.Register(2, 40).ok());
  EXPECT_FALSE(d.Register(2, 41).ok());
  ASSERT_TRUE(d.Register(4).ok());
  EXPECT_EQ(d.registered(), std::vector<int>({2, 4}));
}

TEST(TaskDraft, ReplayRebuildsTheDraftAndUndoesByPrefix) {
  TaskDraft d = Task1Draft();
  ASSERT_TRUE(d.Confirm(d.steps()[0].id).ok());
  ASSERT_TRUE(d.Relabel(d.steps()[3].id, TaskAction{"placeRightOf", {1, 4}}).ok());
  ASSERT_TRUE(d.Move(d.steps()[2].id, 0).ok());
  ASSERT_TRUE(d.UndoRegistration(4).ok());

  TaskDraft replayed;
  ASSERT_TRUE(TaskDraft::Replay(d, d.edit_log(), &replayed).ok());
  ASSERT_EQ(replayed.steps().size(), d.steps().size());
  for (size_t i = 0; i < d.steps().size(); ++i) {
    EXPECT_EQ(replayed.steps()[i].id, d.steps()[i].id);
    EXPECT_EQ(replayed.steps()[i].action, d.steps()[i].action);
    EXPECT_EQ(replayed.steps()[i].review, d.steps()[i].review);
  }
  EXPECT_EQ(replayed.registered(), d.registered());
  EXPECT_EQ(replayed.edit_log().size(), 4u);

  TaskDraft undone;
  ASSERT_TRUE(d.Replayed(2, &undone).ok());  // before the move and the undo
  EXPECT_EQ(undone.steps()[0].action.ToString(), "moveUp(1)");
  EXPECT_EQ(undone.registered(), std::vector<int>({4}));

  // A log that does not fit the origin says which edit fails.
  TaskEdit bad;
  bad.kind = EditKind::kDelete;
  bad.step_id = 42;
  Status s = TaskDraft::Replay(d, {bad}, &replayed);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("edit 0"), std::string::npos);
}

}  // namespace
}  // namespace heed
