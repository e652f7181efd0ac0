#include "engine/perception/desk_layout.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/nesting_depth.h"

namespace heed {

namespace {

// The in-plane axes of a face as seen from outside: `right` and `up` (the
// tag's top edge direction), with right x up = outward normal.
void FaceAxes(BlockFace face, Eigen::Vector3d* right, Eigen::Vector3d* up) {
  const Eigen::Vector3d normal = BlockFaceNormal(face);
  *up = face == BlockFace::kTop ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  *right = up->cross(normal);
}

std::array<Eigen::Vector3d, 4> SquareCorners(const Eigen::Vector3d& center, const Eigen::Vector3d& right,
                                             const Eigen::Vector3d& up, double size_m) {
  const double h = size_m / 2;
  return {center - h * right - h * up, center + h * right - h * up, center + h * right + h * up,
          center - h * right + h * up};
}

bool ValidIntrinsics(const CameraIntrinsics& in) {
  return in.width_px > 0 && in.height_px > 0 && in.fx > 0 && in.fy > 0;
}

}  // namespace

std::array<Eigen::Vector3d, 4> MarkerCornersInWorld(const TableMarker& marker) {
  const Eigen::Vector3d center(marker.center_on_table.x(), marker.center_on_table.y(), 0.0);
  return SquareCorners(center, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), marker.size_m);
}

std::array<Eigen::Vector3d, 4> TagCornersInBlock(const BlockTag& tag, double block_size_m) {
  Eigen::Vector3d right, up;
  FaceAxes(tag.face, &right, &up);
  return SquareCorners(BlockFaceNormal(tag.face) * (block_size_m / 2), right, up, tag.size_m);
}

