// RecognizeSource over a hand-made source (engine/pipeline/recognize_source.h):
// a source that fails is the run's status, with the frames seen before it.
#include "engine/pipeline/recognize_source.h"

#include <gtest/gtest.h>

#include "tests/support/tiny_desk.h"

namespace heed {
namespace {

// Black frames, then a failure (a camera unplugged) or a clean end.
class FailingAfter : public FrameSource {
 public:
  FailingAfter(int frames, bool fail_at_end, bool fail_at_open = false)
      : frames_(frames), fail_at_end_(fail_at_end) {
    if (fail_at_open) status_ = {SourceState::kError, "cannot open /dev/video7"};
  }
  bool Next(StereoFrame* frame) override {
    if (!status_.streaming()) return false;
    if (delivered_ == frames_) {
      status_ = fail_at_end_ ? SourceStatus{SourceState::kError,
                                            "no frame after frame " + std::to_string(delivered_ - 1)}
                             : SourceStatus{SourceState::kEndOfStream, "end of the recording"};
      return false;
    }
    *frame = testing::BlackFrame(delivered_++);
    return true;
  }
  SourceStatus status() const override { return status_; }
  std::string description() const override { return "camera pair /dev/video6,/dev/video7"; }
  double fps() const override { return 30; }

 private:
  int frames_;
  bool fail_at_end_;
  int delivered_ = 0;
  SourceStatus status_;
};

PipelineOptions Options() {
  PipelineOptions options;
  options.keep_saliency = false;
  options.parallel = false;
  return options;
}

TEST(RecognizeSource, ASourceThatFailsMidwayIsTheStatusWithTheFramesSeenBeforeIt) {
  FailingAfter source(12, /*fail_at_end=*/true);
  const SourceRecognition r = RecognizeSource(&source, testing::TinyDeskLayout(), Options());
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.message(), "camera pair /dev/video6,/dev/video7: no frame after frame 11");
  EXPECT_EQ(r.summary.frames, 12);
}

TEST(RecognizeSource, ACleanEndIsOk) {
  FailingAfter source(12, /*fail_at_end=*/false);
  const SourceRecognition r = RecognizeSource(&source, testing::TinyDeskLayout(), Options());
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.summary.frames, 12);
  EXPECT_TRUE(r.summary.actions.empty());
}

TEST(RecognizeSource, ASourceThatDidNotOpenRunsNoFrame) {
  FailingAfter source(12, /*fail_at_end=*/false, /*fail_at_open=*/true);
  int seen = 0;
  const SourceRecognition r = RecognizeSource(&source, testing::TinyDeskLayout(), Options(),
                                              [&seen](const FrameResult&) { return ++seen > 0; });
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.message(), "camera pair /dev/video6,/dev/video7: cannot open /dev/video7");
  EXPECT_EQ(seen, 0);
  EXPECT_EQ(r.summary.frames, 0);
}

TEST(RecognizeSource, OnFrameStoppingEarlyIsOk) {
  FailingAfter source(12, /*fail_at_end=*/true);
  const SourceRecognition r = RecognizeSource(&source, testing::TinyDeskLayout(), Options(),
                                              [](const FrameResult& f) { return f.frame < 4; });
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.summary.frames, 5);
}

}  // namespace
}  // namespace heed
