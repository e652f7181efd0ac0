#include "engine/sim/render_scene.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

bool SameVertex(const RenderVertex& a, const RenderVertex& b) {
  for (int k = 0; k < 3; ++k) {
    if (a.position[k] != b.position[k] || a.normal[k] != b.normal[k] || a.color[k] != b.color[k])
      return false;
  }
  return a.face_uv[0] == b.face_uv[0] && a.face_uv[1] == b.face_uv[1] && a.tag_layer == b.tag_layer &&
         a.cells == b.cells && a.object_id == b.object_id;
}

// The vertices of `part` appear in `all` in the same order (a subsequence).
bool IsSubsequence(const std::vector<RenderVertex>& part, const std::vector<RenderVertex>& all) {
  size_t j = 0;
  for (size_t i = 0; i < all.size() && j < part.size(); ++i) {
    if (SameVertex(all[i], part[j])) ++j;
  }
  return j == part.size();
}

TEST(RenderScene, StaticAndMovingLayersSplitTheWholeDesk) {
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json");
  const Demonstrator demonstrator(scenario);
  RenderScene scene(scenario);
  // A moment with the arm in view holding a block.
  DeskState state;
  for (int f = 0; f < demonstrator.frame_count() && state.held_block < 0; ++f) {
    state = demonstrator.StateAt(f / scenario.fps);
  }
  ASSERT_GE(state.held_block, 0);
  ASSERT_TRUE(state.arm.present);
  std::vector<bool> moving(scenario.blocks.size(), false);
  for (size_t i = 0; i < scenario.blocks.size(); ++i) moving[i] = scenario.blocks[i].id == state.held_block;

  const std::vector<RenderVertex> all = scene.Triangles(state);
  std::vector<RenderVertex> still, moved;
  scene.AppendTriangles(state, SceneLayer::kStatic, moving, &still);
  scene.AppendTriangles(state, SceneLayer::kMoving, moving, &moved);
  EXPECT_EQ(still.size() + moved.size(), all.size());
  EXPECT_TRUE(IsSubsequence(still, all));
  EXPECT_TRUE(IsSubsequence(moved, all));

  // Nothing moving but the arm: the held block's faces go to the static
  // layer, the arm stays in the moving one.
  std::vector<RenderVertex> arm_only;
  scene.AppendTriangles(state, SceneLayer::kMoving, std::vector<bool>(scenario.blocks.size(), false),
                        &arm_only);
  EXPECT_GT(arm_only.size(), 0u);
  EXPECT_LT(arm_only.size(), moved.size());
  // The arm gone and no block moving: nothing to redraw.
  state.arm.present = false;
  std::vector<RenderVertex> none;
  scene.AppendTriangles(state, SceneLayer::kMoving, std::vector<bool>(scenario.blocks.size(), false), &none);
  EXPECT_TRUE(none.empty());
}

TEST(RenderScene, LayerMaskOfTheWrongSizeIsAClearError) {
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json");
  RenderScene scene(scenario);
  const Demonstrator demonstrator(scenario);
  std::vector<RenderVertex> out;
  try {
    scene.AppendTriangles(demonstrator.StateAt(0.0), SceneLayer::kStatic, {true}, &out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block_moving has 1 entries"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heed
