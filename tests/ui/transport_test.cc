#include "ui/transport.h"

#include <gtest/gtest.h>
#include <QSignalSpy>
#include <QTest>

namespace heed::ui {
namespace {

TEST(Transport, SeeksOnlyWithinTheProcessedFrames) {
  Transport transport;
  QSignalSpy changed(&transport, &Transport::FrameChanged);
  transport.SetPlaying(false);
  transport.SetAvailable(0, 40);
  EXPECT_EQ(transport.frame(), 0);  // the first frame shows once there is one
  transport.Seek(25);
  EXPECT_EQ(transport.frame(), 25);
  transport.Seek(100);
  EXPECT_EQ(transport.frame(), 40);
  transport.Seek(-3);
  EXPECT_EQ(transport.frame(), 0);
  ASSERT_EQ(changed.count(), 4);
  EXPECT_EQ(changed.back().front().toInt(), 0);
}

TEST(Transport, StepsPauseAndMoveOneFrame) {
  Transport transport;
  transport.SetAvailable(0, 10);
  transport.SetPlaying(true);
  transport.Seek(5);
  transport.StepForward();
  EXPECT_FALSE(transport.playing());
  EXPECT_EQ(transport.frame(), 6);
  transport.StepBack();
  transport.StepBack();
  EXPECT_EQ(transport.frame(), 4);
  transport.ToNewest();
  EXPECT_EQ(transport.frame(), 10);
  transport.ToFirst();
  EXPECT_EQ(transport.frame(), 0);
}

TEST(Transport, PlaybackNeverRunsPastTheNewestFrame) {
  Transport transport;
  transport.SetAvailable(0, 3);
  transport.SetSpeed(4);
  EXPECT_DOUBLE_EQ(transport.speed(), 4);
  transport.SetPlaying(true);
  QTest::qWait(400);  // 4x at 30 fps would be ~48 frames
  EXPECT_EQ(transport.frame(), 3);
  transport.SetAvailable(0, 200);  // more frames processed: playback goes on
  QTest::qWait(300);
  EXPECT_GT(transport.frame(), 3);
}

}  // namespace
}  // namespace heed::ui
