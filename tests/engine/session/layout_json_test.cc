#include "engine/session/layout_json.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

// A layout as a session stores it (DeskLayoutToJson's form).
nlohmann::json StoredLayout() {
  return nlohmann::json::parse(R"({
    "markers": [{"tag": 0, "center": [-0.4, -0.3], "size": 0.05},
                {"tag": 1, "center": [0.4, -0.3], "size": 0.05},
                {"tag": 2, "center": [0.4, 0.3], "size": 0.05}],
    "blocks": [{"id": 1, "size": 0.05, "tags": [{"tag": 10, "face": "top", "size": 0.04}]}],
    "cameras": [{"name": "left", "width": 640, "height": 480, "fx": 500, "fy": 500, "cx": 320, "cy": 240,
                 "distortion": [0, 0, 0, 0, 0]},
                {"name": "right", "width": 640, "height": 480, "fx": 500, "fy": 500, "cx": 320, "cy": 240,
                 "distortion": [0, 0, 0, 0, 0]}]})");
}

TEST(LayoutJson, RoundTrips) {
  DeskLayout layout;
  ASSERT_TRUE(DeskLayoutFromJson(StoredLayout(), "s.sqlite", &layout).ok());
  EXPECT_EQ(layout.blocks.at(0).tags.at(0).tag, 10);
  EXPECT_EQ(DeskLayoutToJson(layout), StoredLayout());
}

// Found writing tests/fuzz/session_meta_fuzzer: ids and sizes that do not fit an
// int were cast (undefined for 1e30) or wrapped (4294967306 read as tag 10).
TEST(LayoutJson, AnIdOrSizeThatIsNotAnIntIsRefused) {
  struct Case {
    const char* what;
    void (*edit)(nlohmann::json&);
    const char* expected;
  };
  const Case cases[] = {
      {"float tag", [](nlohmann::json& j) { j["markers"][0]["tag"] = 1e30; },
       "markers[0]: tag: expected an integer"},
      {"wrapped tag", [](nlohmann::json& j) { j["blocks"][0]["tags"][0]["tag"] = 4294967306LL; },
       "blocks[0]: tag: expected an integer"},
      {"huge id", [](nlohmann::json& j) { j["blocks"][0]["id"] = 18446744073709551615ULL; },
       "blocks[0]: id: expected an integer"},
      {"fractional width", [](nlohmann::json& j) { j["cameras"][1]["width"] = 640.5; },
       "cameras[1]: width: expected an integer"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = StoredLayout();
    c.edit(j);
    DeskLayout layout;
    const Status s = DeskLayoutFromJson(j, "s.sqlite", &layout);
    ASSERT_FALSE(s.ok()) << c.what << " accepted";
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << c.what << ": " << s.message();
  }
}

}  // namespace
}  // namespace heed
