#include "engine/sim/render_scene.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace heed {
namespace {

// The table top is drawn this far below z = 0 so the markers, which lie
// exactly at z = 0 where the truth puts them, never fight it for depth.
// 0.2 mm is far below what the cameras resolve and ~100 times the depth
// buffer's resolution at a metre.
constexpr double kTableTopDropM = 0.0002;
constexpr double kTableThicknessM = 0.03;
// The tag36h11 image of apriltag_to_image: 10 x 10 cells, the black square
// 8 cells (one white border cell on each side).
constexpr double kTagImageCells = 10.0;
constexpr double kTagBlackCells = 8.0;
// Table markers are drawn on a white square this many cells across, i.e. a
// two-cell white margin around the black square.
constexpr double kMarkerLabelCells = 12.0;

// Arm proportions, metres.
constexpr double kForearmWidthAtElbowM = 0.075;
constexpr double kForearmWidthAtWristM = 0.060;
constexpr double kForearmThicknessAtElbowM = 0.065;
constexpr double kForearmThicknessAtWristM = 0.045;
constexpr double kUpperArmWidthM = 0.095;
constexpr double kHandThicknessM = 0.028;
constexpr double kHandBeyondPalmM = 0.03;
constexpr double kFingerWidthM = 0.02;
constexpr double kFingerThicknessM = 0.016;
constexpr double kFingerOpenGapM = 0.03;
constexpr double kFingerReachM = 0.07;

const Eigen::Vector3d kSkin(0.87, 0.68, 0.56);
const Eigen::Vector3d kSleeve(0.28, 0.33, 0.45);

// A face of a block in the block's own frame.
struct FaceFrame {
  Eigen::Vector3d normal;
  Eigen::Vector3d down;
};

// The tag's top edge points to +y on the top face and to +z on the sides
// (shared/spec/scenario.md), so `down` is -y and -z respectively.
FaceFrame BlockFaceFrame(BlockFace face) {
  if (face == BlockFace::kTop) return {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY()};
  return {BlockFaceNormal(face), -Eigen::Vector3d::UnitZ()};
}

void Put(float* out, const Eigen::Vector3d& v) {
  out[0] = static_cast<float>(v.x());
  out[1] = static_cast<float>(v.y());
  out[2] = static_cast<float>(v.z());
}

struct Material {
  Eigen::Vector3d color = Eigen::Vector3d::Ones();
  int tag_layer = -1;
  double cells = 0;
  int object_id = kUntaggedObjectId;
};

class TriangleSink {
 public:
  explicit TriangleSink(std::vector<RenderVertex>* out) : out_(out) {}

  // A planar quad p0 p1 p2 p3 (in order around it) with face coordinates
  // uv per corner.
  void Quad(const std::array<Eigen::Vector3d, 4>& p, const std::array<Eigen::Vector2d, 4>& uv,
            const Eigen::Vector3d& normal, const Material& m) {
    const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int k : order) {
      RenderVertex v{};
      Put(v.position, p[k]);
      Put(v.normal, normal);
      Put(v.color, m.color);
      v.face_uv[0] = static_cast<float>(uv[k].x());
      v.face_uv[1] = static_cast<float>(uv[k].y());
      v.tag_layer = static_cast<float>(m.tag_layer);
      v.cells = static_cast<float>(m.cells);
      v.object_id = static_cast<float>(m.object_id);
      out_->push_back(v);
    }
  }

  // A square face centred at `center` with the given frame and half edge.
  void Face(const Eigen::Vector3d& center, const Eigen::Vector3d& right, const Eigen::Vector3d& down,
            const Eigen::Vector3d& normal, double half_edge, const Material& m) {
    const double s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    std::array<Eigen::Vector3d, 4> p;
    std::array<Eigen::Vector2d, 4> uv;
    for (int k = 0; k < 4; ++k) {
      p[k] = center + half_edge * (s[k][0] * right + s[k][1] * down);
      uv[k] = Eigen::Vector2d(0.5 * s[k][0], 0.5 * s[k][1]);
    }
    Quad(p, uv, normal, m);
  }

