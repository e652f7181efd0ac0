#include "engine/perception/world_state_json.h"

#include <cstdio>
#include <fstream>

namespace heed {

nlohmann::json WorldStateToJson(const WorldState& state) {
  nlohmann::json blocks = nlohmann::json::array();
  for (const TrackedBlock& b : state.blocks) {
    const Eigen::Vector3d& p = b.position_in_world;
    const Eigen::Vector3d& v = b.velocity_mps;
    nlohmann::json jb = {{"id", b.id}, {"seen_by", b.seen_by}, {"stale", b.stale}};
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
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error(tmp + ": cannot open for writing");
    out << document.dump() << "\n";
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      return Status::Error(tmp + ": write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::Error(path + ": cannot rename " + tmp + " over it");
  }
  return Status::Ok();
}

}  // namespace heed
