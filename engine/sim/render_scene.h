#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/sim/desk_state.h"
#include "engine/sim/scenario.h"

namespace heed {

// One vertex of the desk's triangle soup, as the renderer's shaders read it.
struct RenderVertex {
  float position[3];  // world frame, metres
  float normal[3];    // outward unit normal, world frame
  float color[3];     // albedo, linear 0..1 RGB (ignored on tagged faces)
  // Position on a tagged face along (right, down), -0.5..0.5 of the face
  // edge; the fragment shader turns it into a tag image cell.
  float face_uv[2];
  float tag_layer;  // layer of the tag texture array, or -1 for plain colour
  float cells;      // tag image cells across the whole face edge
  float object_id;  // ID-buffer value: 0 background, 1 untagged, 2 + tag index
};

// The black square of one AprilTag placed in the world. `right` and `down`
// are the directions of the tag image's columns and rows (row 0 is the top
// edge as the AprilTag library draws the tag), `normal` points out of the
// face towards a viewer, and right = normal x down.
struct SceneTag {
  int tag = -1;
  int block = -1;  // block id, or -1 for a table marker
  Eigen::Vector3d center_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_in_world = Eigen::Vector3d::UnitX();
  Eigen::Vector3d down_in_world = -Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal_in_world = Eigen::Vector3d::UnitZ();
  double half_edge_m = 0;  // half the black square's edge
  // Corners in the AprilTag detection order: tag coordinates (-1, 1),
  // (1, 1), (1, -1), (-1, -1), x along right and y along down.
  std::array<Eigen::Vector3d, 4> CornersInWorld() const;
};

// Object id of the i-th tag of RenderScene::Tags() in the ID buffer.
constexpr int kUntaggedObjectId = 1;
inline int TagObjectId(size_t tag_index) { return 2 + static_cast<int>(tag_index); }

// Which part of the desk a triangle list holds. The cameras never move, so
// the renderer draws the static layer (the table and its markers, the
// obstacles, every block at rest) once and only the moving layer (every
// arm, every block that moves or is held) per frame.
enum class SceneLayer { kAll, kStatic, kMoving };

// The desk's geometry as triangles: the table with its four markers, the
// blocks with their tag labels, the obstacles and the demonstrator's arm.
// Pure geometry on the CPU, no GL; the renderer uploads it each frame.
class RenderScene {
 public:
  explicit RenderScene(const Scenario& scenario);

  // Tag ids in texture-layer order: table markers in scenario order, then
  // each block's tagged faces (top, front, right, back, left) in scenario
  // block order. Tags(state)[i] is drawn from layer i.
  const std::vector<int>& tag_ids() const { return tag_ids_; }

  // Where every tag is in `state`. Throws std::invalid_argument when the
  // state lacks one of the scenario's blocks.
  std::vector<SceneTag> Tags(const DeskState& state) const;

  // The triangles of the whole desk in `state` (three vertices each).
  std::vector<RenderVertex> Triangles(const DeskState& state) const;

  // The triangles of one layer, appended to `out` (which keeps its
  // capacity between frames). block_moving[i] says whether the i-th block
  // of the scenario belongs to the moving layer (size = number of blocks;
  // ignored for kAll). Within a layer the triangles keep the order of
  // Triangles(state).
  void AppendTriangles(const DeskState& state, SceneLayer layer, const std::vector<bool>& block_moving,
                       std::vector<RenderVertex>* out) const;

 private:
  const BlockState& FindBlockState(const DeskState& state, int block_id) const;

  Scenario scenario_;
  std::vector<int> tag_ids_;
};

}  // namespace heed
