// What recognition says when it cannot see (engine/pipeline/sight_monitor.h):
// fed hand-made frames and world states, no rendering.
#include "engine/pipeline/sight_monitor.h"

#include <gtest/gtest.h>

#include "tests/support/tiny_desk.h"

namespace heed {
namespace {

using testing::BlackFrame;

DeskLayout Layout() { return testing::TinyDeskLayout(); }

WorldState World(int i, bool left_pose, bool right_pose, int seen_by) {
  WorldState w;
  w.frame = i;
  w.t_s = i / 30.0;
  w.camera_pose_valid = {left_pose, right_pose};
  TrackedBlock b;
  b.id = 1;
  b.seen_by = seen_by;
  b.ever_seen = seen_by > 0;
  w.blocks.push_back(b);
  return w;
}

bool AnyHas(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines) {
    if (l.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(SightMonitor, NeitherCameraSeeingTheTableIsNothingTracked) {
  SightMonitor sight(Layout());
  std::vector<std::string> during;
  for (int i = 0; i < 90; ++i) {
    for (const auto& l : sight.Update(BlackFrame(i), World(i, false, false, 0))) during.push_back(l);
  }
  EXPECT_TRUE(AnyHas(during, "no table pose since frame 0 (2.0 s): neither camera sees the table markers"))
      << (during.empty() ? "no warning" : during[0]);
  const std::vector<std::string> end = sight.Finish();
  EXPECT_TRUE(
      AnyHas(end, "nothing could be tracked: neither camera saw the table markers in any of the 90 frames"));
  EXPECT_TRUE(sight.nothing_tracked());
  EXPECT_EQ(sight.warnings().size(), 2u);
}

TEST(SightMonitor, ACameraWithoutTablePoseIsSaidToBeDroppedFromFusion) {
  SightMonitor sight(Layout());
  std::vector<std::string> lines;
  for (int i = 0; i < 120; ++i) {
    const bool left = i < 10 || i >= 100;
    for (const auto& l : sight.Update(BlackFrame(i), World(i, left, true, 1))) lines.push_back(l);
  }
  EXPECT_TRUE(AnyHas(lines, "left camera: no table pose since frame 10 (2.0 s)")) << lines.size();
  EXPECT_TRUE(AnyHas(lines, "tracked from the right camera alone"));
  EXPECT_TRUE(AnyHas(lines, "left camera: table pose again at frame 100"));
  sight.Finish();
  EXPECT_FALSE(sight.nothing_tracked());
  EXPECT_EQ(sight.warnings().size(), 1u);  // the "again" line is not a warning
}

TEST(SightMonitor, ShortLossesAreAHandOverTheMarkersNotAWarning) {
  SightMonitor sight(Layout());
  for (int i = 0; i < 300; ++i) {
    const bool hidden = i % 50 < 40 && i % 50 >= 10;  // 1 s out of every 1.7 s
    EXPECT_TRUE(sight.Update(BlackFrame(i), World(i, !hidden, true, 2)).empty()) << "frame " << i;
  }
  EXPECT_TRUE(sight.Finish().empty());
  EXPECT_FALSE(sight.nothing_tracked());
}

TEST(SightMonitor, ACalibrationForAnotherImageSizeIsSaidOnce) {
  SightMonitor sight(Layout());
  const std::vector<std::string> first = sight.Update(BlackFrame(0, 640, 480), World(0, true, true, 2));
  ASSERT_EQ(first.size(), 2u);
  EXPECT_NE(first[0].find("left camera: its frames are 640x480 but its calibration is for 64x48"),
            std::string::npos)
      << first[0];
  EXPECT_TRUE(sight.Update(BlackFrame(1, 640, 480), World(1, true, true, 2)).empty());
}

TEST(SightMonitor, PosesButNoBlockEverSeenIsNothingTracked) {
  SightMonitor sight(Layout());
  for (int i = 0; i < 30; ++i) sight.Update(BlackFrame(i), World(i, true, true, 0));
  EXPECT_TRUE(AnyHas(sight.Finish(), "no block's tag was seen in any of the 30 frames"));
  EXPECT_TRUE(sight.nothing_tracked());
  SightMonitor none(Layout());
  EXPECT_TRUE(AnyHas(none.Finish(), "the source gave no frames"));
  EXPECT_TRUE(none.nothing_tracked());
}

}  // namespace
}  // namespace heed
