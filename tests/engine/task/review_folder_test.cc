#include "engine/task/review_folder.h"

#include "engine/pipeline/recognition_json.h"
#include "tests/support/temp_dir.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace heed {
namespace {

namespace fs = std::filesystem;

nlohmann::json Recognition() {
  auto action = [](const char* name, std::vector<int> args, int begin) {
    RecognizedAction a;
    a.name = name;
    a.args = std::move(args);
    a.begin_frame = begin;
    a.lead_frame = begin + 5;
    a.end_frame = begin + 20;
    a.peak_confidence = 60;
    a.conf_ratio = 5;
    a.runner_up = "placeLeftOf(1,3)";
    a.margin = 20;
    return RecognizedActionToJson(a);
  };
  return {{"script", {"moveUp(1)", "moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"}},
          {"actions",
           {action("moveUp", {1}, 10), action("moveRight", {1}, 40), action("moveDown", {1}, 80),
            action("placeRightOf", {1, 4}, 100)}},
          {"registered", {4}},
          {"registrations", {{{"block", 4}, {"frame", 30}, {"t", 1.0}}}},
          {"frames", 300}};
}

ReviewInfo Info() {
  ReviewInfo info;
  info.source_spec = "resources/scenarios/task1.json";
  info.name = "task1";
  info.options = {{"alpha", 10}, {"gamma", 0.02}};
  return info;
}

std::string Describe(const TaskDraft& d) {
  std::string out;
  for (const TaskStep& s : d.steps()) {
    out += std::to_string(s.id) + ":" + s.action.ToString() + "/" + ReviewStateName(s.review) + " ";
  }
  for (const Registration& r : d.registrations()) {
    out += "reg" + std::to_string(r.block) + (r.undone ? "u " : " ");
  }
  out += "log" + std::to_string(d.edit_log().size()) + " redo" + std::to_string(d.redo_stack().size());
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void AppendRaw(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out << bytes;
}

TaskEdit Edit(EditKind kind, int step_id = -1) {
  TaskEdit e;
  e.kind = kind;
  e.step_id = step_id;
  return e;
}

TEST(ReviewFolder, CreateWritesTheThreeFilesAndTheOrigin) {
  const std::string dir = testing::FreshTempDir("review_create");
  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(ReviewFolder::IsReviewFolder(dir));
  EXPECT_TRUE(fs::exists(dir + "/recognition.json"));
  EXPECT_EQ(fs::file_size(dir + "/edits.jsonl"), 0u);
  const nlohmann::json info = nlohmann::json::parse(ReadFile(dir + "/review.json"));
  EXPECT_EQ(info["format"], "heed-review/1");
  EXPECT_EQ(info["source"], "resources/scenarios/task1.json");
  EXPECT_EQ(info["name"], "task1");
  EXPECT_EQ(info["options"]["alpha"], 10);
  EXPECT_EQ(info["created"].get<std::string>().size(), 20u);  // 2026-12-15T01:20:07Z
  ASSERT_EQ(draft.steps().size(), 4u);
  EXPECT_EQ(draft.name(), "task1");
  EXPECT_EQ(draft.steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(draft.steps()[3].provenance.runner_up, "placeLeftOf(1,3)");
  EXPECT_EQ(draft.registered(), std::vector<int>({4}));

  // A second Create on the same folder would lose the review: refused.
  ReviewFolder again;
  s = ReviewFolder::Create(dir, Info(), Recognition(), &again, &draft);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("already holds a review"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ReviewFolder, CreateRefusesARecognitionWithoutActions) {
  const std::string dir = testing::FreshTempDir("review_noactions");
  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Create(dir, Info(), {{"frames", 3}}, &folder, &draft);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("actions: missing"), std::string::npos) << s.message();
  EXPECT_FALSE(ReviewFolder::IsReviewFolder(dir));
  nlohmann::json bad = Recognition();
  bad["actions"][2]["args"] = {1, 1};
  bad["actions"][2]["name"] = "placeLeftOf";
  s = ReviewFolder::Create(dir, Info(), bad, &folder, &draft);
  EXPECT_NE(s.message().find("actions[2]"), std::string::npos) << s.message();
  fs::remove_all(dir);
}

TEST(ReviewFolder, ReopenReplaysEveryEditUndoAndRedo) {
  const std::string dir = testing::FreshTempDir("review_reopen");
  std::string expected;
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
    const int up = draft.steps()[0].id, right = draft.steps()[1].id;
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kConfirm, up), &draft).ok());
    TaskEdit relabel = Edit(EditKind::kRelabel, right);
    relabel.action = TaskAction{"moveLeft", {1}};
    ASSERT_TRUE(folder.Apply(relabel, &draft).ok());
    TaskEdit unregister = Edit(EditKind::kUndoRegistration);
    unregister.block = 4;
    ASSERT_TRUE(folder.Apply(unregister, &draft).ok());
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kUndo), &draft).ok());
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kUndo), &draft).ok());
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kRedo), &draft).ok());
    // A refused edit is neither applied nor journalled.
    EXPECT_FALSE(folder.Apply(Edit(EditKind::kConfirm, 99), &draft).ok());
    EXPECT_EQ(folder.journal_lines(), 6);
    expected = Describe(draft);
  }  // the window closed
  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Open(dir, &folder, &draft);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(folder.warnings().empty());
  EXPECT_EQ(folder.info().source_spec, "resources/scenarios/task1.json");
  EXPECT_EQ(folder.info().options["gamma"], 0.02);
  EXPECT_EQ(Describe(draft), expected);
  EXPECT_EQ(draft.steps()[1].action.ToString(), "moveLeft(1)");
  EXPECT_EQ(draft.registered(), std::vector<int>({4})) << "the unregister was undone";
  // The redo stack came back too: redoing brings the unregister back.
  ASSERT_TRUE(draft.CanRedo());
  ASSERT_TRUE(folder.Apply(Edit(EditKind::kRedo), &draft).ok());
  EXPECT_TRUE(draft.registered().empty());
  fs::remove_all(dir);
}

