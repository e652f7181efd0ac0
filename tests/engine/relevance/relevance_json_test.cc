#include "engine/relevance/relevance_json.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

TEST(RelevanceFrameToJson, WritesTrvRelevantAndRegistered) {
  RelevanceFrame frame;
  frame.frame = 12;
  frame.t_s = 0.4;
  frame.trv = {{1, 0.7}, {4, 31.5}};
  frame.relevant = {1, 4};
  frame.registered = {4};
  frame.new_registrations = {{4, 12, 0.4}};
  const nlohmann::json json = RelevanceFrameToJson(frame);
  EXPECT_DOUBLE_EQ(json.at("trv").at("1").get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(json.at("trv").at("4").get<double>(), 31.5);
  EXPECT_EQ(json.at("relevant"), nlohmann::json::parse("[1, 4]"));
  EXPECT_EQ(json.at("registered"), nlohmann::json::parse("[4]"));
  EXPECT_EQ(json.at("frame").get<int>(), 12);
  EXPECT_EQ(json.at("new_registrations").at(0).at("block").get<int>(), 4);
  EXPECT_TRUE(json.at("shaking").is_array());
}

TEST(RelevanceFrameToJson, EmptyFrameHasEmptyContainers) {
  const nlohmann::json json = RelevanceFrameToJson(RelevanceFrame());
  EXPECT_TRUE(json.at("trv").is_object());
  EXPECT_TRUE(json.at("trv").empty());
  EXPECT_TRUE(json.at("relevant").is_array());
  EXPECT_TRUE(json.at("registered").empty());
}

}  // namespace
}  // namespace heed
