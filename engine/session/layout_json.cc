#include "engine/session/layout_json.h"

#include <limits>
#include <stdexcept>

namespace heed {

namespace {

// j[key] as an int. nlohmann's get<int>() casts a float (1e30: undefined
// behaviour) and narrows a 64-bit integer (4294967306 became tag 10), so
// both are refused here (found writing tests/fuzz/session_meta_fuzzer).
int IntAt(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() < std::numeric_limits<int>::min() ||
      v.get<long long>() > std::numeric_limits<int>::max() ||
      (v.is_number_unsigned() && v.get<unsigned long long>() > std::numeric_limits<int>::max())) {
    throw std::runtime_error(std::string(key) + ": expected an integer, got " + v.dump());
  }
  return v.get<int>();
}

}  // namespace

nlohmann::json DeskLayoutToJson(const DeskLayout& layout) {
  nlohmann::json markers = nlohmann::json::array();
  for (const TableMarker& m : layout.markers) {
    markers.push_back(
        {{"tag", m.tag}, {"center", {m.center_on_table.x(), m.center_on_table.y()}}, {"size", m.size_m}});
  }
  nlohmann::json blocks = nlohmann::json::array();
  for (const BlockLayout& b : layout.blocks) {
    nlohmann::json tags = nlohmann::json::array();
    for (const BlockTag& t : b.tags) {
      tags.push_back({{"tag", t.tag}, {"face", BlockFaceName(t.face)}, {"size", t.size_m}});
    }
    blocks.push_back({{"id", b.id}, {"size", b.size_m}, {"tags", tags}});
  }
  nlohmann::json cameras = nlohmann::json::array();
  for (int c = 0; c < 2; ++c) {
    const CameraIntrinsics& k = layout.intrinsics[c];
    cameras.push_back({{"name", layout.camera_names[c]},
                       {"width", k.width_px},
                       {"height", k.height_px},
                       {"fx", k.fx},
                       {"fy", k.fy},
                       {"cx", k.cx},
                       {"cy", k.cy},
                       {"distortion", k.distortion}});
  }
  return {{"markers", markers}, {"blocks", blocks}, {"cameras", cameras}};
}

Status DeskLayoutFromJson(const nlohmann::json& j, const std::string& source, DeskLayout* layout) {
  DeskLayout out;
  std::string at = "layout";
  try {
    for (size_t i = 0; i < j.at("markers").size(); ++i) {
      at = "markers[" + std::to_string(i) + "]";
      const nlohmann::json& m = j.at("markers").at(i);
      TableMarker marker;
      marker.tag = IntAt(m, "tag");
      marker.center_on_table = {m.at("center").at(0).get<double>(), m.at("center").at(1).get<double>()};
      marker.size_m = m.at("size").get<double>();
      out.markers.push_back(marker);
    }
    for (size_t i = 0; i < j.at("blocks").size(); ++i) {
      at = "blocks[" + std::to_string(i) + "]";
      const nlohmann::json& b = j.at("blocks").at(i);
      BlockLayout block;
      block.id = IntAt(b, "id");
      block.size_m = b.at("size").get<double>();
      for (const nlohmann::json& t : b.at("tags")) {
        BlockTag tag;
        tag.tag = IntAt(t, "tag");
        tag.size_m = t.at("size").get<double>();
        const std::string face = t.at("face").get<std::string>();
        bool found = false;
        for (BlockFace f : kAllBlockFaces) {
          if (face == BlockFaceName(f)) {
            tag.face = f;
            found = true;
          }
        }
        if (!found) throw std::runtime_error("unknown face \"" + face + "\"");
        block.tags.push_back(tag);
      }
      out.blocks.push_back(block);
    }
    if (j.at("cameras").size() != 2) throw std::runtime_error("needs two cameras");
    for (int c = 0; c < 2; ++c) {
      at = "cameras[" + std::to_string(c) + "]";
      const nlohmann::json& k = j.at("cameras").at(c);
      out.camera_names[c] = k.at("name").get<std::string>();
      CameraIntrinsics& in = out.intrinsics[c];
      in.width_px = IntAt(k, "width");
      in.height_px = IntAt(k, "height");
      in.fx = k.at("fx").get<double>();
      in.fy = k.at("fy").get<double>();
      in.cx = k.at("cx").get<double>();
      in.cy = k.at("cy").get<double>();
      in.distortion = k.at("distortion").get<std::array<double, 5>>();
    }
  } catch (const std::exception& e) {
    return Status::Error(source + ": desk layout, " + at + ": " + e.what());
  }
  if (Status s = out.Validate(); !s.ok()) return Status::Error(source + ": desk layout: " + s.message());
  *layout = out;
  return Status::Ok();
}

}  // namespace heed
