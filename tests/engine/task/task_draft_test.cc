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
  return TaskDraft::FromRecognition("task1",
                                    {Rec("moveUp", {1}, 10), Rec("moveLeft", {1}, 30),
                                     Rec("moveDown", {1}, 60), Rec("placeRightOf", {1, 3}, 80)},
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
  const int up = d.steps()[0].id, left = d.steps()[1].id, down = d.steps()[2].id, place = d.steps()[3].id;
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

// Edits name steps by id and the draft finds them through an index of ids:
// after every change of order (insert, move, delete, undo, a recognition
// update) each id must still lead to its own step.
TEST(TaskDraft, EveryStepIsFoundByItsIdAfterEachChangeOfOrder) {
  TaskDraft d = Task1Draft();
  const auto each_id_finds_its_step = [&d](const char* after) {
    for (size_t i = 0; i < d.steps().size(); ++i) {
      const TaskStep* found = d.Find(d.steps()[i].id);
      ASSERT_NE(found, nullptr) << after << ": id " << d.steps()[i].id;
      EXPECT_EQ(found, &d.steps()[i]) << after << ": id " << d.steps()[i].id << " leads to another step";
    }
  };
  const int up = d.steps()[0].id, place = d.steps()[3].id;
  int inserted = -1;
  ASSERT_TRUE(d.Insert(0, TaskAction{"moveUp", {4}}, &inserted).ok());
  each_id_finds_its_step("insert at the front");
  ASSERT_TRUE(d.Move(place, 1).ok());
  each_id_finds_its_step("move");
  ASSERT_TRUE(d.Confirm(place).ok());
  EXPECT_EQ(d.steps()[1].review, ReviewState::kConfirmed) << "the confirm reached another step";
  ASSERT_TRUE(d.Delete(up).ok());
  each_id_finds_its_step("delete");
  EXPECT_EQ(d.Find(up), nullptr);
  ASSERT_FALSE(d.Confirm(up).ok()) << "a deleted step's id still confirms";
  ASSERT_TRUE(d.Undo().ok());
  each_id_finds_its_step("undo of the delete");
  ASSERT_NE(d.Find(up), nullptr);
  ASSERT_TRUE(d.UpdateRecognition({Rec("moveUp", {1}, 10), Rec("moveDown", {1}, 60)}).ok());
  each_id_finds_its_step("a recognition update");
  ASSERT_TRUE(d.Reject(inserted).ok());
  EXPECT_EQ(d.Find(inserted)->review, ReviewState::kRejected);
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

// The parts of a draft a teacher sees and exports.
std::string Describe(const TaskDraft& d) {
  std::string out;
  for (const TaskStep& s : d.steps()) {
    out += std::to_string(s.id) + ":" + s.action.ToString() + "/" + s.recognized_action.ToString() + "/" +
           ReviewStateName(s.review) + " ";
  }
  out += "| reg";
  for (const Registration& r : d.registrations()) {
    out += " " + std::to_string(r.block) + "@" + std::to_string(r.frame) + (r.undone ? "u" : "") +
           (r.by_teacher ? "t" : "") + (r.confirmed ? "c" : "");
  }
  return out;
}

TEST(TaskDraft, UndoRedoWalkTheLogBothWays) {
  TaskDraft d = Task1Draft();
  EXPECT_FALSE(d.CanUndo());
  EXPECT_FALSE(d.CanRedo());
  EXPECT_FALSE(d.Undo().ok());
  EXPECT_FALSE(d.Redo().ok());
  const std::string origin = Describe(d);
  const int place = d.steps()[3].id;
  ASSERT_TRUE(d.Confirm(d.steps()[0].id).ok());
  const std::string confirmed = Describe(d);
  ASSERT_TRUE(d.Relabel(place, TaskAction{"placeRightOf", {1, 4}}).ok());
  ASSERT_TRUE(d.UndoRegistration(4).ok());
  const std::string last = Describe(d);

  ASSERT_TRUE(d.Undo().ok());  // the registration comes back
  EXPECT_EQ(d.registered(), std::vector<int>({4}));
  ASSERT_TRUE(d.Undo().ok());  // the relabel goes
  EXPECT_EQ(Describe(d), confirmed);
  EXPECT_EQ(d.Find(place)->action.ToString(), "placeRightOf(1,3)");
  EXPECT_EQ(d.edit_log().size(), 1u);
  EXPECT_EQ(d.redo_stack().size(), 2u);
  ASSERT_TRUE(d.Undo().ok());
  EXPECT_EQ(Describe(d), origin);
  EXPECT_FALSE(d.CanUndo());
  EXPECT_TRUE(d.CanRedo());

  ASSERT_TRUE(d.Redo().ok());
  ASSERT_TRUE(d.Redo().ok());
  ASSERT_TRUE(d.Redo().ok());
  EXPECT_EQ(Describe(d), last);
  EXPECT_FALSE(d.CanRedo());
  EXPECT_EQ(d.edit_log().size(), 3u);
}

TEST(TaskDraft, NewEditAfterUndoDropsTheRedoTail) {
  TaskDraft d = Task1Draft();
  const int up = d.steps()[0].id, left = d.steps()[1].id;
  ASSERT_TRUE(d.Confirm(up).ok());
  ASSERT_TRUE(d.Reject(left).ok());
  ASSERT_TRUE(d.Undo().ok());
  ASSERT_TRUE(d.CanRedo());
  ASSERT_TRUE(d.Delete(left).ok());
  EXPECT_FALSE(d.CanRedo());
  EXPECT_FALSE(d.Redo().ok());
  EXPECT_EQ(d.Find(left), nullptr);
  EXPECT_EQ(d.Find(up)->review, ReviewState::kConfirmed);
  // A failed edit keeps the redo stack.
  ASSERT_TRUE(d.Undo().ok());
  EXPECT_FALSE(d.Confirm(99).ok());
  EXPECT_TRUE(d.CanRedo());
}

TEST(TaskDraft, UndoAndRedoAsEditsReplayWithTheRedoStack) {
  TaskDraft d = Task1Draft();
  std::vector<TaskEdit> journal;
  auto apply = [&](const TaskEdit& e) {
    ASSERT_TRUE(d.Apply(e).ok()) << EditKindName(e.kind);
    journal.push_back(e);
  };
  TaskEdit e;
  e.kind = EditKind::kConfirm;
  e.step_id = d.steps()[0].id;
  apply(e);
  e.kind = EditKind::kInsert;
  e.index = 1;
  e.action = TaskAction{"moveUp", {4}};
  apply(e);
  e = TaskEdit();
  e.kind = EditKind::kUndo;
  apply(e);
  e.kind = EditKind::kRedo;
  apply(e);
  e.kind = EditKind::kUndo;
  apply(e);

  TaskDraft replayed;
  ASSERT_TRUE(TaskDraft::Replay(d, journal, &replayed).ok());
  EXPECT_EQ(Describe(replayed), Describe(d));
  ASSERT_TRUE(replayed.CanRedo());
  ASSERT_TRUE(replayed.Redo().ok());
  ASSERT_EQ(replayed.steps().size(), 5u);
  EXPECT_EQ(replayed.steps()[1].action.ToString(), "moveUp(4)");
  EXPECT_EQ(replayed.steps()[1].id, 5);  // ids are not reused
}

TEST(TaskDraft, EditJsonRoundTripsEveryKindAndField) {
  std::vector<TaskEdit> edits;
  const EditKind kinds[] = {EditKind::kConfirm,
                            EditKind::kReject,
                            EditKind::kRelabel,
                            EditKind::kInsert,
                            EditKind::kDelete,
                            EditKind::kMove,
                            EditKind::kRegister,
                            EditKind::kUndoRegistration,
                            EditKind::kConfirmRegistration,
                            EditKind::kRecognition,
                            EditKind::kUndo,
                            EditKind::kRedo};
  int n = 0;
  for (EditKind k : kinds) {
    TaskEdit e;
    e.kind = k;
    e.step_id = 3 + n;
    e.index = 2 + n;
    e.action = TaskAction{"placeLeftOf", {1, 3 + n}};
    e.block = 4 + n;
    e.frame = 120 + n;
    if (k == EditKind::kRecognition) {
      RecognizedAction a = Rec("placeLeftOf", {1, 3}, 200);
      a.implied = true;
      a.runner_up = "placeRightOf(1,4)";
      a.margin = 12.5;
      e.recognition = {Rec("moveUp", {1}, 10), a};
    }
    edits.push_back(e);
    ++n;
  }
  for (const TaskEdit& e : edits) {
    const nlohmann::json j = TaskEditToJson(e);
    EXPECT_EQ(j["kind"], EditKindName(e.kind));
    TaskEdit back;
    // Through text, as the journal stores it.
    Status s = TaskEditFromJson(nlohmann::json::parse(j.dump()), "edits.jsonl:1", &back);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(back.kind, e.kind);
    EXPECT_EQ(back.step_id, e.step_id);
    EXPECT_EQ(back.index, e.index);
    EXPECT_EQ(back.action, e.action);
    EXPECT_EQ(back.block, e.block);
    EXPECT_EQ(back.frame, e.frame);
    ASSERT_EQ(back.recognition.size(), e.recognition.size());
    for (size_t i = 0; i < e.recognition.size(); ++i) {
      const RecognizedAction &a = e.recognition[i], &b = back.recognition[i];
      EXPECT_EQ(b.ToString(), a.ToString());
      EXPECT_EQ(b.begin_frame, a.begin_frame);
      EXPECT_EQ(b.end_frame, a.end_frame);
      EXPECT_EQ(b.lead_frame, a.lead_frame);
      EXPECT_EQ(b.peak_confidence, a.peak_confidence);
      EXPECT_EQ(b.conf_ratio, a.conf_ratio);
      EXPECT_EQ(b.implied, a.implied);
      EXPECT_EQ(b.runner_up, a.runner_up);
      EXPECT_EQ(b.margin, a.margin);
    }
  }
}

TEST(TaskDraft, MalformedEditJsonNamesWhereAndTheKey) {
  auto refuse = [](const std::string& text) {
    TaskEdit e;
    e.step_id = 77;
    Status s = TaskEditFromJson(nlohmann::json::parse(text), "edits.jsonl:4", &e);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_EQ(e.step_id, 77) << "a refused edit leaves the output alone";
    return s.message();
  };
  EXPECT_EQ(refuse("[1]").rfind("edits.jsonl:4: ", 0), 0u);
  EXPECT_NE(refuse(R"({"step":1})").find("edits.jsonl:4: kind: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"explode"})").find("kind: unknown edit kind \"explode\""), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"confirm"})").find("edits.jsonl:4: step: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"confirm","step":"3"})").find("step: expected an integer"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"move","step":3})").find("index: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"insert","index":0})").find("action: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"insert","index":0,"action":{"name":"moveUp","args":"1"}})")
                .find("action.args: expected an array of block ids"),
            std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"relabel","step":1,"action":{"name":"fly","args":[1]}})")
                .find("action: unknown action \"fly\""),
            std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"register"})").find("block: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"recognition"})").find("recognition: missing"), std::string::npos);
  EXPECT_NE(refuse(R"({"kind":"recognition","recognition":[{"name":"moveUp","args":[1]},
                       {"name":"moveUp","args":[1],"begin":"x"}]})")
                .find("recognition[1]: begin: expected an integer"),
            std::string::npos);
}

