#include "engine/perception/desk_layout.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

std::array<CameraIntrinsics, 2> SomeIntrinsics() {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx = in.fy = 480;
  in.cx = 320;
  in.cy = 240;
  return {in, in};
}

const char* kLayout = R"({
  "format": "heed-desk-layout/1",
  "markers": [
    {"tag": 0, "center": [-0.45, -0.28], "size": 0.06},
    {"tag": 1, "center": [0.45, -0.28], "size": 0.06},
    {"tag": 2, "center": [0.45, 0.28], "size": 0.06},
    {"tag": 3, "center": [-0.45, 0.28], "size": 0.06}
  ],
  "blocks": [
    {"id": 1, "size": 0.06, "tags": {"top": {"id": 10, "size": 0.048}, "front": 11}},
    {"id": 2, "size": 0.05, "tag_fraction": 0.7, "tags": {"top": 20}}
  ]
})";

// Found writing tests/fuzz/desk_layout_fuzzer: a 64-bit tag id was narrowed
// to an int, so 4294967306 silently became tag 10.
TEST(DeskLayout, ATagIdBeyondAnIntIsRefusedNotWrapped) {
  std::string text = kLayout;
  text.replace(text.find("\"front\": 11"), 11, "\"front\": 4294967307");
  DeskLayoutLoadResult r = ParseDeskLayout(text, "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok()) << "read as tag " << r.layout.blocks.at(0).tags.at(0).tag;
  EXPECT_EQ(r.status.message(), "desk.json: blocks[0].tags.front: expected an integer");
  text = kLayout;
  text.replace(text.find("\"tag\": 1,"), 9, "\"tag\": 18446744073709551615,");
  r = ParseDeskLayout(text, "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.message(), "desk.json: markers[1].tag: expected an integer");
}

TEST(DeskLayout, ParsesMarkersBlocksAndTagSizes) {
  const DeskLayoutLoadResult r = ParseDeskLayout(kLayout, "desk.json", SomeIntrinsics());
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ASSERT_EQ(r.layout.markers.size(), 4u);
  EXPECT_EQ(r.layout.markers[2].tag, 2);
  EXPECT_DOUBLE_EQ(r.layout.markers[2].center_on_table.y(), 0.28);
  const BlockLayout* b1 = r.layout.FindBlock(1);
  ASSERT_NE(b1, nullptr);
  ASSERT_EQ(b1->tags.size(), 2u);
  for (const BlockTag& t : b1->tags) {
    if (t.face == BlockFace::kTop) {
      EXPECT_EQ(t.tag, 10);
      EXPECT_DOUBLE_EQ(t.size_m, 0.048);
    } else {
      EXPECT_EQ(t.face, BlockFace::kFront);
      EXPECT_EQ(t.tag, 11);
      EXPECT_DOUBLE_EQ(t.size_m, 0.8 * 0.06);  // default tag_fraction
    }
  }
  EXPECT_DOUBLE_EQ(r.layout.FindBlock(2)->tags[0].size_m, 0.7 * 0.05);
}

TEST(DeskLayout, RefusesATagIdNamedTwice) {
  std::string text = kLayout;
  text.replace(text.find("\"front\": 11"), 11, "\"front\": 2");  // tag 2 is a table marker
  const DeskLayoutLoadResult r = ParseDeskLayout(text, "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("tag 2 is named twice"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("markers[2]"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("desk.json"), std::string::npos);
}

TEST(DeskLayout, ValidateRefusesDuplicateTagsBetweenBlocks) {
  DeskLayout layout = ParseDeskLayout(kLayout, "desk.json", SomeIntrinsics()).layout;
  ASSERT_TRUE(layout.Validate().ok());
  layout.blocks[1].tags[0].tag = 10;
  const Status s = layout.Validate();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("tag 10 is named twice"), std::string::npos) << s.message();
}

TEST(DeskLayout, ErrorsNameTheJsonPath) {
  std::string text = kLayout;
  text.replace(text.find("\"size\": 0.05"), 12, "\"size\": \"big\"");
  const DeskLayoutLoadResult r = ParseDeskLayout(text, "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("blocks[1].size"), std::string::npos) << r.status.message();
  EXPECT_FALSE(ParseDeskLayout("{not json", "x.json", SomeIntrinsics()).status.ok());
  EXPECT_FALSE(LoadDeskLayoutFile("/nonexistent/desk.json", SomeIntrinsics()).status.ok());
}

TEST(DeskLayout, RefusesMissingIntrinsics) {
  const DeskLayoutLoadResult r = ParseDeskLayout(kLayout, "desk.json", {});
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("intrinsics"), std::string::npos);
}

TEST(DeskLayout, FromScenarioTakesIntrinsicsAndTagsButNoCameraPose) {
  ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  const DeskLayout layout = DeskLayoutFromScenario(loaded.scenario);
  EXPECT_TRUE(layout.Validate().ok()) << layout.Validate().message();
  EXPECT_EQ(layout.markers.size(), 4u);
  EXPECT_EQ(layout.blocks.size(), loaded.scenario.blocks.size());
  EXPECT_EQ(layout.intrinsics[1].fx, loaded.scenario.cameras[1].intrinsics.fx);
  const BlockLayout* b1 = layout.FindBlock(1);
  ASSERT_NE(b1, nullptr);
  EXPECT_EQ(b1->tags.size(), 5u);
  EXPECT_DOUBLE_EQ(b1->tags[0].size_m, 0.048);
}

TEST(DeskLayout, TagCornersFollowTheDetectorOrderOnEachFace) {
  // Front face (-y): seen from the front, right = +x and up = +z; the
  // detector's first corner is bottom-left.
  const auto front = TagCornersInBlock({11, BlockFace::kFront, 0.048}, 0.06);
  EXPECT_TRUE(front[0].isApprox(Eigen::Vector3d(-0.024, -0.03, -0.024)));
  EXPECT_TRUE(front[2].isApprox(Eigen::Vector3d(0.024, -0.03, 0.024)));
  // Top face: up = +y, right = +x.
  const auto top = TagCornersInBlock({10, BlockFace::kTop, 0.048}, 0.06);
  EXPECT_TRUE(top[1].isApprox(Eigen::Vector3d(0.024, -0.024, 0.03)));
  // Right face (+x): seen from +x, right = +y.
  const auto right = TagCornersInBlock({12, BlockFace::kRight, 0.048}, 0.06);
  EXPECT_TRUE(right[1].isApprox(Eigen::Vector3d(0.03, 0.024, -0.024)));
  const auto marker = MarkerCornersInWorld({0, {-0.45, -0.28}, 0.06});
  EXPECT_TRUE(marker[3].isApprox(Eigen::Vector3d(-0.48, -0.25, 0)));
}

// Before: a layout with two markers on one spot loaded, and `track` and
// `recognize` then tracked nothing with exit 0 and no word.
TEST(DeskLayout, TwoMarkersOnOneSpotAreRefused) {
  std::string text = kLayout;
  text.replace(text.find("[0.45, -0.28]"), 13, "[-0.45, -0.28]");
  const DeskLayoutLoadResult r = ParseDeskLayout(text, "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("desk.json: desk layout: markers[0] and markers[1] overlap"),
            std::string::npos)
      << r.status.message();
}

TEST(DeskLayout, NestingDeeperThanAnyLayoutIsRefusedBeforeParsing) {
  const DeskLayoutLoadResult r =
      ParseDeskLayout("{\"markers\": " + std::string(100000, '[') + std::string(100000, ']') + "}",
                      "desk.json", SomeIntrinsics());
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("desk.json: not a desk layout: nested deeper than 64 levels"),
            std::string::npos)
      << r.status.message();
}

}  // namespace
}  // namespace heed