TEST(ReviewFolder, TornLastLineIsDroppedWithAWarningAndCut) {
  const std::string dir = testing::FreshTempDir("review_torn");
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kConfirm, draft.steps()[0].id), &draft).ok());
  }
  AppendRaw(dir + "/edits.jsonl", R"({"kind":"reject","st)");
  {
    ReviewFolder folder;
    TaskDraft draft;
    Status s = ReviewFolder::Open(dir, &folder, &draft);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(folder.warnings().size(), 1u);
    EXPECT_NE(folder.warnings()[0].find("edits.jsonl:2: incomplete last line"), std::string::npos)
        << folder.warnings()[0];
    EXPECT_EQ(draft.edit_log().size(), 1u);
    EXPECT_EQ(draft.steps()[0].review, ReviewState::kConfirmed);
    EXPECT_EQ(draft.steps()[1].review, ReviewState::kPending);
    // The next edit starts its own line.
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kReject, draft.steps()[1].id), &draft).ok());
  }
  ReviewFolder folder;
  TaskDraft draft;
  ASSERT_TRUE(ReviewFolder::Open(dir, &folder, &draft).ok());
  EXPECT_TRUE(folder.warnings().empty());
  EXPECT_EQ(draft.steps()[1].review, ReviewState::kRejected);
  fs::remove_all(dir);
}

// A number beyond a double is nlohmann's out_of_range.406, not a
// parse_error: before the catch took every json::exception it escaped
// ReviewFolder::Open and ended the program (the journal's line is checked in
// BadLineRefusesTheFolderNamingFileAndLine).
TEST(ReviewFolder, ANumberBeyondADoubleInItsJsonFilesIsRefusedNotThrown) {
  const std::string dir = testing::FreshTempDir("review_huge");
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
  }
  for (const char* file : {"review.json", "recognition.json"}) {
    const std::string path = dir + "/" + file;
    const std::string before = ReadFile(path);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        << R"({"format": "heed-review/1", "frames": 1e400})";
    ReviewFolder folder;
    TaskDraft draft;
    Status s;
    ASSERT_NO_THROW(s = ReviewFolder::Open(dir, &folder, &draft)) << file;
    ASSERT_FALSE(s.ok()) << file;
    EXPECT_NE(s.message().find(path + ": not JSON"), std::string::npos) << s.message();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << before;
  }
  ReviewFolder folder;
  TaskDraft draft;
  ASSERT_TRUE(ReviewFolder::Open(dir, &folder, &draft).ok());  // restored, it opens again
  fs::remove_all(dir);
}

