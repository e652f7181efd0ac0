// What a consensus reads (recognitions, review folders) and writes (its
// JSON, its text, a task script with each step's agreement).
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/consensus/consensus.h"
#include "engine/consensus/consensus_export.h"
#include "engine/consensus/consensus_json.h"
#include "engine/consensus/demonstration_reader.h"
#include "engine/task/review_folder.h"

namespace heed {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "heed_consensus_" + name + "_" + std::to_string(::getpid());
}

// A recognition as `heed recognize --json` writes it: task 1's first block,
// its place asked about (Fig. 5(d)), and block 4 registered.
nlohmann::json Recognition(const std::string& place) {
  nlohmann::json j;
  j["actions"] = nlohmann::json::array();
  const std::vector<std::pair<std::string, std::vector<int>>> steps = {
      {"moveUp", {1}}, {"moveLeft", {1}}, {"moveDown", {1}}};
  int frame = 10;
  for (const auto& [name, args] : steps) {
    j["actions"].push_back({{"name", name},
                            {"args", args},
                            {"begin", frame},
                            {"end", frame + 20},
                            {"lead", frame + 5},
                            {"confidence", 60},
                            {"conf_ratio", 1.5},
                            {"runner_up", "moveUp(4)"},
                            {"margin", 40},
                            {"implied", false}});
    frame += 30;
  }
  TaskAction p;
  EXPECT_TRUE(ParseAction(place, &p).ok());
  j["actions"].push_back({{"name", p.name},
                          {"args", p.args},
                          {"begin", 100},
                          {"end", 130},
                          {"lead", 110},
                          {"confidence", 40},
                          {"conf_ratio", 1.1},
                          {"runner_up", "placeLeftOf(1,3)"},
                          {"margin", 2},
                          {"implied", false}});
  j["registered"] = {4};
  j["registrations"] = {{{"block", 4}, {"frame", 30}, {"t", 1.0}}};
  j["frames"] = 200;
  j["questions"] = {{{"kind", "place"},
                     {"frames", {100, 130}},
                     {"step", 3},
                     {"readings", {place, "placeLeftOf(1,3)"}},
                     {"why", "close"}}};
  // A key a later writer adds (warnings) is ignored.
  j["warnings"] = {"camera right: 3 frames missing"};
  return j;
}

TEST(DemonstrationReader, ReadsARecognitionWithItsEvidenceAndDoubts) {
  Demonstration d;
  const Status s = DemonstrationFromRecognitionJson(Recognition("placeRightOf(1,4)").dump(), "rec.json", &d);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(d.file, "rec.json");
  EXPECT_EQ(d.kind, "recognition");
  ASSERT_EQ(d.steps.size(), 4u);
  EXPECT_EQ(d.steps[1].margin, 40);
  EXPECT_EQ(d.steps[1].runner_up, "moveUp(4)");
  EXPECT_EQ(d.steps[1].begin_frame, 40);
  EXPECT_FALSE(d.steps[1].doubted);
  EXPECT_TRUE(d.steps[3].doubted);  // the place question
  ASSERT_EQ(d.registrations.size(), 1u);
  EXPECT_EQ(d.registrations[0].block, 4);
  EXPECT_EQ(d.registrations[0].frame, 30);
}

TEST(DemonstrationReader, RefusesWhatIsNotARecognitionNamingTheFile) {
  const std::string task = TempPath("task.json");
  std::ofstream(task) << "{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[]}\n";
  Demonstration d;
  Status s = ReadDemonstration(task, &d);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(task + ": actions"), std::string::npos) << s.message();
  const std::string garbage = TempPath("garbage.json");
  std::ofstream(garbage) << "moveUp(1)\n";
  s = ReadDemonstration(garbage, &d);
  EXPECT_NE(s.message().find(garbage + ": not valid JSON"), std::string::npos) << s.message();
  s = ReadDemonstration(TempPath("missing.json"), &d);
  EXPECT_NE(s.message().find(TempPath("missing.json") + ": cannot open"), std::string::npos) << s.message();
  const std::string dir = TempPath("plain-dir");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  s = ReadDemonstration(dir, &d);
  EXPECT_NE(s.message().find(dir + ": a folder that is neither a review"), std::string::npos) << s.message();
}

TEST(DemonstrationReader, AReviewFolderIsTheDraftAsTheTeacherLeftIt) {
  const std::string dir = TempPath("review");
  ASSERT_EQ(std::system(("rm -rf " + dir).c_str()), 0);
  ReviewInfo info;
  info.source_spec = "scenario.json";
  ReviewFolder folder;
  TaskDraft draft;
  ASSERT_TRUE(ReviewFolder::Create(dir, info, Recognition("placeRightOf(1,4)"), &folder, &draft).ok());
  TaskEdit confirm;
  confirm.kind = EditKind::kConfirm;
  confirm.step_id = 4;  // the teacher answered the place question
  ASSERT_TRUE(folder.Apply(confirm, &draft).ok());
  TaskEdit reject;
  reject.kind = EditKind::kReject;
  reject.step_id = 2;
  ASSERT_TRUE(folder.Apply(reject, &draft).ok());
  Demonstration d;
  const Status s = ReadDemonstration(dir, &d);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(d.kind, "review");
  EXPECT_EQ(d.source, "scenario.json");
  ASSERT_EQ(d.steps.size(), 3u);  // the rejected moveLeft(1) left out
  EXPECT_EQ(d.steps[1].action.ToString(), "moveDown(1)");
  EXPECT_TRUE(d.steps[2].vouched);
  EXPECT_FALSE(d.steps[2].doubted);
}

