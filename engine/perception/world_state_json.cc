#include "engine/perception/world_state_json.h"

#include "engine/core/atomic_file.h"

#include <cstdio>

namespace heed {

nlohmann::json WorldStateToJson(const WorldState& state) {
  nlohmann::json blocks = nlohmann::json::array();
  for (const TrackedBlock& b : state.blocks) {
    const Eigen::Vector3d& p = b.position_in_world;
    const Eigen::Vector3d& v = b.velocity_mps;
    nlohmann::json jb = {{"id", b.id}, {"size", b.size_m}, {"seen_by", b.seen_by}, {"stale", b.stale}};
    if (b.ever_seen) {
      jb["position"] = {p.x(), p.y(), p.z()};
      jb["velocity"] = {v.x(), v.y(), v.z()};
    } else {
      jb["position"] = nullptr;  // never seen yet: no position to report
      jb["velocity"] = nullptr;
    }
    blocks.push_back(jb);
  }
  return {{"frame", state.frame}, {"t", state.t_s}, {"blocks", blocks}};
}

Status WriteJsonFileAtomically(const nlohmann::json& document, const std::string& path) {
  return WriteFileAtomically(path, document.dump() + "\n");
}

}  // namespace heed
