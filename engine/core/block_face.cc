#include "engine/core/block_face.h"

namespace heed {

const char* BlockFaceName(BlockFace face) {
  switch (face) {
    case BlockFace::kTop:
      return "top";
    case BlockFace::kFront:
      return "front";
    case BlockFace::kRight:
      return "right";
    case BlockFace::kBack:
      return "back";
    case BlockFace::kLeft:
      return "left";
  }
  return "?";
}

Eigen::Vector3d BlockFaceNormal(BlockFace face) {
  switch (face) {
    case BlockFace::kTop:
      return Eigen::Vector3d::UnitZ();
    case BlockFace::kFront:
      return -Eigen::Vector3d::UnitY();
    case BlockFace::kRight:
      return Eigen::Vector3d::UnitX();
    case BlockFace::kBack:
      return Eigen::Vector3d::UnitY();
    case BlockFace::kLeft:
      return -Eigen::Vector3d::UnitX();
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace heed