const BlockLayout* DeskLayout::FindBlock(int id) const {
  for (const auto& b : blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

namespace {

Status CheckMarkersApart(const std::vector<TableMarker>& markers) {
  // Two markers on one spot (or overlapping) cannot both lie on the table;
  // a layout saying so gives no camera a table pose (the two disagree), and
  // nothing would be tracked.
  char buf[200];
  for (size_t i = 0; i < markers.size(); ++i) {
    for (size_t k = 0; k < i; ++k) {
      const Eigen::Vector2d d = markers[i].center_on_table - markers[k].center_on_table;
      const double reach = (markers[i].size_m + markers[k].size_m) / 2;
      if (std::abs(d.x()) < reach && std::abs(d.y()) < reach) {
        std::snprintf(buf, sizeof buf,
                      "markers[%zu] and markers[%zu] overlap (centres [%.3f, %.3f] and [%.3f, %.3f])", k, i,
                      markers[k].center_on_table.x(), markers[k].center_on_table.y(),
                      markers[i].center_on_table.x(), markers[i].center_on_table.y());
        return Status::Error(std::string("desk layout: ") + buf +
                             ": each marker needs its own spot on the table");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Status DeskLayout::Validate() const {
  std::map<int, std::string> owner;  // tag id -> who names it
  auto claim = [&owner](int tag, const std::string& who) -> Status {
    if (tag < 0 || tag >= 587) {
      return Status::Error(who + ": tag id " + std::to_string(tag) + " is not in tag36h11 (0..586)");
    }
    auto [it, inserted] = owner.emplace(tag, who);
    if (!inserted) {
      return Status::Error("tag " + std::to_string(tag) + " is named twice: by " + it->second + " and by " +
                           who);
    }
    return Status::Ok();
  };
  if (markers.size() < 3) {
    return Status::Error("desk layout: needs at least 3 table markers (4 define the world frame), has " +
                         std::to_string(markers.size()));
  }
  for (size_t i = 0; i < markers.size(); ++i) {
    const std::string who = "markers[" + std::to_string(i) + "]";
    if (!(markers[i].size_m > 0)) return Status::Error(who + ".size must be positive");
    if (Status s = claim(markers[i].tag, who); !s.ok()) return s;
  }
  if (Status s = CheckMarkersApart(markers); !s.ok()) return s;
  std::set<int> block_ids;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const BlockLayout& b = blocks[i];
    const std::string who = "blocks[" + std::to_string(i) + "] (block " + std::to_string(b.id) + ")";
    if (!block_ids.insert(b.id).second) {
      return Status::Error(who + ": block id " + std::to_string(b.id) + " is named twice");
    }
    if (!(b.size_m > 0)) return Status::Error(who + ".size must be positive");
    std::set<BlockFace> faces;
    for (const BlockTag& t : b.tags) {
      const std::string tag_who = who + ".tags." + BlockFaceName(t.face);
      if (!faces.insert(t.face).second) return Status::Error(tag_who + ": face has two tags");
      if (!(t.size_m > 0) || t.size_m > b.size_m) {
        return Status::Error(tag_who + ": tag size must be positive and at most the block's edge");
      }
      if (Status s = claim(t.tag, tag_who); !s.ok()) return s;
    }
  }
  for (int c = 0; c < 2; ++c) {
    if (!ValidIntrinsics(intrinsics[c])) {
      return Status::Error("desk layout: camera " + std::to_string(c) + " (" + camera_names[c] +
                           ") has no valid intrinsics (image size and focal lengths must be positive)");
    }
  }
  return Status::Ok();
}

namespace {

using nlohmann::json;

// Small typed readers that name the JSON path of what is wrong.
bool GetNumber(const json& j, const std::string& path, double* v, std::string* error) {
  if (!j.is_number()) return *error = path + ": expected a number", false;
  *v = j.get<double>();
  return true;
}
bool GetInt(const json& j, const std::string& path, int* v, std::string* error) {
  // In int's range: get<int>() would narrow 4294967306 to 10, another tag.
  if (!j.is_number_integer() || (j.is_number_unsigned() && j.get<unsigned long long>() > 2147483647ULL) ||
      j.get<long long>() < -2147483648LL || j.get<long long>() > 2147483647LL) {
    return *error = path + ": expected an integer", false;
  }
  *v = j.get<int>();
  return true;
}
const json* Member(const json& j, const char* key, const std::string& path, std::string* error) {
  auto it = j.find(key);
  if (it == j.end()) {
    *error = path + ": missing key \"" + key + "\"";
    return nullptr;
  }
  return &*it;
}

bool ParseFace(const std::string& name, BlockFace* face) {
  for (BlockFace f : kAllBlockFaces) {
    if (name == BlockFaceName(f)) return *face = f, true;
  }
  return false;
}

bool ParseLayoutJson(const json& root, DeskLayout* layout, std::string* error) {
  if (!root.is_object()) return *error = "top level: expected an object", false;
  if (auto it = root.find("format"); it != root.end() && *it != "heed-desk-layout/1") {
    return *error = "format: expected \"heed-desk-layout/1\"", false;
  }
  const json* markers = Member(root, "markers", "top level", error);
  if (!markers) return false;
  if (!markers->is_array()) return *error = "markers: expected an array", false;
  for (size_t i = 0; i < markers->size(); ++i) {
    const json& m = (*markers)[i];
    const std::string path = "markers[" + std::to_string(i) + "]";
    if (!m.is_object()) return *error = path + ": expected an object", false;
    TableMarker marker;
    const json* tag = Member(m, "tag", path, error);
    const json* center = tag ? Member(m, "center", path, error) : nullptr;
    const json* size = center ? Member(m, "size", path, error) : nullptr;
    if (!size) return false;
    if (!GetInt(*tag, path + ".tag", &marker.tag, error)) return false;
    if (!center->is_array() || center->size() != 2) {
      return *error = path + ".center: expected [x, y] in metres", false;
    }
    for (int k = 0; k < 2; ++k) {
      if (!GetNumber((*center)[k], path + ".center[" + std::to_string(k) + "]", &marker.center_on_table[k],
                     error)) {
        return false;
      }
    }
    if (!GetNumber(*size, path + ".size", &marker.size_m, error)) return false;
    layout->markers.push_back(marker);
  }
  const json* blocks = Member(root, "blocks", "top level", error);
  if (!blocks) return false;
  if (!blocks->is_array()) return *error = "blocks: expected an array", false;
  for (size_t i = 0; i < blocks->size(); ++i) {
    const json& b = (*blocks)[i];
    const std::string path = "blocks[" + std::to_string(i) + "]";
    if (!b.is_object()) return *error = path + ": expected an object", false;
    BlockLayout block;
    const json* id = Member(b, "id", path, error);
    const json* size = id ? Member(b, "size", path, error) : nullptr;
    const json* tags = size ? Member(b, "tags", path, error) : nullptr;
    if (!tags) return false;
    if (!GetInt(*id, path + ".id", &block.id, error)) return false;
    if (!GetNumber(*size, path + ".size", &block.size_m, error)) return false;
    double tag_fraction = 0.8;
    if (auto it = b.find("tag_fraction"); it != b.end()) {
      if (!GetNumber(*it, path + ".tag_fraction", &tag_fraction, error)) return false;
    }
    if (!tags->is_object()) return *error = path + ".tags: expected an object of faces", false;
    for (auto it = tags->begin(); it != tags->end(); ++it) {
      const std::string tag_path = path + ".tags." + it.key();
      BlockTag tag;
      if (!ParseFace(it.key(), &tag.face)) {
        return *error = tag_path + ": unknown face (top, front, right, back, left)", false;
      }
      if (it->is_number_integer()) {
        if (!GetInt(*it, tag_path, &tag.tag, error)) return false;
        tag.size_m = tag_fraction * block.size_m;
      } else if (it->is_object()) {
        const json* tid = Member(*it, "id", tag_path, error);
        const json* tsize = tid ? Member(*it, "size", tag_path, error) : nullptr;
        if (!tsize) return false;
        if (!GetInt(*tid, tag_path + ".id", &tag.tag, error)) return false;
        if (!GetNumber(*tsize, tag_path + ".size", &tag.size_m, error)) return false;
      } else {
        return *error = tag_path + ": expected a tag id or {\"id\": n, \"size\": s}", false;
      }
      block.tags.push_back(tag);
    }
    layout->blocks.push_back(block);
  }
  if (auto it = root.find("camera_names"); it != root.end()) {
    if (!it->is_array() || it->size() != 2 || !(*it)[0].is_string() || !(*it)[1].is_string()) {
      return *error = "camera_names: expected two strings", false;
    }
    layout->camera_names = {(*it)[0].get<std::string>(), (*it)[1].get<std::string>()};
  }
  return true;
}

}  // namespace

DeskLayoutLoadResult ParseDeskLayout(const std::string& text, const std::string& source,
                                     const std::array<CameraIntrinsics, 2>& intrinsics) {
  DeskLayoutLoadResult result;
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    result.status = Status::Error(source + ": not a desk layout: " + deep);
    return result;
  }
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) {
    result.status = Status::Error(source + ": not valid JSON");
    return result;
  }
  DeskLayout layout;
  layout.intrinsics = intrinsics;
  std::string error;
  if (!ParseLayoutJson(root, &layout, &error)) {
    result.status = Status::Error(source + ": " + error);
    return result;
  }
  if (Status s = layout.Validate(); !s.ok()) {
    result.status = Status::Error(source + ": " + s.message());
    return result;
  }
  result.layout = layout;
  return result;
}

DeskLayoutLoadResult LoadDeskLayoutFile(const std::string& path,
                                        const std::array<CameraIntrinsics, 2>& intrinsics) {
  std::ifstream in(path);
  if (!in) {
    DeskLayoutLoadResult result;
    result.status = Status::Error(path + ": cannot read desk layout file");
    return result;
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseDeskLayout(text.str(), path, intrinsics);
}

}  // namespace heed