TEST(ReviewFolder, BadLineRefusesTheFolderNamingFileAndLine) {
  const std::string dir = testing::FreshTempDir("review_bad");
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
    ASSERT_TRUE(folder.Apply(Edit(EditKind::kConfirm, draft.steps()[0].id), &draft).ok());
  }
  const std::string journal = dir + "/edits.jsonl";
  const std::string good = ReadFile(journal);
  auto open_with = [&](const std::string& tail) {
    std::ofstream(journal, std::ios::binary | std::ios::trunc) << good << tail;
    ReviewFolder folder;
    TaskDraft draft;
    Status s = ReviewFolder::Open(dir, &folder, &draft);
    EXPECT_FALSE(s.ok()) << tail;
    return s.message();
  };
  EXPECT_NE(open_with("garbage\n" + good).find(journal + ":2: not a JSON edit"), std::string::npos);
  // A number beyond a double (out_of_range.406, not a parse_error) escaped
  // the journal reader's catch and ended the program.
  EXPECT_NE(open_with(R"({"kind":"confirm","step":1e400})"
                      "\n")
                .find(journal + ":2: not a JSON edit"),
            std::string::npos);
  EXPECT_NE(open_with(R"({"kind":"confirm"})"
                      "\n")
                .find(journal + ":2: step: missing"),
            std::string::npos);
  EXPECT_NE(open_with(R"({"kind":"delete","step":42})"
                      "\n")
                .find(journal + ":2: does not apply"),
            std::string::npos);
  std::ofstream(dir + "/review.json", std::ios::trunc) << R"({"format":"heed-review/9"})";
  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Open(dir, &folder, &draft);
  EXPECT_NE(s.message().find("review.json: format"), std::string::npos) << s.message();
  s = ReviewFolder::Open(dir + "/nowhere", &folder, &draft);
  EXPECT_NE(s.message().find("not a review folder"), std::string::npos) << s.message();
  fs::remove_all(dir);
}

// The op the child journals at step i: mostly insertions, an undo and a
// redo now and then, so the journal holds every kind of line Append writes.
TaskEdit ChildEdit(int i) {
  if (i % 7 == 5) return Edit(EditKind::kUndo);
  if (i % 7 == 6) return Edit(EditKind::kRedo);
  TaskEdit e = Edit(EditKind::kInsert);
  e.index = 0;
  e.action = TaskAction{i % 2 ? "moveLeft" : "moveUp", {i % 9}};
  return e;
}

TEST(ReviewFolder, SigkilledWriterLosesNoAcknowledgedEdit) {
  const std::string dir = testing::FreshTempDir("review_sigkill");
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
  }
  int acks[2];
  ASSERT_EQ(::pipe(acks), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The reviewing process: one byte down the pipe for each edit whose
    // Append returned, until it is killed.
    ::close(acks[0]);
    ReviewFolder folder;
    TaskDraft draft;
    if (!ReviewFolder::Open(dir, &folder, &draft).ok()) ::_exit(2);
    for (int i = 0; i < 1000000; ++i) {
      if (!folder.Apply(ChildEdit(i), &draft).ok()) ::_exit(3);
      if (::write(acks[1], "x", 1) != 1) ::_exit(4);
    }
    ::_exit(0);
  }
  ::close(acks[1]);
  long acknowledged = 0;
  char buffer[256];
  while (acknowledged < 60) {
    const ssize_t n = ::read(acks[0], buffer, sizeof(buffer));
    ASSERT_GT(n, 0) << "the child stopped before it was killed";
    acknowledged += n;
  }
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  for (ssize_t n; (n = ::read(acks[0], buffer, sizeof(buffer))) > 0;) acknowledged += n;
  ::close(acks[0]);

  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Open(dir, &folder, &draft);
  ASSERT_TRUE(s.ok()) << s.message();
  for (const std::string& w : folder.warnings()) EXPECT_NE(w.find("incomplete last line"), std::string::npos);
  EXPECT_GE(folder.journal_lines(), acknowledged);
  EXPECT_LE(folder.journal_lines(), acknowledged + 1);  // at most one written, not acknowledged
  // The reopened draft is what the child had after exactly those edits.
  TaskDraft expected;
  ReviewFolder unused;
  ASSERT_TRUE(ReviewFolder::Create(testing::FreshTempDir("review_sigkill_expected"), Info(), Recognition(),
                                   &unused, &expected)
                  .ok());
  for (int i = 0; i < folder.journal_lines(); ++i) ASSERT_TRUE(expected.Apply(ChildEdit(i)).ok());
  EXPECT_EQ(Describe(draft), Describe(expected));
  fs::remove_all(dir);
  fs::remove_all(testing::FreshTempDir("review_sigkill_expected"));
}

