#include "engine/scenario_bridge/desk_layout_from_scenario.h"

namespace heed {

DeskLayout DeskLayoutFromScenario(const Scenario& scenario) {
  DeskLayout layout;
  for (const auto& m : scenario.table.markers) {
    layout.markers.push_back({m.tag, m.center, m.size_m});
  }
  for (const auto& b : scenario.blocks) {
    BlockLayout bl;
    bl.id = b.id;
    bl.size_m = b.size_m;
    for (BlockFace face : kAllBlockFaces) {
      auto it = b.tags.find(face);
      if (it != b.tags.end()) bl.tags.push_back({it->second, face, b.TagSize()});
    }
    layout.blocks.push_back(bl);
  }
  for (int c = 0; c < 2; ++c) {
    layout.intrinsics[c] = scenario.cameras[c].intrinsics;
    layout.camera_names[c] = scenario.cameras[c].name;
  }
  return layout;
}

}  // namespace heed