  // A convex hexahedron; corner index bits: 1 = +side, 2 = +up, 4 = far end.
  void Hexahedron(const std::array<Eigen::Vector3d, 8>& c, const Material& m) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : c) centroid += p / 8.0;
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    const std::array<Eigen::Vector2d, 4> uv{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    for (const auto& f : faces) {
      std::array<Eigen::Vector3d, 4> p{c[f[0]], c[f[1]], c[f[2]], c[f[3]]};
      Eigen::Vector3d normal = (p[2] - p[0]).cross(p[3] - p[1]);
      if (normal.norm() < 1e-12) continue;
      normal.normalize();
      const Eigen::Vector3d face_center = (p[0] + p[1] + p[2] + p[3]) / 4.0;
      if (normal.dot(face_center - centroid) < 0) {
        normal = -normal;
      } else {
        // Every face winds the same way about its outward normal as Face
        // does (clockwise seen from outside), so that the renderer can cull
        // the faces turned away from the camera.
        std::swap(p[1], p[3]);
      }
      Quad(p, uv, normal, m);
    }
  }

  // An axis-aligned box.
  void Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Material& m) {
    std::array<Eigen::Vector3d, 8> c;
    for (int i = 0; i < 8; ++i) {
      c[i] = Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 4) ? hi.y() : lo.y(), (i & 2) ? hi.z() : lo.z());
    }
    Hexahedron(c, m);
  }

  // A tapered beam from a to b; its width runs along `across` (made
  // perpendicular to the beam), its thickness along the third direction.
  void Beam(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& across, double width_a,
            double thickness_a, double width_b, double thickness_b, const Material& m) {
    const Eigen::Vector3d axis_vector = b - a;
    if (axis_vector.norm() < 1e-6) return;
    const Eigen::Vector3d axis = axis_vector.normalized();
    Eigen::Vector3d side = across - across.dot(axis) * axis;
    if (side.norm() < 1e-6) side = axis.unitOrthogonal();
    side.normalize();
    const Eigen::Vector3d up = side.cross(axis);
    std::array<Eigen::Vector3d, 8> c;
    for (int i = 0; i < 8; ++i) {
      const bool far = (i & 4) != 0;
      const double w = 0.5 * (far ? width_b : width_a);
      const double t = 0.5 * (far ? thickness_b : thickness_a);
      c[i] = (far ? b : a) + ((i & 1) ? w : -w) * side + ((i & 2) ? t : -t) * up;
    }
    Hexahedron(c, m);
  }

 private:
  std::vector<RenderVertex>* out_;
};

Eigen::Vector3d HorizontalSide(const Eigen::Vector3d& direction) {
  Eigen::Vector3d side = direction.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-6) return Eigen::Vector3d::UnitX();
  return side.normalized();
}

}  // namespace