TEST(ReviewFolder, OriginIsWhatRecognitionSummaryToJsonWrites) {
  // The writer `heed recognize --json` and the window use, not a hand-made
  // copy of its keys.
  RecognizedAction place;
  place.name = "placeRightOf";
  place.args = {1, 4};
  place.begin_frame = 210;
  place.end_frame = 260;
  place.lead_frame = 230;
  place.peak_confidence = 57;
  place.conf_ratio = 1.6;
  place.runner_up = "placeLeftOf(1,3)";
  place.margin = 21;
  RecognizedAction lift = place;
  lift.name = "moveUp";
  lift.args = {1};
  lift.begin_frame = 10;
  lift.implied = true;
  const RecognitionSummary summary =
      SummarizeRecognition({lift, place}, {RegistrationEvent{4, 30, 1.0}}, 400);
  const std::string dir = testing::FreshTempDir("review_summary");
  ReviewFolder folder;
  TaskDraft draft;
  Status s = ReviewFolder::Create(dir, Info(), RecognitionSummaryToJson(summary), &folder, &draft);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(draft.steps().size(), 2u);
  const StepProvenance& p = draft.steps()[1].provenance;
  EXPECT_EQ(draft.steps()[1].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(p.begin_frame, 210);
  EXPECT_EQ(p.end_frame, 260);
  EXPECT_EQ(p.lead_frame, 230);
  EXPECT_EQ(p.peak_confidence, 57);
  EXPECT_EQ(p.conf_ratio, 1.6);
  EXPECT_EQ(p.runner_up, "placeLeftOf(1,3)");
  EXPECT_EQ(p.margin, 21);
  EXPECT_TRUE(draft.steps()[0].provenance.implied);
  ASSERT_EQ(draft.registrations().size(), 1u);
  EXPECT_EQ(draft.registrations()[0].frame, 30);
  EXPECT_EQ(folder.recognition()["frames"], 400);
  fs::remove_all(dir);
}

TEST(ReviewFolder, AReDecisionIsJournalledAndReopensTheSame) {
  const std::string dir = testing::FreshTempDir("review_redecide");
  std::string expected;
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, Info(), Recognition(), &folder, &draft).ok());
    TaskEdit unregister = Edit(EditKind::kUndoRegistration);
    unregister.block = 4;
    ASSERT_TRUE(folder.Apply(unregister, &draft).ok());
    // What RecognizeAgain said without block 4: the place goes the other way.
    TaskEdit again = Edit(EditKind::kRecognition);
    const nlohmann::json recognition = Recognition();
    for (const nlohmann::json& j : recognition["actions"]) {
      RecognizedAction a;
      ASSERT_TRUE(RecognizedActionFromJson(j, "test", &a).ok());
      if (a.name == "placeRightOf") {
        a.name = "placeLeftOf";
        a.args = {1, 3};
      }
      again.recognition.push_back(a);
    }
    ASSERT_TRUE(folder.Apply(again, &draft).ok());
    EXPECT_EQ(draft.steps()[3].action.ToString(), "placeLeftOf(1,3)");
    expected = Describe(draft);
  }
  ReviewFolder folder;
  TaskDraft draft;
  ASSERT_TRUE(ReviewFolder::Open(dir, &folder, &draft).ok());
  EXPECT_EQ(Describe(draft), expected);
  EXPECT_EQ(draft.steps()[3].revised_from.ToString(), "placeRightOf(1,4)");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace heed