Consensus ThreeWithOneConfused() {
  std::vector<Demonstration> demos(3);
  const char* places[] = {"placeRightOf(1,4)", "placeLeftOf(1,3)", "placeRightOf(1,4)"};
  for (int i = 0; i < 3; ++i) {
    const Status s = DemonstrationFromRecognitionJson(Recognition(places[i]).dump(),
                                                      "d" + std::to_string(i + 1) + ".json", &demos[i]);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  Consensus c;
  const Status s = BuildConsensus(demos, {}, &c);
  EXPECT_TRUE(s.ok()) << s.message();
  return c;
}

TEST(ConsensusJson, RoundTripsAndSaysEachStepsAgreement) {
  const Consensus c = ThreeWithOneConfused();
  ASSERT_EQ(c.steps.size(), 4u);
  EXPECT_EQ(c.steps[3].agreement, 2);
  const std::string json = ConsensusToJson(c);
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["format"], "heed-consensus/1");
  EXPECT_EQ(j["script"][3], "placeRightOf(1,4)");
  EXPECT_EQ(j["steps"][3]["agreement"], 2);
  EXPECT_EQ(j["steps"][3]["of"], 3);
  EXPECT_EQ(j["steps"][3]["sources"][0]["demonstration"], 0);
  EXPECT_EQ(j["steps"][3]["sources"][0]["confidence"], 40);
  EXPECT_EQ(j["registered"], nlohmann::json({4}));
  Consensus back;
  const Status s = ParseConsensusJson(json, "c.json", &back);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(ConsensusToJson(back), json);
  EXPECT_NE(ConsensusToText(c).find("placeRightOf(1,4)    2 of 3   (demonstration 2: placeLeftOf(1,3))"),
            std::string::npos)
      << ConsensusToText(c);
}

TEST(ConsensusJson, RefusesAMalformedFileNamingThePath) {
  Consensus c;
  nlohmann::json j = nlohmann::json::parse(ConsensusToJson(ThreeWithOneConfused()));
  j["steps"][2]["agreement"] = 5;
  Status s = ParseConsensusJson(j.dump(), "c.json", &c);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("c.json: steps[2].agreement: expected an integer 1..3, got 5"),
            std::string::npos)
      << s.message();
  s = ParseConsensusJson("{\"format\":\"heed-task/1\"}", "t.json", &c);
  EXPECT_NE(s.message().find("t.json: format: expected \"heed-consensus/1\""), std::string::npos)
      << s.message();
}

TEST(ConsensusExport, TheTaskScriptCarriesEachStepsAgreement) {
  const Consensus c = ThreeWithOneConfused();
  TaskDesk desk;
  for (int id : {1, 3, 4}) {
    DeskBlock b;
    b.id = id;
    b.size_m = 0.06;
    desk.blocks.push_back(b);
  }
  ApprovedTask task;
  const Status s = ExportConsensus(c, "task1", desk, Approval{"test", "2026-12-21T00:00:00Z"}, &task);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(task.records.size(), 4u);
  EXPECT_EQ(task.registered, std::vector<int>{4});
  const std::string json = TaskScriptToJson(task);
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["steps"][3]["agreement"], nlohmann::json({{"agree", 2}, {"of", 3}}));
  EXPECT_EQ(j["steps"][0]["agreement"], nlohmann::json({{"agree", 3}, {"of", 3}}));
  const TaskScriptResult back = ParseTaskScriptJson(json, "task.json");
  ASSERT_TRUE(back.status.ok()) << back.status.message();
  EXPECT_EQ(back.task.records[3].agreement, 2);
  EXPECT_EQ(back.task.records[3].agreement_of, 3);
  // A script of one demonstration has none, and writes none.
  task.records[0].agreement = task.records[0].agreement_of = 0;
  EXPECT_FALSE(nlohmann::json::parse(TaskScriptToJson(task))["steps"][0].contains("agreement"));
  // A malformed agreement is refused with its path.
  nlohmann::json bad = j;
  bad["steps"][1]["agreement"] = {{"agree", 4}, {"of", 3}};
  const TaskScriptResult refused = ParseTaskScriptJson(bad.dump(), "task.json");
  EXPECT_NE(refused.status.message().find("task.json: steps[1].agreement.agree: expected at most 3"),
            std::string::npos)
      << refused.status.message();
}

}  // namespace
}  // namespace heed
