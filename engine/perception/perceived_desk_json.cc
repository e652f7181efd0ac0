#include "engine/perception/perceived_desk_json.h"

#include <cmath>

namespace heed {

nlohmann::json PerceivedDeskToJson(const PerceivedDesk& desk) {
  nlohmann::json j = nlohmann::json::array();
  for (const PerceivedBlock& b : desk.blocks) {
    const Eigen::Vector3d& p = b.position_in_world;
    j.push_back({{"block", b.id}, {"frame", b.frame}, {"position", {p.x(), p.y(), p.z()}}});
  }
  return j;
}

bool PerceivedDeskFromJson(const nlohmann::json& j, const std::string& path, PerceivedDesk* desk,
                           std::string* error) {
  const auto fail = [error](const std::string& where, const std::string& why) {
    *error = where + ": " + why;
    return false;
  };
  if (!j.is_array()) return fail(path, "expected an array of {block, frame, position}");
  PerceivedDesk out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    const nlohmann::json& b = j[i];
    if (!b.is_object()) return fail(at, std::string("expected an object, got ") + b.type_name());
    const auto id = b.find("block");
    if (id == b.end() || !id->is_number_integer() || id->get<long long>() < 0 ||
        id->get<long long>() > 1000000000) {
      return fail(at + ".block", "expected a block id (integer >= 0)");
    }
    const auto frame = b.find("frame");
    if (frame == b.end() || !frame->is_number_integer() || frame->get<long long>() < 0 ||
        frame->get<long long>() > 1000000000) {
      return fail(at + ".frame", "expected a frame number (integer >= 0)");
    }
    const auto position = b.find("position");
    if (position == b.end() || !position->is_array() || position->size() != 3) {
      return fail(at + ".position", "expected [x, y, z] in metres");
    }
    PerceivedBlock block;
    block.id = id->get<int>();
    block.frame = frame->get<int>();
    for (int k = 0; k < 3; ++k) {
      const nlohmann::json& v = (*position)[k];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        return fail(at + ".position[" + std::to_string(k) + "]",
                    "expected a finite number of metres, got " + v.dump());
      }
      block.position_in_world[k] = v.get<double>();
    }
    if (out.Find(block.id))
      return fail(at + ".block", "block " + std::to_string(block.id) + " is named twice");
    out.blocks.push_back(block);
  }
  *desk = std::move(out);
  return true;
}

}  // namespace heed