TEST(TaskDraft, RecognitionUpdateRelabelsUntouchedStepsAndKeepsTheTeachers) {
  TaskDraft d = TaskDraft::FromRecognition(
      "task2",
      {Rec("moveUp", {1}, 10), Rec("moveRight", {1}, 30), Rec("placeRightOf", {1, 4}, 60),
       Rec("moveUp", {2}, 100), Rec("placeRightOf", {2, 4}, 130)},
      {RegistrationEvent{4, 5, 0.2}});
  const int up1 = d.steps()[0].id, right1 = d.steps()[1].id, place1 = d.steps()[2].id, up2 = d.steps()[3].id,
            place2 = d.steps()[4].id;
  ASSERT_TRUE(d.Confirm(up1).ok());
  ASSERT_TRUE(d.Confirm(place2).ok());  // the teacher agreed with the old reading
  int inserted = -1;
  ASSERT_TRUE(d.Insert(5, TaskAction{"moveDown", {2}}, &inserted).ok());
  ASSERT_TRUE(d.UndoRegistration(4).ok());

  // Without block 4 registered the tie-break goes the other way; the
  // re-decision also drops moveRight(1) and finds a moveLeft(3).
  std::vector<RecognizedAction> again = {Rec("moveUp", {1}, 10), Rec("placeLeftOf", {1, 3}, 62),
                                         Rec("moveLeft", {3}, 80), Rec("moveUp", {2}, 101),
                                         Rec("placeLeftOf", {2, 3}, 128)};
  again[1].runner_up = "placeRightOf(1,4)";
  again[1].margin = 7;
  ASSERT_TRUE(d.UpdateRecognition(again).ok());

  ASSERT_EQ(d.steps().size(), 6u) << Describe(d);
  EXPECT_EQ(d.Find(right1), nullptr) << "untouched and gone from the new reading";
  const TaskStep* p1 = d.Find(place1);
  ASSERT_NE(p1, nullptr);
  EXPECT_EQ(p1->action.ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(p1->review, ReviewState::kPending);
  EXPECT_EQ(p1->revised_from.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(p1->provenance.begin_frame, 62);
  EXPECT_EQ(p1->provenance.runner_up, "placeRightOf(1,4)");
  EXPECT_EQ(p1->provenance.margin, 7);
  const TaskStep* p2 = d.Find(place2);
  EXPECT_EQ(p2->action.ToString(), "placeRightOf(2,4)") << "confirmed: the teacher's word stands";
  EXPECT_EQ(p2->recognized_action.ToString(), "placeLeftOf(2,3)") << "the disagreement shows";
  EXPECT_EQ(p2->review, ReviewState::kConfirmed);
  EXPECT_EQ(d.Find(up1)->review, ReviewState::kConfirmed);
  EXPECT_TRUE(d.Find(up1)->revised_from.name.empty());
  EXPECT_EQ(d.Find(up2)->provenance.begin_frame, 101);
  // The new action sits in frame order, pending, with a fresh id.
  EXPECT_EQ(d.steps()[2].action.ToString(), "moveLeft(3)");
  EXPECT_TRUE(d.steps()[2].added_by_revision);
  EXPECT_EQ(d.steps()[2].review, ReviewState::kPending);
  EXPECT_GT(d.steps()[2].id, inserted);
  EXPECT_EQ(d.steps()[5].id, inserted) << "the teacher's insertion is kept where it was";

  // Undo takes the re-decision back; the same journal rebuilds the same draft.
  const std::string after = Describe(d);
  ASSERT_TRUE(d.Undo().ok());
  ASSERT_NE(d.Find(right1), nullptr);
  EXPECT_EQ(d.Find(place1)->action.ToString(), "placeRightOf(1,4)");
  ASSERT_TRUE(d.Redo().ok());
  EXPECT_EQ(Describe(d), after);
  TaskDraft replayed;
  ASSERT_TRUE(TaskDraft::Replay(d, d.edit_log(), &replayed).ok());
  EXPECT_EQ(Describe(replayed), after);

  std::vector<int> removed;
  std::vector<RegistrationEvent> added;
  ASSERT_TRUE(d.Register(3, 90).ok());
  d.RegistrationCorrections(&removed, &added);
  EXPECT_EQ(removed, std::vector<int>({4}));
  ASSERT_EQ(added.size(), 1u);
  EXPECT_EQ(added[0].block, 3);
  EXPECT_EQ(added[0].frame, 90);
}

TEST(TaskDraft, RecognitionUpdateDoesNotBringBackADeletedStep) {
  TaskDraft d = Task1Draft();
  const int left = d.steps()[1].id;
  ASSERT_TRUE(d.Delete(left).ok());
  // The same reading again, the deleted moveLeft(1) with it (frames moved
  // a little), and the place re-decided.
  ASSERT_TRUE(d.UpdateRecognition({Rec("moveUp", {1}, 10), Rec("moveLeft", {1}, 32), Rec("moveDown", {1}, 60),
                                   Rec("placeLeftOf", {1, 3}, 80)})
                  .ok());
  EXPECT_EQ(d.steps().size(), 3u) << Describe(d);
  EXPECT_EQ(d.Find(left), nullptr);
  for (const TaskStep& s : d.steps()) EXPECT_NE(s.action.ToString(), "moveLeft(1)");
  EXPECT_EQ(d.steps()[2].action.ToString(), "placeLeftOf(1,3)");
  // Undoing the deletion and the re-decision brings the step back.
  ASSERT_TRUE(d.Undo().ok());
  ASSERT_TRUE(d.Undo().ok());
  ASSERT_NE(d.Find(left), nullptr);
}

TEST(TaskDraft, RecognitionUpdateRefusesABadAction) {
  TaskDraft d = Task1Draft();
  const std::string before = Describe(d);
  Status s = d.UpdateRecognition({Rec("placeLeftOf", {1, 1}, 10)});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("recognition: action 0"), std::string::npos) << s.message();
  RecognizedAction backwards = Rec("moveUp", {1}, 10);
  backwards.end_frame = 5;
  EXPECT_FALSE(d.UpdateRecognition({backwards}).ok());
  EXPECT_EQ(Describe(d), before);
  EXPECT_FALSE(d.CanUndo());
}

TEST(TaskDraft, RegistrationConfirmIsAnEdit) {
  TaskDraft d = Task1Draft();
  EXPECT_FALSE(d.ConfirmRegistration(2).ok());
  ASSERT_TRUE(d.ConfirmRegistration(4).ok());
  EXPECT_TRUE(d.registrations()[0].confirmed);
  ASSERT_TRUE(d.Undo().ok());
  EXPECT_FALSE(d.registrations()[0].confirmed);
}

}  // namespace
}  // namespace heed
