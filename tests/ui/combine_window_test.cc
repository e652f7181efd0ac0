// Several demonstrations, one task, in the teaching station (issue 27): a
// scenario demonstrated again (its next repetition, another seed), the
// day's demonstrations of it combined into one review with each step's
// agreement, a question where they disagree, each step leading to the
// frames of the demonstrations it came from, and the export carrying each
// step's agreement. A quick lift and set-down (226 frames) on the offscreen
// platform; every wait ends on what the window does, never on the time.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <QTreeWidget>
#include <nlohmann/json.hpp>

#include "engine/consensus/consensus.h"
#include "tests/support/quick_lift.h"
#include "tests/support/temp_dir.h"
#include "ui/main_window.h"
#include "ui/review_panel.h"
#include "ui/transport.h"

namespace heed::ui {
namespace {

namespace fs = std::filesystem;

constexpr int kPatienceMs = 20 * 60 * 1000;
constexpr int kAgreementColumn = 7;

// The quick lift of block 1 (tests/support/quick_lift.h), written to `dir`.
std::string WriteQuickLift(const fs::path& dir) {
  const nlohmann::json j = testing::QuickLiftScenarioJson();
  const std::string path = (dir / "task1-lift.json").string();
  std::ofstream(path) << j.dump(2);
  return path;
}

MainWindowOptions Options(const fs::path& root) {
  MainWindowOptions o;
  o.use_settings = false;
  o.message_boxes = false;
  o.reviews_root = (root / "reviews").string();
  o.sessions_root = (root / "sessions").string();
  o.record_sessions = true;
  return o;
}

TEST(CombineWindow, ATaskDemonstratedAgainIsCombinedWithItsAgreementAndExported) {
  const fs::path root = testing::FreshTempDir("combine_window");
  const std::string task = WriteQuickLift(root);
  MainWindow window(Options(root));
  // HEED_SCREENSHOT_DIR: the combined review as the teacher sees it
  // (docs/teaching-station.md's picture).
  const char* screenshots = std::getenv("HEED_SCREENSHOT_DIR");
  if (screenshots) {
    window.resize(1600, 900);
    window.show();
  }
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  QPushButton* again = window.transport()->again_button();
  QPushButton* combine = window.transport()->combine_button();

  // The first demonstration: nothing to combine it with yet.
  ASSERT_TRUE(window.OpenSource(task));
  ASSERT_TRUE(ended.wait(kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  ASSERT_TRUE(window.review_session()->reviewing());
  ASSERT_FALSE(window.review_session()->draft().steps().empty()) << "nothing recognised";
  EXPECT_FALSE(again->isHidden());
  EXPECT_TRUE(combine->isHidden()) << "one demonstration of the task";
  EXPECT_FALSE(window.Combine());
  EXPECT_TRUE(window.last_error().contains("1 demonstration")) << window.last_error().toStdString();

  // Demonstrate again: the scenario's next repetition, another seed.
  ended.clear();
  QTest::mouseClick(again, Qt::LeftButton);
  ASSERT_TRUE(ended.wait(kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(window.runner()->name(), "task1-lift-r2");
  ASSERT_EQ(window.demonstrations().size(), 2u);
  EXPECT_EQ(window.demonstrations()[0].task, task);
  EXPECT_EQ(window.demonstrations()[1].task, task);
  EXPECT_NE(window.demonstrations()[0].review_dir, window.demonstrations()[1].review_dir);
  {
    // The repetition is a file of its own, so its review reopens.
    const std::string repeated = window.review_folder()->info().source_spec;
    EXPECT_EQ(fs::path(repeated).parent_path(), root / "reviews" / "repetitions");
    std::ifstream in(repeated);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["seed"].get<int>(), 2);  // the example's seed is 1
    EXPECT_EQ(j["script"].size(), 4u);
  }
  // The teacher reads the second demonstration's first step otherwise:
  // the two now disagree there.
  ReviewSession* review = window.review_session();
  ASSERT_FALSE(review->draft().steps().empty());
  const TaskAction first = review->draft().steps().front().action;
  TaskEdit relabel;
  relabel.kind = EditKind::kRelabel;
  relabel.step_id = review->draft().steps().front().id;
  relabel.action = TaskAction{"moveLeft", {1}};
  ASSERT_TRUE(review->Apply("Relabel", {relabel}).ok());
  const size_t second_steps = review->draft().steps().size();

  // Combine: the vote, reviewed.
  ASSERT_FALSE(combine->isHidden());
  EXPECT_EQ(combine->text(), "Combine 2");
  QTest::mouseClick(combine, Qt::LeftButton);
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  const Consensus* consensus = window.consensus();
  ASSERT_NE(consensus, nullptr);
  ASSERT_EQ(consensus->demonstrations.size(), 2u);
  ASSERT_TRUE(review->reviewing());
  const std::vector<TaskStep>& steps = review->draft().steps();
  ASSERT_EQ(steps.size(), consensus->steps.size());
  ASSERT_GE(steps.size(), second_steps);
  // The disagreement is a question beside its step, never a silent pick.
  bool asked = false;
  for (const auto& q : review->questions()) {
    if (q.step_id == steps.front().id && !q.answered) {
      asked = true;
      EXPECT_EQ(q.question.kind, "split");
      ASSERT_EQ(q.question.readings.size(), 2u);
    }
  }
  EXPECT_TRUE(asked) << "no question where the demonstrations disagree";
  // The agreement column: 1 of 2 where they disagree, 2 of 2 elsewhere.
  auto* list = window.review_panel()->findChild<QTreeWidget*>("review_steps");
  ASSERT_NE(list, nullptr);
  EXPECT_FALSE(list->isColumnHidden(kAgreementColumn));
  EXPECT_EQ(list->topLevelItem(0)->text(kAgreementColumn), "1 of 2");
  for (int row = 1; row < list->topLevelItemCount(); ++row) {
    EXPECT_EQ(list->topLevelItem(row)->text(kAgreementColumn), "2 of 2") << "step " << row + 1;
  }
  EXPECT_TRUE(list->topLevelItem(0)->text(0).contains("?"));
  if (screenshots) {
    list->expandAll();
    window.grab().save(QString::fromUtf8(screenshots) + "/combine.png");
    list->collapseAll();
  }
  EXPECT_NE(list->topLevelItem(0)->background(kAgreementColumn).color(),
            list->topLevelItem(1)->background(kAgreementColumn).color());
  // Both demonstrations' readings of the first step, each leading to its frames.
  QTreeWidgetItem* step = list->topLevelItem(0);
  ASSERT_EQ(step->childCount(), 2);
  EXPECT_TRUE(step->child(1)->text(1).startsWith("demonstration 2: step 1"))
      << step->child(1)->text(1).toStdString();
  EXPECT_TRUE(step->child(0)->text(1).contains("read " + QString::fromStdString(first.ToString())) ||
              step->child(1)->text(1).contains("read moveLeft(1)"));
  ended.clear();
  list->setCurrentItem(step->child(1));
  EXPECT_EQ(window.combined_source_on_screen(), 1);
  ASSERT_TRUE(ended.wait(kPatienceMs)) << "the second demonstration's frames were not shown";
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(window.session_dir(), std::string()) << "showing a demonstration records nothing";
  EXPECT_EQ(window.runner()->name(), fs::path(window.demonstrations()[1].session_dir).filename().string());
  int source_frame = -1;
  for (const auto* readings : {&consensus->steps.front().sources, &consensus->steps.front().others}) {
    for (const ConsensusSource& s : *readings)
      source_frame = s.demonstration == 1 ? s.begin_frame : source_frame;
  }
  ASSERT_GE(source_frame, 0);
  EXPECT_EQ(window.frame_on_screen(), source_frame);
  // The combined review is still the one on screen.
  EXPECT_EQ(window.consensus(), consensus);
  EXPECT_EQ(review->draft().steps().size(), consensus->steps.size());

  // Answered (the first demonstration's reading), the rest confirmed,
  // exported: every step carries its agreement.
  for (size_t q = 0; q < review->questions().size(); ++q) {
    if (!review->questions()[q].answered) {
      ASSERT_TRUE(review->Answer(static_cast<int>(q), 0).ok());
    }
  }
  for (const Attention& at : review->NeedingAttention()) {
    TaskEdit confirm;
    confirm.kind = EditKind::kConfirm;
    confirm.step_id = at.step_id;
    if (at.step_id >= 0) {
      ASSERT_TRUE(review->Apply("Confirm", {confirm}).ok());
    }
  }
  const ReviewResult rest = review->ConfirmRemaining();
  ASSERT_TRUE(rest.ok() || rest.status.code == ReviewCode::kNothingPending) << rest.status.message;
  const std::string out = (root / "combined").string();
  const Status exported = window.ExportChosen([&] { return out; });
  ASSERT_TRUE(exported.ok()) << exported.message();
  std::ifstream in(out + ".json");
  const nlohmann::json script = nlohmann::json::parse(in);
  ASSERT_TRUE(script.contains("steps")) << script.dump(1);
  ASSERT_EQ(script["steps"].size(), steps.size());
  for (size_t i = 0; i < script["steps"].size(); ++i) {
    const nlohmann::json& s = script["steps"][i];
    ASSERT_TRUE(s.contains("agreement")) << s.dump();
    EXPECT_EQ(s["agreement"]["of"].get<int>(), 2);
    EXPECT_EQ(s["agreement"]["agree"].get<int>(), i == 0 ? 1 : 2) << s.dump();
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace heed::ui
