#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace heed::testing {

// A lift and a set-down of block 1 of the first shared example, quick and
// without hesitation (226 frames at 30 frames/s; recognised from its pixels
// as moveUp(1) moveDown(1), with a relevance question about block 1): a
// real demonstration that a shared machine processes in well under a
// minute, as scenario JSON named "task1-lift".
inline nlohmann::json QuickLiftScenarioJson() {
  std::ifstream in(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["name"] = "task1-lift";
  j["script"] = nlohmann::json::parse(R"([{"grasp": 1}, {"lift": 0.1}, {"lower": true}, {"release": true}])");
  j["demonstrator"]["speed"] = 0.7;
  j["demonstrator"]["pause"] = 0.1;
  j["demonstrator"]["hesitation"] = 0.0;
  j["expected"] = nlohmann::json::parse(R"j({"actions": ["moveUp(1)", "moveDown(1)"], "registered": []})j");
  return j;
}

}  // namespace heed::testing
