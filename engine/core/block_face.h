#pragma once

#include <array>

#include <Eigen/Core>

namespace heed {

// Faces of a block, in the block's own frame (axis-aligned with the world
// when the block is not rotated): front = -y, right = +x, back = +y,
// left = -x (shared/spec/scenario.md, "Conventions"). Both the desk a
// person describes (engine/perception/desk_layout.h) and the simulated desk
// (engine/sim) name tags by face.
enum class BlockFace { kTop, kFront, kRight, kBack, kLeft };
// "top", "front", "right", "back", "left".
const char* BlockFaceName(BlockFace face);
// Outward unit normal of a face in the block's own frame.
Eigen::Vector3d BlockFaceNormal(BlockFace face);
constexpr std::array<BlockFace, 5> kAllBlockFaces = {BlockFace::kTop, BlockFace::kFront, BlockFace::kRight,
                                                     BlockFace::kBack, BlockFace::kLeft};

}  // namespace heed
