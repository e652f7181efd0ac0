// The desks a demonstration started from and ended on, as perception saw
// them (DeskWatch), from hand-made world states.
#include "engine/perception/perceived_desk.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

TrackedBlock Seen(int id, double x, int cameras = 2) {
  TrackedBlock b;
  b.id = id;
  b.size_m = 0.06;
  b.position_in_world = Eigen::Vector3d(x, 0.1, 0.03);
  b.seen_by = cameras;
  b.ever_seen = true;
  return b;
}

TrackedBlock NeverSeen(int id) {
  TrackedBlock b;
  b.id = id;
  return b;
}

TrackedBlock Hidden(int id, double x) {
  TrackedBlock b = Seen(id, x, 0);
  b.stale = true;
  return b;
}

WorldState World(int frame, std::vector<TrackedBlock> blocks) {
  WorldState w;
  w.frame = frame;
  w.t_s = frame / 30.0;
  w.blocks = std::move(blocks);
  return w;
}

TEST(DeskWatch, StartIsWhereACameraFirstSawEachBlockEndIsTheLastFrame) {
  DeskWatch watch;
  watch.Observe(World(0, {Seen(1, 0.10), NeverSeen(2)}));
  watch.Observe(World(1, {Seen(1, 0.15), Seen(2, -0.20, 1)}));
  watch.Observe(World(2, {Hidden(1, 0.25), Seen(2, -0.21)}));

  ASSERT_EQ(watch.start().blocks.size(), 2u);
  EXPECT_EQ(watch.start().blocks[0].id, 1);
  EXPECT_EQ(watch.start().blocks[0].frame, 0);
  EXPECT_EQ(watch.start().blocks[0].position_in_world.x(), 0.10);
  EXPECT_EQ(watch.start().blocks[1].id, 2);
  EXPECT_EQ(watch.start().blocks[1].frame, 1);  // one camera is a sighting too
  EXPECT_EQ(watch.start().blocks[1].position_in_world.x(), -0.20);

  ASSERT_EQ(watch.end().blocks.size(), 2u);
  EXPECT_EQ(watch.end().Find(1)->position_in_world.x(), 0.25);  // its last known position
  EXPECT_EQ(watch.end().Find(1)->frame, 2);
  EXPECT_EQ(watch.end().Find(2)->position_in_world.x(), -0.21);
}

TEST(DeskWatch, ABlockSeenLateTakesItsPlaceInLayoutOrder) {
  DeskWatch watch;
  watch.Observe(World(0, {NeverSeen(1), NeverSeen(2), Seen(3, 0.3)}));
  watch.Observe(World(1, {NeverSeen(1), Seen(2, 0.2), Seen(3, 0.3)}));
  watch.Observe(World(2, {Seen(1, 0.1), Seen(2, 0.2), Seen(3, 0.35)}));
  ASSERT_EQ(watch.start().blocks.size(), 3u);
  EXPECT_EQ(watch.start().blocks[0].id, 1);
  EXPECT_EQ(watch.start().blocks[1].id, 2);
  EXPECT_EQ(watch.start().blocks[2].id, 3);
  EXPECT_EQ(watch.start().Find(3)->position_in_world.x(), 0.3);
  EXPECT_EQ(watch.start().Find(1)->frame, 2);
}

// A position the stale-gap bridge filled in, or a last known one, is not a
// sighting: the start waits for a camera to see the block.
TEST(DeskWatch, InterpolatedAndStalePositionsDoNotStartABlock) {
  DeskWatch watch;
  TrackedBlock bridged = Seen(1, 0.4, 0);
  bridged.interpolated = true;
  watch.Observe(World(0, {bridged, Hidden(2, 0.5)}));
  EXPECT_TRUE(watch.start().empty());
  EXPECT_EQ(watch.end().blocks.size(), 2u);
  watch.Observe(World(1, {Seen(1, 0.41), Seen(2, 0.52)}));
  EXPECT_EQ(watch.start().Find(1)->position_in_world.x(), 0.41);
  EXPECT_EQ(watch.start().Find(2)->frame, 1);
}

TEST(DeskWatch, NothingSeenIsAnEmptyDesk) {
  DeskWatch watch;
  EXPECT_TRUE(watch.start().empty());
  watch.Observe(World(0, {NeverSeen(1)}));
  EXPECT_TRUE(watch.start().empty());
  EXPECT_TRUE(watch.end().empty());
}

}  // namespace
}  // namespace heed