std::array<Eigen::Vector3d, 4> SceneTag::CornersInWorld() const {
  const double s[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  std::array<Eigen::Vector3d, 4> corners;
  for (int k = 0; k < 4; ++k) {
    corners[k] = center_in_world + half_edge_m * (s[k][0] * right_in_world + s[k][1] * down_in_world);
  }
  return corners;
}

RenderScene::RenderScene(const Scenario& scenario) : scenario_(scenario) {
  for (const auto& marker : scenario_.table.markers) tag_ids_.push_back(marker.tag);
  for (const auto& block : scenario_.blocks) {
    for (BlockFace face : kAllBlockFaces) {
      auto it = block.tags.find(face);
      if (it != block.tags.end()) tag_ids_.push_back(it->second);
    }
  }
}

const BlockState& RenderScene::FindBlockState(const DeskState& state, int block_id) const {
  for (const auto& b : state.blocks) {
    if (b.id == block_id) return b;
  }
  throw std::invalid_argument("RenderScene: the desk state has no block " + std::to_string(block_id) +
                              " of scenario '" + scenario_.name + "' (state has " +
                              std::to_string(state.blocks.size()) + " blocks)");
}

std::vector<SceneTag> RenderScene::Tags(const DeskState& state) const {
  std::vector<SceneTag> tags;
  tags.reserve(tag_ids_.size());
  for (const auto& marker : scenario_.table.markers) {
    SceneTag t;
    t.tag = marker.tag;
    t.center_in_world = Eigen::Vector3d(marker.center.x(), marker.center.y(), 0.0);
    t.half_edge_m = 0.5 * marker.size_m;
    tags.push_back(t);
  }
  for (const auto& block : scenario_.blocks) {
    const BlockState& b = FindBlockState(state, block.id);
    const Eigen::Matrix3d rotation = b.world_from_block_rotation.normalized().toRotationMatrix();
    for (BlockFace face : kAllBlockFaces) {
      auto it = block.tags.find(face);
      if (it == block.tags.end()) continue;
      const FaceFrame frame = BlockFaceFrame(face);
      SceneTag t;
      t.tag = it->second;
      t.block = block.id;
      t.normal_in_world = rotation * frame.normal;
      t.down_in_world = rotation * frame.down;
      t.right_in_world = t.normal_in_world.cross(t.down_in_world);
      t.center_in_world = b.center_in_world + 0.5 * block.size_m * t.normal_in_world;
      t.half_edge_m = 0.5 * block.TagSize();
      tags.push_back(t);
    }
  }
  return tags;
}

std::vector<RenderVertex> RenderScene::Triangles(const DeskState& state) const {
  std::vector<RenderVertex> vertices;
  vertices.reserve(1024);
  AppendTriangles(state, SceneLayer::kAll, {}, &vertices);
  return vertices;
}

void RenderScene::AppendTriangles(const DeskState& state, SceneLayer layer,
                                  const std::vector<bool>& block_moving,
                                  std::vector<RenderVertex>* out) const {
  if (layer != SceneLayer::kAll && block_moving.size() != scenario_.blocks.size()) {
    throw std::invalid_argument("RenderScene: block_moving has " + std::to_string(block_moving.size()) +
                                " entries, scenario '" + scenario_.name + "' has " +
                                std::to_string(scenario_.blocks.size()) + " blocks");
  }
  const bool want_static = layer != SceneLayer::kMoving;
  const bool want_moving = layer != SceneLayer::kStatic;
  // Whether the block at scenario index i belongs to the requested layer.
  auto want_block = [&](size_t i) {
    if (layer == SceneLayer::kAll) return true;
    return block_moving[i] ? want_moving : want_static;
  };
  auto block_index = [&](int block_id) {
    for (size_t i = 0; i < scenario_.blocks.size(); ++i) {
      if (scenario_.blocks[i].id == block_id) return i;
    }
    return scenario_.blocks.size();
  };
  TriangleSink sink(out);

  // Table.
  if (want_static) {
    Material table;
    table.color = scenario_.table.color;
    const Eigen::Vector2d half_table = 0.5 * scenario_.table.size_m;
    sink.Box(Eigen::Vector3d(-half_table.x(), -half_table.y(), -kTableTopDropM - kTableThicknessM),
             Eigen::Vector3d(half_table.x(), half_table.y(), -kTableTopDropM), table);
  }

  // Tags: markers flat on the table, labels on the block faces.
  const std::vector<SceneTag> tags = Tags(state);
  for (size_t i = 0; i < tags.size(); ++i) {
    const SceneTag& t = tags[i];
    if (t.block < 0 ? !want_static : !want_block(block_index(t.block))) continue;
    Material label;
    label.tag_layer = static_cast<int>(i);
    label.object_id = TagObjectId(i);
    double half_face = 0;
    if (t.block < 0) {
      label.cells = kMarkerLabelCells;
      half_face = t.half_edge_m * kMarkerLabelCells / kTagBlackCells;
    } else {
      const BlockSpec* block = scenario_.FindBlock(t.block);
      label.cells = kTagBlackCells / block->tag_fraction;
      half_face = 0.5 * block->size_m;
    }
    sink.Face(t.center_in_world, t.right_in_world, t.down_in_world, t.normal_in_world, half_face, label);
  }

  // Untagged block faces (always the bottom) in the block's colour.
  for (size_t bi = 0; bi < scenario_.blocks.size(); ++bi) {
    if (!want_block(bi)) continue;
    const BlockSpec& block = scenario_.blocks[bi];
    const BlockState& b = FindBlockState(state, block.id);
    const Eigen::Matrix3d rotation = b.world_from_block_rotation.normalized().toRotationMatrix();
    Material plain;
    plain.color = block.color;
    std::vector<FaceFrame> plain_faces = {{-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()}};
    for (BlockFace face : kAllBlockFaces) {
      if (block.tags.count(face) == 0) plain_faces.push_back(BlockFaceFrame(face));
    }
    for (const auto& f : plain_faces) {
      const Eigen::Vector3d normal = rotation * f.normal;
      const Eigen::Vector3d down = rotation * f.down;
      sink.Face(b.center_in_world + 0.5 * block.size_m * normal, normal.cross(down), down, normal,
                0.5 * block.size_m, plain);
    }
  }

  // Obstacles.
  for (size_t i = 0; want_static && i < scenario_.obstacles.size(); ++i) {
    Material m;
    m.color = scenario_.obstacles[i].color;
    sink.Box(scenario_.obstacles[i].min, scenario_.obstacles[i].max, m);
  }

  // The demonstrator's arm: upper arm off the teacher's edge, forearm from
  // elbow to wrist, the hand around the palm and two finger slabs that close
  // on a held block's left and right faces. A bystander's arm is drawn the
  // same way from the far edge, holding nothing. Every arm is in the moving
  // layer, whether or not it moves this frame.
  for (const ArmState* drawn : {&state.arm, &state.bystander}) {
    const ArmState& arm = *drawn;
    if (!arm.present || !want_moving) continue;
    Material skin;
    skin.color = kSkin;
    Material sleeve;
    sleeve.color = kSleeve;
    Eigen::Vector3d forearm = arm.wrist_in_world - arm.elbow_in_world;
    if (forearm.norm() < 1e-6) forearm = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d shoulder = arm.elbow_in_world + arm.shoulder_from_elbow_m;
    sink.Beam(shoulder, arm.elbow_in_world, HorizontalSide(forearm), kUpperArmWidthM, kUpperArmWidthM,
              kUpperArmWidthM * 0.9, kUpperArmWidthM * 0.9, sleeve);
    sink.Beam(arm.elbow_in_world, arm.wrist_in_world, HorizontalSide(forearm), kForearmWidthAtElbowM,
              kForearmThicknessAtElbowM, kForearmWidthAtWristM, kForearmThicknessAtWristM, skin);

    Eigen::Vector3d hand_direction = arm.palm_in_world - arm.wrist_in_world;
    if (hand_direction.norm() < 1e-6) hand_direction = forearm;
    hand_direction.normalize();
    const Eigen::Vector3d side = HorizontalSide(hand_direction);
    const Eigen::Vector3d hand_up = side.cross(hand_direction);
    sink.Beam(arm.wrist_in_world, arm.palm_in_world + kHandBeyondPalmM * hand_direction, side,
              arm.hand_width_m * 0.85, kHandThicknessM, arm.hand_width_m, kHandThicknessM, skin);

    const double grip = std::clamp(arm.grip, 0.0, 1.0);
    const BlockSpec* held =
        drawn == &state.arm && state.held_block >= 0 ? scenario_.FindBlock(state.held_block) : nullptr;
    for (int sign : {-1, 1}) {
      const Eigen::Vector3d root =
          arm.palm_in_world + sign * (0.5 * arm.hand_width_m - 0.5 * kFingerThicknessM) * side;
      Eigen::Vector3d tip;
      if (held != nullptr) {
        const BlockState& b = FindBlockState(state, held->id);
        Eigen::Vector3d block_x = b.world_from_block_rotation.normalized() * Eigen::Vector3d::UnitX();
        if (block_x.dot(side) < 0) block_x = -block_x;
        const double reach =
            0.5 * held->size_m + 0.5 * kFingerThicknessM + 0.001 + (1.0 - grip) * kFingerOpenGapM;
        // Fingertips at the palm's depth: the back half of the side faces.
        tip = b.center_in_world + sign * reach * block_x +
              Eigen::Vector3d(0, arm.palm_in_world.y() - b.center_in_world.y(), 0);
      } else {
        tip = arm.palm_in_world - kFingerReachM * hand_up +
              sign * (0.5 * arm.hand_width_m - 0.5 * kFingerThicknessM) * (1.0 - 0.6 * grip) * side;
      }
      sink.Beam(root, tip, hand_direction, kFingerWidthM, kFingerThicknessM, kFingerWidthM * 0.9,
                kFingerThicknessM, skin);
    }
  }
}

}  // namespace heed
