#include "ui/pipeline_runner.h"

#include <gtest/gtest.h>
#include <QSignalSpy>

namespace heed::ui {
namespace {

const std::string kTask1 = std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json";

TEST(PipelineRunner, KeepsEveryFrameUpToTheLastAndShowsAnyAgain) {
  PipelineRunner runner;
  QSignalSpy stopped(&runner, &PipelineRunner::Stopped);
  QSignalSpy failed(&runner, &PipelineRunner::Failed);
  RunnerOptions options;
  options.last_frame = 12;
  runner.Start(ScenarioOpener(kTask1), options);
  ASSERT_TRUE(stopped.wait(120000)) << "the worker did not stop at its last frame";
  EXPECT_EQ(failed.count(), 0);
  EXPECT_FALSE(runner.running());
  EXPECT_FALSE(runner.finished());  // stopped, not finished: no summary
  EXPECT_EQ(runner.frame_count(), 13);
  EXPECT_EQ(runner.name(), "task1-example");
  ASSERT_NE(runner.Latest(), nullptr);
  EXPECT_EQ(runner.Latest()->frame, 12);

  // An older frame comes back with its images and saliency decoded.
  const auto old = runner.At(5);
  ASSERT_NE(old, nullptr);
  EXPECT_EQ(old->frame, 5);
  for (int c = 0; c < 2; ++c) {
    ASSERT_FALSE(old->image[c].empty());
    EXPECT_EQ(old->image[c].cols, 640);
    EXPECT_EQ(old->image[c].type(), CV_8UC3);
    ASSERT_FALSE(old->saliency[c].empty());
    EXPECT_EQ(old->saliency[c].type(), CV_32F);
  }
  // JPEG keeps the picture: close to the newest frame's own pixels where
  // the scene is still (frame 5 and 12 differ only where the hand is).
  EXPECT_LT(cv::norm(old->image[0], runner.Latest()->image[0], cv::NORM_L1) / old->image[0].total(), 30.0);
  EXPECT_EQ(runner.At(13), nullptr);
  EXPECT_EQ(runner.At(-1), nullptr);

  // Every frame is taken once, without images; RecordedFrames for the
  // re-decision are kept in step.
  const auto frames = runner.TakeNewFrames();
  ASSERT_EQ(frames.size(), 13u);
  EXPECT_EQ(frames.front()->frame, 0);
  EXPECT_TRUE(frames.back()->image[0].empty());
  EXPECT_TRUE(runner.TakeNewFrames().empty());
  EXPECT_EQ(runner.Recorded().size(), 13u);
  EXPECT_GT(runner.memory_bytes(), 0u);
  // Far less than the raw pairs (13 x 2 x 640x480x3 bytes = 24 MB).
  EXPECT_LT(runner.memory_bytes(), 13u * 2 * 640 * 480 * 3 / 4);
}

TEST(PipelineRunner, ASourceThatDoesNotOpenIsAMessageNotAnException) {
  PipelineRunner runner;
  QSignalSpy failed(&runner, &PipelineRunner::Failed);
  runner.Start(ScenarioOpener("/nonexistent/scenario.json"), RunnerOptions{});
  ASSERT_TRUE(failed.wait(30000));
  const QString message = failed.front().front().toString();
  EXPECT_TRUE(message.contains("/nonexistent/scenario.json")) << message.toStdString();
  EXPECT_FALSE(runner.running());
  EXPECT_EQ(runner.frame_count(), 0);
}

TEST(PipelineRunner, AnOpenerThatThrowsIsReportedToo) {
  PipelineRunner runner;
  QSignalSpy failed(&runner, &PipelineRunner::Failed);
  runner.Start([](RunnerSource*) -> Status { throw std::runtime_error("camera gone"); }, RunnerOptions{});
  ASSERT_TRUE(failed.wait(30000));
  EXPECT_EQ(failed.front().front().toString(), "camera gone");
}

TEST(RunnerOptions, CheckNamesTheField) {
  RunnerOptions options;
  std::string why;
  EXPECT_TRUE(options.Check(&why));
  options.jpeg_quality = 0;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("jpeg_quality"), std::string::npos);
  options = RunnerOptions{};
  options.last_frame = -4;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("last_frame"), std::string::npos);
}

}  // namespace
}  // namespace heed::ui
