#include "engine/sim/desk_renderer.h"

#include <GL/glcorearb.h>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/options_check.h"
#include "engine/sim/egl_context.h"
#include "engine/sim/render_scene.h"

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTagImageSize = 10;  // apriltag_to_image of tag36h11
// The tag36h11 image is 10 cells across, its black square 8.
constexpr double kTagImageCells = 10.0;
constexpr double kTagBlackCells = 8.0;
const Eigen::Vector3f kBackground(0.22f, 0.22f, 0.24f);  // floor beyond the table

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
layout(location = 3) in vec2 face_uv;
layout(location = 4) in float tag_layer;
layout(location = 5) in float cells;
layout(location = 6) in float object_id;
uniform mat4 clip_from_world;
out vec3 v_normal;
out vec3 v_color;
out vec2 v_face_uv;
flat out float v_tag_layer;
flat out float v_cells;
flat out float v_object_id;
void main() {
  gl_Position = clip_from_world * vec4(position, 1.0);
  v_normal = normal;
  v_color = color;
  v_face_uv = face_uv;
  v_tag_layer = tag_layer;
  v_cells = cells;
  v_object_id = object_id;
}
)";

// Lambert shading with ambient; tagged faces look their cell up in the
// tag36h11 image with nearest-neighbour sampling (texelFetch), white
// outside the 10 x 10 image (the label around it). MSAA (when on)
// anti-aliases the triangles' edges only, and the black square's outline
// lies inside a face, so the lookup itself is taken at the four sample
// positions of the standard 4x MSAA pattern (rotated grid, pixel units) and
// averaged: the tag's edges are box filtered whatever msaa_samples is,
// which is why the corners stay as accurate without MSAA.
const char* kColorFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_color;
in vec2 v_face_uv;
flat in float v_tag_layer;
flat in float v_cells;
flat in float v_object_id;
uniform sampler2DArray tag_images;
uniform vec3 light_dir;
uniform float ambient;
out vec4 frag_color;
float TagValue(vec2 face_uv, int layer) {
  ivec2 cell = ivec2(floor(face_uv * v_cells + vec2(5.0)));
  if (cell.x < 0 || cell.y < 0 || cell.x >= 10 || cell.y >= 10) return 1.0;
  return texelFetch(tag_images, ivec3(cell, layer), 0).r;
}
void main() {
  vec3 albedo = v_color;
  if (v_tag_layer >= 0.0) {
    int layer = int(v_tag_layer + 0.5);
    vec2 du = dFdx(v_face_uv);
    vec2 dv = dFdy(v_face_uv);
    float value = TagValue(v_face_uv - 0.125 * du - 0.375 * dv, layer) +
                  TagValue(v_face_uv + 0.375 * du - 0.125 * dv, layer) +
                  TagValue(v_face_uv - 0.375 * du + 0.125 * dv, layer) +
                  TagValue(v_face_uv + 0.125 * du + 0.375 * dv, layer);
    albedo = vec3(0.25 * value);
  }
  float lambert = max(dot(normalize(v_normal), light_dir), 0.0);
  frag_color = vec4(albedo * (ambient + (1.0 - ambient) * lambert), 1.0);
}
)";

const char* kIdFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_color;
in vec2 v_face_uv;
flat in float v_tag_layer;
flat in float v_cells;
flat in float v_object_id;
out uint frag_id;
void main() {
  frag_id = uint(v_object_id + 0.5);
}
)";

GLuint CompileShader(GLenum type, const char* source, const char* name) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("GL: glCompileShader(") + name + ") failed: " + log);
  }
  return shader;
}

GLuint LinkProgram(const char* fragment_source, const char* name) {
  GLuint vertex = CompileShader(GL_VERTEX_SHADER, kVertexShader, "vertex");
  GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, fragment_source, name);
  GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("GL: glLinkProgram(") + name + ") failed: " + log);
  }
  return program;
}

void CheckFramebuffer(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04X", status);
    throw std::runtime_error(std::string("GL: glCheckFramebufferStatus(") + what + ") returned " + code);
  }
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Standard normal quantiles at the centres of 65536 equal-probability
// bins: a 16-bit uniform index into it draws a normal deviate (truncated
// at +-4.3 sigma), a table lookup instead of cv::RNG's per-value normal
// generator, which cost ~30 ms per 640x480 frame here. Built once per
// process by Newton's method on erfc (deterministic, no platform RNG).
constexpr int kNormalTableBits = 16;
const std::vector<float>& NormalQuantiles() {
  static const std::vector<float> table = [] {
    const int n = 1 << kNormalTableBits;
    std::vector<float> q(static_cast<size_t>(n));
    double x = 0.0;
    // The upper half from the median outwards; the lower half mirrors it.
    for (int k = n / 2; k < n; ++k) {
      const double p = (k + 0.5) / n;
      for (int iteration = 0; iteration < 50; ++iteration) {
        const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi);
        const double step = (cdf - p) / pdf;
        x -= step;
        if (std::abs(step) < 1e-12) break;
      }
      q[static_cast<size_t>(k)] = static_cast<float>(x);
      q[static_cast<size_t>(n - 1 - k)] = static_cast<float>(-x);
    }
    return q;
  }();
  return table;
}

// Between the exposure's average and the noise, gray levels are carried as
// 16-bit fixed point, kFixedOne units a level (CV_16UC3): the average of
// up to 16 8-bit samples keeps its fractions, a static 8-bit pixel is
// exact, and the composite-and-noise pass is integer arithmetic on half the
// bytes of the float images it replaced.
constexpr int kFixedShift = 8;
constexpr double kFixedOne = 1 << kFixedShift;

// sigma * kFixedOne times each normal quantile, rounded: the noise in the
// fixed-point unit, one table lookup per channel value. Empty for sigma 0.
std::vector<int32_t> FixedNoiseTable(double sigma) {
  std::vector<int32_t> table;
  if (!(sigma > 0)) return table;
  const std::vector<float>& quantiles = NormalQuantiles();
  table.resize(quantiles.size());
  for (size_t i = 0; i < quantiles.size(); ++i) {
    table[i] = static_cast<int32_t>(std::lround(sigma * kFixedOne * quantiles[i]));
  }
  return table;
}

// o[i] = clamp(round(s[i] / kFixedOne + noise[i] / kFixedOne), 0, 255):
// the fixed-point average plus its noise, rounded half up to 8 bits.
void QuantizeRun(const uint16_t* s, const int32_t* noise, uint8_t* o, int n) {
  int i = 0;
#if CV_SIMD
  const int lanes = cv::v_uint16::nlanes;
  const cv::v_int32 half = cv::vx_setall_s32(1 << (kFixedShift - 1));
  for (; i + lanes <= n; i += lanes) {
    cv::v_uint32 s0, s1;
    cv::v_expand(cv::vx_load(s + i), s0, s1);
    const cv::v_int32 r0 = (cv::v_reinterpret_as_s32(s0) + cv::vx_load(noise + i) + half) >> kFixedShift;
    const cv::v_int32 r1 =
        (cv::v_reinterpret_as_s32(s1) + cv::vx_load(noise + i + lanes / 2) + half) >> kFixedShift;
    cv::v_pack_u_store(o + i, cv::v_pack(r0, r1));
  }
#endif
  for (; i < n; ++i) {
    const int v = (static_cast<int>(s[i]) + noise[i] + (1 << (kFixedShift - 1))) >> kFixedShift;
    o[i] = static_cast<uint8_t>(std::clamp(v, 0, 255));
  }
}

// out = round(image + noise) saturated to 8 bits, where image is the
// fixed-point `base` (CV_16UC3) except inside `box`, where it is `region`,
// and noise is a normal deviate times sigma per channel (`noise_table`,
// FixedNoiseTable; empty for none) drawn from a SplitMix64 stream started
// at `seed` (four 16-bit quantile indices per draw), in row-major order
// over the whole image so that the noise does not depend on the box. One
// pass over the image: a row of noise, then the vectorised sum, rounding
// and saturation (`row_noise` is the caller's buffer, kept between frames).
void AddNoiseAndQuantize(const cv::Mat& base, const cv::Mat* region, const cv::Rect& box,
                         const std::vector<int32_t>& noise_table, uint64_t seed,
                         std::vector<int32_t>* row_noise, cv::Mat* out) {
  const int channels = base.channels();
  const int width = base.cols * channels;
  row_noise->assign(static_cast<size_t>(width) + 3, 0);
  int32_t* noise = row_noise->data();
  uint64_t state = seed;
  const bool with_noise = !noise_table.empty();
  const bool with_region = region != nullptr && !box.empty();
  for (int v = 0; v < base.rows; ++v) {
    if (with_noise) {
      // Four values per draw; a row's last draw may spill into the padding,
      // and the next row starts a new draw, so the stream is the same for
      // every box.
      for (int i = 0; i < width; i += 4) {
        state += 0x9E3779B97F4A7C15ull;
        uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        noise[i] = noise_table[z & 0xFFFF];
        noise[i + 1] = noise_table[(z >> 16) & 0xFFFF];
        noise[i + 2] = noise_table[(z >> 32) & 0xFFFF];
        noise[i + 3] = noise_table[z >> 48];
      }
    }
    const uint16_t* b = base.ptr<uint16_t>(v);
    uint8_t* o = out->ptr<uint8_t>(v);
    if (!with_region || v < box.y || v >= box.y + box.height) {
      QuantizeRun(b, noise, o, width);
      continue;
    }
    const int r0 = box.x * channels;
    const int r1 = (box.x + box.width) * channels;
    QuantizeRun(b, noise, o, r0);
    QuantizeRun(region->ptr<uint16_t>(v - box.y), noise + r0, o + r0, r1 - r0);
    QuantizeRun(b + r1, noise + r1, o + r1, width - r1);
  }
}

bool SameVector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a == b; }

bool SameArm(const ArmState& a, const ArmState& b) {
  if (a.present != b.present) return false;
  if (!a.present) return true;
  return SameVector(a.palm_in_world, b.palm_in_world) && SameVector(a.wrist_in_world, b.wrist_in_world) &&
         SameVector(a.elbow_in_world, b.elbow_in_world) && a.grip == b.grip &&
         a.hand_width_m == b.hand_width_m && SameVector(a.shoulder_from_elbow_m, b.shoulder_from_elbow_m);
}

// Two desk states that draw the same picture (then one render serves all
// the exposure's samples, and the average is that render exactly).
bool SameScene(const DeskState& a, const DeskState& b) {
  if (a.blocks.size() != b.blocks.size() || a.held_block != b.held_block) return false;
  for (size_t i = 0; i < a.blocks.size(); ++i) {
    if (a.blocks[i].id != b.blocks[i].id ||
        !SameVector(a.blocks[i].center_in_world, b.blocks[i].center_in_world) ||
        a.blocks[i].world_from_block_rotation.coeffs() != b.blocks[i].world_from_block_rotation.coeffs()) {
      return false;
    }
  }
  return SameArm(a.arm, b.arm) && SameArm(a.bystander, b.bystander);
}

// Point-in-convex-polygon for a quad given in either winding.
bool InsideQuad(const std::array<Eigen::Vector2d, 4>& q, const Eigen::Vector2d& p) {
  int sign = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d e = q[(k + 1) % 4] - q[k];
    const Eigen::Vector2d d = p - q[k];
    const double cross = e.x() * d.y() - e.y() * d.x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

}  // namespace

bool DeskRendererOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (blur_samples < 1) return fail("blur_samples must be >= 1, got " + std::to_string(blur_samples));
  if (!(max_blur_step_px > 0)) return fail("max_blur_step_px must be > 0");
  if (msaa_samples < 1 || msaa_samples > 16) {
    return fail("msaa_samples must be in 1..16, got " + std::to_string(msaa_samples));
  }
  if (!(facing_max_angle_deg > 0 && facing_max_angle_deg <= 90)) {
    return fail("facing_max_angle_deg must be in (0, 90], got " + std::to_string(facing_max_angle_deg));
  }
  if (!(min_visible_fraction > 0 && min_visible_fraction <= 1)) {
    return fail("min_visible_fraction must be in (0, 1], got " + std::to_string(min_visible_fraction));
  }
  if (!(min_detectable_edge_px > 0)) {
    return fail("min_detectable_edge_px must be > 0, got " + std::to_string(min_detectable_edge_px));
  }
  if (!(max_canvas_scale >= 1)) {
    return fail("max_canvas_scale must be >= 1, got " + std::to_string(max_canvas_scale));
  }
  if (!(near_m > 0 && far_m > near_m)) {
    return fail("near_m and far_m must satisfy 0 < near_m < far_m, got " + std::to_string(near_m) + " and " +
                std::to_string(far_m));
  }
  return true;
}

// Per camera: the pinhole canvas the GL draws into and its framebuffers,
// and the remap from canvas to the distorted output image.
struct CameraTarget {
  CameraSpec spec;
  Rigid3d camera_from_world;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  // The canvas is a pinhole camera with the same focal lengths whose
  // principal point is shifted by the canvas margin.
  int canvas_width_px = 0;
  int canvas_height_px = 0;
  double canvas_cx = 0;
  double canvas_cy = 0;
  Eigen::Matrix4f clip_from_world = Eigen::Matrix4f::Identity();
  Eigen::Matrix4d clip_from_camera = Eigen::Matrix4d::Identity();
  // Canvas coordinates of every output pixel; empty without distortion.
  cv::Mat map_x;
  cv::Mat map_y;
  // The same maps in cv::remap's fixed-point form (CV_16SC2 and CV_16UC1,
  // 1/32 px), converted once: remap runs several times faster with them.
  cv::Mat remap_xy;
  cv::Mat remap_fraction;
  // Per output row, the smallest and largest canvas row map_y reads, so
  // that finding the output pixels which see a canvas box skips most rows.
  std::vector<float> row_min_y;
  std::vector<float> row_max_y;

  // The draw target of every colour render (the whole desk, or the moving
  // layer over a copy of the static layer).
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  // The static layer's multisampled colour and depth, kept between frames.
  GLuint static_fbo = 0, static_color = 0, static_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint id_fbo = 0, id_color = 0, id_depth = 0;

  // What the cached static layer holds: block_moving when it was drawn and
  // every block's state then (only the static blocks' poses are its key).
  bool static_valid = false;
  std::vector<bool> static_block_moving;
  std::vector<BlockState> static_blocks;
  cv::Mat static_canvas;  // CV_16UC3 fixed point, canvas size, resolved static layer
  cv::Mat static_image;   // CV_16UC3 fixed point, output size (distortion applied)

  // Per-frame buffers, kept so that a frame allocates only its output.
  cv::Mat canvas;  // CV_16UC3 canvas, equal to static_canvas outside the moving box
  // Storage (see Scratch) of: one sample's moving box as glReadPixels gives
  // it (CV_8UC3); the box's samples summed (CV_16UC3); the box averaged
  // over the exposure (CV_16UC3 fixed point); the output pixels that see
  // the box (CV_16UC3 fixed point).
  cv::Mat readback_storage;
  cv::Mat sum_storage;
  cv::Mat mean_storage;
  cv::Mat region_storage;
  cv::Mat readback;
  cv::Mat sum;
  cv::Mat mean;
  cv::Mat region;
  // The moving layer of every sample of the frame, one after the other
  // (uploaded in one go); sample k's triangles start at sample_first[k].
  std::vector<RenderVertex> moving_vertices;
  std::vector<size_t> sample_first;
};

namespace {

bool SamePose(const BlockState& a, const BlockState& b) {
  return a.id == b.id && a.center_in_world == b.center_in_world &&
         a.world_from_block_rotation.coeffs() == b.world_from_block_rotation.coeffs();
}

// The box of canvas pixels (GL window coordinates, whose rows are the
// canvas rows) that `vertices` can cover, with a 2 px margin for the
// multisample footprint; the whole canvas when a vertex is near or behind
// the camera (its projection is unbounded there). Empty for no vertices.
cv::Rect CanvasBox(const CameraTarget& target, const RenderVertex* begin, const RenderVertex* end,
                   double near_m) {
  const cv::Rect whole(0, 0, target.canvas_width_px, target.canvas_height_px);
  if (begin == end) return cv::Rect();
  float lo_x = 1e30f, lo_y = 1e30f, hi_x = -1e30f, hi_y = -1e30f;
  for (const RenderVertex* p = begin; p != end; ++p) {
    const RenderVertex& v = *p;
    const Eigen::Vector4f clip =
        target.clip_from_world * Eigen::Vector4f(v.position[0], v.position[1], v.position[2], 1.0f);
    if (!(clip.w() > near_m)) return whole;
    const float x = (clip.x() / clip.w() + 1.0f) * 0.5f * target.canvas_width_px;
    const float y = (clip.y() / clip.w() + 1.0f) * 0.5f * target.canvas_height_px;
    lo_x = std::min(lo_x, x);
    hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y);
    hi_y = std::max(hi_y, y);
  }
  const float limit = 1e7f;  // keeps the int conversion defined
  const int x0 = static_cast<int>(std::floor(std::max(lo_x, -limit))) - 2;
  const int y0 = static_cast<int>(std::floor(std::max(lo_y, -limit))) - 2;
  const int x1 = static_cast<int>(std::ceil(std::min(hi_x, limit))) + 2;
  const int y1 = static_cast<int>(std::ceil(std::min(hi_y, limit))) + 2;
  return cv::Rect(x0, y0, x1 - x0, y1 - y0) & whole;
}

// The output pixels whose bilinear remap reads any canvas pixel of `box`
// (with a 2 px margin for the fixed-point map's rounding); outside it the
// distorted image is the static layer's.
cv::Rect OutputBox(const CameraTarget& target, const cv::Rect& box) {
  if (box.empty() || target.map_x.empty()) return box;
  const float lo_x = box.x - 2.0f, hi_x = box.x + box.width + 1.0f;
  const float lo_y = box.y - 2.0f, hi_y = box.y + box.height + 1.0f;
  int u0 = target.map_x.cols, u1 = -1, v0 = target.map_x.rows, v1 = -1;
  for (int v = 0; v < target.map_x.rows; ++v) {
    if (target.row_max_y[v] < lo_y || target.row_min_y[v] > hi_y) continue;
    const float* mx = target.map_x.ptr<float>(v);
    const float* my = target.map_y.ptr<float>(v);
    for (int u = 0; u < target.map_x.cols; ++u) {
      if (mx[u] >= lo_x && mx[u] <= hi_x && my[u] >= lo_y && my[u] <= hi_y) {
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = v;
      }
    }
  }
  if (u1 < 0) return cv::Rect();
  return cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
}

// A continuous `size` image of `type` in `storage`, which grows only when
// it is too small: the moving box changes size every frame, its buffers
// need not be reallocated.
cv::Mat Scratch(cv::Mat* storage, const cv::Size& size, int type) {
  const size_t bytes = static_cast<size_t>(size.area()) * CV_ELEM_SIZE(type);
  if (storage->empty() || storage->total() * storage->elemSize() < bytes) {
    storage->create(1, static_cast<int>(bytes), CV_8UC1);
  }
  return cv::Mat(size, type, storage->data);
}

}  // namespace

// How far the fastest of the moving points (palm, wrist, elbow, every block
// centre) moves in the camera's image between two states, in pixels; a
// point behind the camera counts as a large move.
double MaxImageTravelPx(const CameraTarget& target, const DeskState& a, const DeskState& b) {
  const CameraIntrinsics& in = target.spec.intrinsics;
  double travel = 0;
  auto track = [&](const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    Eigen::Vector2d ua, ub;
    if (!ProjectToPixel(in, target.camera_from_world * pa, &ua) ||
        !ProjectToPixel(in, target.camera_from_world * pb, &ub)) {
      travel = std::max(travel, 1e6);
      return;
    }
    travel = std::max(travel, (ua - ub).norm());
  };
  for (const auto& [arm_a, arm_b] : {std::pair{&a.arm, &b.arm}, std::pair{&a.bystander, &b.bystander}}) {
    if (!arm_a->present && !arm_b->present) continue;
    track(arm_a->palm_in_world, arm_b->palm_in_world);
    track(arm_a->wrist_in_world, arm_b->wrist_in_world);
    track(arm_a->elbow_in_world, arm_b->elbow_in_world);
  }
  for (size_t i = 0; i < a.blocks.size() && i < b.blocks.size(); ++i) {
    track(a.blocks[i].center_in_world, b.blocks[i].center_in_world);
  }
  return travel;
}

struct DeskRenderer::Impl {
  Scenario scenario;
  DeskRendererOptions options;
  EglContext context;
  RenderScene scene;
  std::array<CameraTarget, 2> cameras;
  GLuint color_program = 0;
  GLuint id_program = 0;
  GLuint vertex_array = 0;
  GLuint vertex_buffer = 0;
  GLuint tag_texture = 0;
  GLint color_clip_location = -1;
  GLint id_clip_location = -1;
  int static_layer_renders = 0;
  std::vector<RenderVertex> static_vertices;  // reused between cache rebuilds
  std::vector<int32_t> noise_table;           // FixedNoiseTable of the scenario's sigma
  std::vector<int32_t> row_noise;             // AddNoiseAndQuantize's row buffer
  cv::Mat rgba_storage;                       // ReadColor's four-channel readback

  // The lighting the colour program draws with (SetLighting changes it).
  double ambient = 0;
  Eigen::Vector3d light_dir = Eigen::Vector3d::UnitZ();

  Impl(const Scenario& s, const DeskRendererOptions& o)
      : scenario(s),
        options(o),
        scene(s),
        noise_table(FixedNoiseTable(std::max(s.imaging.noise_sigma, 0.0))),
        ambient(s.imaging.ambient),
        light_dir(s.imaging.light_dir.normalized()) {}
  ~Impl();
  void SetLightUniforms();

  void Setup();
  void SetupCamera(CameraTarget* target, const CameraSpec& spec);
  CameraTarget& Camera(int camera);
  // Puts `vertices` into the one vertex buffer (the vertex array bound).
  void Upload(const std::vector<RenderVertex>& vertices);
  // The state every pass shares (viewport, depth test, no culling or
  // blending), `fbo` bound, and the colour or ID program with the camera's
  // projection.
  void BindPass(const CameraTarget& target, GLuint fbo, bool ids);
  // Uploads `vertices` and draws them into the camera's colour target
  // (msaa_fbo, cleared) or its ID buffer.
  void Draw(const CameraTarget& target, const std::vector<RenderVertex>& vertices, bool ids);
  // Colour pass of the uploaded vertices [first, first + count) into `fbo`
  // (whole canvas, or the scissor box when the caller enabled it);
  // clear=false draws over what is there.
  void DrawColor(const CameraTarget& target, GLuint fbo, size_t first, size_t count, bool clear);
  cv::Mat RenderCanvas(const CameraTarget& target, const DeskState& state);
  // Draws the static layer of `state` into the camera's cache.
  void RenderStaticLayer(CameraTarget* target, const DeskState& state, const std::vector<bool>& block_moving);
  // One sample of the moving layer (the uploaded vertices [first, first +
  // count)) inside `box`, over the static layer, read back into
  // target->readback.
  void RenderMovingBox(CameraTarget* target, const cv::Rect& box, size_t first, size_t count);
  // The framebuffer to read `fbo`'s colour in the box from: `fbo` itself
  // without MSAA (a resolve would be a copy of the same pixels), else the
  // resolve target after resolving the box into it.
  GLuint ReadTarget(const CameraTarget& target, GLuint fbo, GLint x0, GLint y0, GLint x1, GLint y1) const;
  // The bound read framebuffer's colour in the box (x, y, w, h) as 8-bit
  // BGR into `bgr` (allocated when it does not have that size).
  void ReadColor(GLint x, GLint y, GLsizei w, GLsizei h, cv::Mat* bgr);
  // Remaps a canvas to the output image (or copies it without distortion).
  static void Distort(const CameraTarget& target, const cv::Mat& canvas, cv::Mat* image);
  cv::Mat RenderIds(const CameraTarget& target, const DeskState& state);
};

// The exposure's average as a fixed-point image of the output size: `base`
// everywhere, except inside `box` where it is `region`.
struct DeskRenderer::ExposureParts {
  const cv::Mat* base = nullptr;
  const cv::Mat* region = nullptr;
  cv::Rect box;
  cv::Mat whole;
};

DeskRenderer::Impl::~Impl() {
  try {
    context.MakeCurrent();
  } catch (const std::exception&) {
    return;  // nothing can be freed without the context; EGL frees it with the context
  }
  for (auto& c : cameras) {
    const GLuint fbos[4] = {c.msaa_fbo, c.static_fbo, c.resolve_fbo, c.id_fbo};
    glDeleteFramebuffers(4, fbos);
    const GLuint rbs[7] = {c.msaa_color,    c.msaa_depth, c.static_color, c.static_depth,
                           c.resolve_color, c.id_color,   c.id_depth};
    glDeleteRenderbuffers(7, rbs);
  }
  glDeleteTextures(1, &tag_texture);
  glDeleteBuffers(1, &vertex_buffer);
  glDeleteVertexArrays(1, &vertex_array);
  glDeleteProgram(color_program);
  glDeleteProgram(id_program);
}

void DeskRenderer::Impl::Setup() {
  color_program = LinkProgram(kColorFragmentShader, "color fragment");
  id_program = LinkProgram(kIdFragmentShader, "id fragment");
  color_clip_location = glGetUniformLocation(color_program, "clip_from_world");
  id_clip_location = glGetUniformLocation(id_program, "clip_from_world");

  glGenVertexArrays(1, &vertex_array);
  glBindVertexArray(vertex_array);
  glGenBuffers(1, &vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer);
  const GLsizei stride = sizeof(RenderVertex);
  auto attribute = [&](GLuint index, GLint size, size_t offset) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, offsetof(RenderVertex, position));
  attribute(1, 3, offsetof(RenderVertex, normal));
  attribute(2, 3, offsetof(RenderVertex, color));
  attribute(3, 2, offsetof(RenderVertex, face_uv));
  attribute(4, 1, offsetof(RenderVertex, tag_layer));
  attribute(5, 1, offsetof(RenderVertex, cells));
  attribute(6, 1, offsetof(RenderVertex, object_id));
  ThrowOnGlError("vertex array setup");

  // The tag images, one layer each, straight from the AprilTag library so
  // the bit patterns are the detector's own.
  const std::vector<int>& tag_ids = scene.tag_ids();
  apriltag_family_t* family = tag36h11_create();
  std::vector<uint8_t> texels(
      static_cast<size_t>(kTagImageSize * kTagImageSize) * std::max<size_t>(tag_ids.size(), 1), 255);
  for (size_t layer = 0; layer < tag_ids.size(); ++layer) {
    const int id = tag_ids[layer];
    if (id < 0 || id >= static_cast<int>(family->ncodes)) {
      tag36h11_destroy(family);
      throw std::invalid_argument("DeskRenderer: tag id " + std::to_string(id) + " is not in tag36h11 (0.." +
                                  std::to_string(family->ncodes - 1) + ")");
    }
    image_u8_t* image = apriltag_to_image(family, id);
    for (int y = 0; y < kTagImageSize; ++y) {
      for (int x = 0; x < kTagImageSize; ++x) {
        texels[(layer * kTagImageSize + y) * kTagImageSize + x] = image->buf[y * image->stride + x];
      }
    }
    image_u8_destroy(image);
  }
  tag36h11_destroy(family);
  glGenTextures(1, &tag_texture);
  glBindTexture(GL_TEXTURE_2D_ARRAY, tag_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R8, kTagImageSize, kTagImageSize,
               static_cast<GLsizei>(std::max<size_t>(tag_ids.size(), 1)), 0, GL_RED, GL_UNSIGNED_BYTE,
               texels.data());
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
  ThrowOnGlError("glTexImage3D(tag images)");

  glUseProgram(color_program);
  glUniform1i(glGetUniformLocation(color_program, "tag_images"), 0);
  SetLightUniforms();

  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (max_samples < options.msaa_samples) {
    throw std::runtime_error(
        "GL: GL_MAX_SAMPLES is " + std::to_string(max_samples) +
        ", below DeskRendererOptions::msaa_samples = " + std::to_string(options.msaa_samples));
  }
  for (int i = 0; i < 2; ++i) SetupCamera(&cameras[i], scenario.cameras[i]);
}

void DeskRenderer::Impl::SetLightUniforms() {
  glUseProgram(color_program);
  glUniform3f(glGetUniformLocation(color_program, "light_dir"), static_cast<float>(light_dir.x()),
              static_cast<float>(light_dir.y()), static_cast<float>(light_dir.z()));
  glUniform1f(glGetUniformLocation(color_program, "ambient"), static_cast<float>(ambient));
  ThrowOnGlError("shader uniforms");
}

void DeskRenderer::Impl::SetupCamera(CameraTarget* target, const CameraSpec& spec) {
  const CameraIntrinsics& in = spec.intrinsics;
  if (in.width_px <= 0 || in.height_px <= 0 || !(in.fx > 0) || !(in.fy > 0)) {
    throw std::invalid_argument("DeskRenderer: camera '" + spec.name +
                                "' needs a positive size and focal lengths");
  }
  target->spec = spec;
  target->camera_from_world = spec.CameraFromWorld();
  target->position_in_world = spec.position;
  target->canvas_width_px = in.width_px;
  target->canvas_height_px = in.height_px;
  target->canvas_cx = in.cx;
  target->canvas_cy = in.cy;

  if (in.HasDistortion()) {
    // Where each output pixel's ray meets the pinhole image: the inverse of
    // the distortion, by cv::undistortPoints iterated to convergence.
    std::vector<cv::Point2f> distorted;
    distorted.reserve(static_cast<size_t>(in.width_px) * in.height_px);
    for (int v = 0; v < in.height_px; ++v) {
      for (int u = 0; u < in.width_px; ++u)
        distorted.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
    const cv::Matx33d k(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
    const std::vector<double> d(in.distortion.begin(), in.distortion.end());
    std::vector<cv::Point2f> normalised;
    cv::undistortPoints(distorted, normalised, k, d, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9));
    double min_u = 1e300, min_v = 1e300, max_u = -1e300, max_v = -1e300;
    for (const auto& p : normalised) {
      min_u = std::min(min_u, in.fx * p.x + in.cx);
      max_u = std::max(max_u, in.fx * p.x + in.cx);
      min_v = std::min(min_v, in.fy * p.y + in.cy);
      max_v = std::max(max_v, in.fy * p.y + in.cy);
    }
    // A margin of 3 px for the bilinear remap, then the cap on canvas size.
    const double limit_u = 0.5 * (options.max_canvas_scale - 1.0) * in.width_px;
    const double limit_v = 0.5 * (options.max_canvas_scale - 1.0) * in.height_px;
    min_u = std::max(min_u - 3.0, -limit_u);
    min_v = std::max(min_v - 3.0, -limit_v);
    max_u = std::min(max_u + 3.0, in.width_px - 1 + limit_u);
    max_v = std::min(max_v + 3.0, in.height_px - 1 + limit_v);
    const int offset_u = -static_cast<int>(std::floor(min_u));
    const int offset_v = -static_cast<int>(std::floor(min_v));
    target->canvas_cx = in.cx + offset_u;
    target->canvas_cy = in.cy + offset_v;
    target->canvas_width_px = static_cast<int>(std::ceil(max_u)) + offset_u + 1;
    target->canvas_height_px = static_cast<int>(std::ceil(max_v)) + offset_v + 1;
    target->map_x.create(in.height_px, in.width_px, CV_32F);
    target->map_y.create(in.height_px, in.width_px, CV_32F);
    size_t i = 0;
    for (int v = 0; v < in.height_px; ++v) {
      for (int u = 0; u < in.width_px; ++u, ++i) {
        target->map_x.at<float>(v, u) = static_cast<float>(in.fx * normalised[i].x + target->canvas_cx);
        target->map_y.at<float>(v, u) = static_cast<float>(in.fy * normalised[i].y + target->canvas_cy);
      }
    }
    cv::convertMaps(target->map_x, target->map_y, target->remap_xy, target->remap_fraction, CV_16SC2);
    target->row_min_y.resize(in.height_px);
    target->row_max_y.resize(in.height_px);
    for (int v = 0; v < in.height_px; ++v) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(target->map_y.row(v), &lo, &hi);
      target->row_min_y[v] = static_cast<float>(lo);
      target->row_max_y[v] = static_cast<float>(hi);
    }
  }

  // Projection from K: OpenCV puts pixel centres at integer coordinates, GL
  // at +0.5, so u_gl = u_cv + 0.5. The rows are laid out top-down (image
  // row v is GL row v counting from the framebuffer's bottom), so
  // glReadPixels returns the image the right way up without a flip; the
  // mirrored winding is why the front faces are counter-clockwise (BindPass).
  const double w = target->canvas_width_px;
  const double h = target->canvas_height_px;
  const double n = options.near_m;
  const double f = options.far_m;
  Eigen::Matrix4d clip_from_camera = Eigen::Matrix4d::Zero();
  clip_from_camera(0, 0) = 2.0 * in.fx / w;
  clip_from_camera(0, 2) = 2.0 * (target->canvas_cx + 0.5) / w - 1.0;
  clip_from_camera(1, 1) = 2.0 * in.fy / h;
  clip_from_camera(1, 2) = 2.0 * (target->canvas_cy + 0.5) / h - 1.0;
  clip_from_camera(2, 2) = (f + n) / (f - n);
  clip_from_camera(2, 3) = -2.0 * f * n / (f - n);
  clip_from_camera(3, 2) = 1.0;
  target->clip_from_camera = clip_from_camera;
  target->clip_from_world = (clip_from_camera * target->camera_from_world.matrix()).cast<float>();

  const GLsizei cw = target->canvas_width_px;
  const GLsizei ch = target->canvas_height_px;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (cw > max_size || ch > max_size) {
    throw std::runtime_error("GL: camera '" + spec.name + "' canvas " + std::to_string(cw) + "x" +
                             std::to_string(ch) + " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                             std::to_string(max_size));
  }
  auto renderbuffer = [&](GLuint* rb, GLenum format, int samples) {
    glGenRenderbuffers(1, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, *rb);
    if (samples > 1) {
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, cw, ch);
    } else {
      glRenderbufferStorage(GL_RENDERBUFFER, format, cw, ch);
    }
  };
  const int samples = options.msaa_samples;
  glGenFramebuffers(1, &target->msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, target->msaa_fbo);
  renderbuffer(&target->msaa_color, GL_RGBA8, samples);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target->msaa_color);
  renderbuffer(&target->msaa_depth, GL_DEPTH_COMPONENT24, samples);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, target->msaa_depth);
  CheckFramebuffer("multisampled colour");

  glGenFramebuffers(1, &target->static_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, target->static_fbo);
  renderbuffer(&target->static_color, GL_RGBA8, samples);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target->static_color);
  renderbuffer(&target->static_depth, GL_DEPTH_COMPONENT24, samples);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, target->static_depth);
  CheckFramebuffer("static layer");

  glGenFramebuffers(1, &target->resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, target->resolve_fbo);
  renderbuffer(&target->resolve_color, GL_RGBA8, 1);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target->resolve_color);
  CheckFramebuffer("resolved colour");

  glGenFramebuffers(1, &target->id_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, target->id_fbo);
  renderbuffer(&target->id_color, GL_R32UI, 1);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target->id_color);
  renderbuffer(&target->id_depth, GL_DEPTH_COMPONENT24, 1);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, target->id_depth);
  CheckFramebuffer("object ids");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ThrowOnGlError("camera framebuffers");
}

CameraTarget& DeskRenderer::Impl::Camera(int camera) {
  if (camera < 0 || camera > 1) {
    throw std::invalid_argument("DeskRenderer: camera index " + std::to_string(camera) +
                                " does not exist; a scenario has cameras 0 (" + scenario.cameras[0].name +
                                ") and 1 (" + scenario.cameras[1].name + ")");
  }
  return cameras[static_cast<size_t>(camera)];
}

void DeskRenderer::Impl::Upload(const std::vector<RenderVertex>& vertices) {
  glBindVertexArray(vertex_array);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(RenderVertex)),
               vertices.data(), GL_STREAM_DRAW);
}

void DeskRenderer::Impl::BindPass(const CameraTarget& target, GLuint fbo, bool ids) {
  glViewport(0, 0, target.canvas_width_px, target.canvas_height_px);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // Every solid is closed and convex and its faces wind clockwise seen
  // from outside (RenderScene), which the projection's mirrored rows make
  // counter-clockwise in window coordinates: the faces turned away from
  // the camera are hidden behind its front faces and need not be shaded.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  if (ids) {
    glDisable(GL_MULTISAMPLE);
    glUseProgram(id_program);
    glUniformMatrix4fv(id_clip_location, 1, GL_FALSE, target.clip_from_world.data());
  } else {
    glEnable(GL_MULTISAMPLE);
    glUseProgram(color_program);
    glUniformMatrix4fv(color_clip_location, 1, GL_FALSE, target.clip_from_world.data());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, tag_texture);
  }
}

void DeskRenderer::Impl::Draw(const CameraTarget& target, const std::vector<RenderVertex>& vertices,
                              bool ids) {
  Upload(vertices);
  if (!ids) {
    DrawColor(target, target.msaa_fbo, 0, vertices.size(), true);
    return;
  }
  BindPass(target, target.id_fbo, true);
  const GLuint zero[4] = {0, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
  ThrowOnGlError("glDrawArrays(object ids)");
}

void DeskRenderer::Impl::DrawColor(const CameraTarget& target, GLuint fbo, size_t first, size_t count,
                                   bool clear) {
  BindPass(target, fbo, false);
  if (clear) {
    glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glDrawArrays(GL_TRIANGLES, static_cast<GLint>(first), static_cast<GLsizei>(count));
  ThrowOnGlError("glDrawArrays(colour)");
}

cv::Mat DeskRenderer::Impl::RenderCanvas(const CameraTarget& target, const DeskState& state) {
  Draw(target, scene.Triangles(state), false);
  const GLsizei w = target.canvas_width_px;
  const GLsizei h = target.canvas_height_px;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ReadTarget(target, target.msaa_fbo, 0, 0, w, h));
  cv::Mat canvas;
  ReadColor(0, 0, w, h, &canvas);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ThrowOnGlError("glReadPixels(colour)");
  return canvas;
}

cv::Mat DeskRenderer::Impl::RenderIds(const CameraTarget& target, const DeskState& state) {
  Draw(target, scene.Triangles(state), true);
  cv::Mat ids(target.canvas_height_px, target.canvas_width_px, CV_32SC1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target.id_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, target.canvas_width_px, target.canvas_height_px, GL_RED_INTEGER, GL_UNSIGNED_INT,
               ids.data);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ThrowOnGlError("glReadPixels(object ids)");
  return ids;
}

void DeskRenderer::Impl::Distort(const CameraTarget& target, const cv::Mat& canvas, cv::Mat* image) {
  if (target.map_x.empty()) {
    canvas.copyTo(*image);
    return;
  }
  cv::remap(canvas, *image, target.remap_xy, target.remap_fraction, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(0, 0, 0));
}

GLuint DeskRenderer::Impl::ReadTarget(const CameraTarget& target, GLuint fbo, GLint x0, GLint y0, GLint x1,
                                      GLint y1) const {
  if (options.msaa_samples == 1) return fbo;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.resolve_fbo);
  glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  return target.resolve_fbo;
}

void DeskRenderer::Impl::ReadColor(GLint x, GLint y, GLsizei w, GLsizei h, cv::Mat* bgr) {
  // GL_RGBA is the renderbuffer's own layout, which Mesa copies out as it
  // is; GL_BGR made it convert per pixel (render_bench: about 0.15 ms of
  // CPU per camera frame more). OpenCV swaps the channels instead.
  const cv::Mat rgba = Scratch(&rgba_storage, cv::Size(w, h), CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::cvtColor(rgba, *bgr, cv::COLOR_RGBA2BGR);
}

void DeskRenderer::Impl::RenderStaticLayer(CameraTarget* target, const DeskState& state,
                                           const std::vector<bool>& block_moving) {
  static_vertices.clear();
  scene.AppendTriangles(state, SceneLayer::kStatic, block_moving, &static_vertices);
  Upload(static_vertices);
  DrawColor(*target, target->static_fbo, 0, static_vertices.size(), true);
  const GLsizei w = target->canvas_width_px;
  const GLsizei h = target->canvas_height_px;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ReadTarget(*target, target->static_fbo, 0, 0, w, h));
  target->readback = Scratch(&target->readback_storage, cv::Size(w, h), CV_8UC3);
  ReadColor(0, 0, w, h, &target->readback);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ThrowOnGlError("glReadPixels(static layer)");
  target->readback.convertTo(target->static_canvas, CV_16UC3, kFixedOne);
  target->static_canvas.copyTo(target->canvas);
  Distort(*target, target->static_canvas, &target->static_image);
  target->static_valid = true;
  target->static_block_moving = block_moving;
  target->static_blocks = state.blocks;
  ++static_layer_renders;
}

void DeskRenderer::Impl::RenderMovingBox(CameraTarget* target, const cv::Rect& box, size_t first,
                                         size_t count) {
  const GLint x0 = box.x, y0 = box.y, x1 = box.x + box.width, y1 = box.y + box.height;
  // The static layer's samples (colour and depth) under the box, then the
  // moving layer over them: the depth test hides what a static object in
  // front occludes, exactly as when the whole desk is drawn at once.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target->static_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target->msaa_fbo);
  glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x0, y0, box.width, box.height);
  DrawColor(*target, target->msaa_fbo, first, count, false);
  // Mesa turns a scissored blit into a shader draw, an unscissored one of
  // the same format into a copy: the scissor goes off before the resolve.
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ReadTarget(*target, target->msaa_fbo, x0, y0, x1, y1));
  target->readback = Scratch(&target->readback_storage, box.size(), CV_8UC3);
  ReadColor(x0, y0, box.width, box.height, &target->readback);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ThrowOnGlError("glReadPixels(moving layer)");
}

DeskRenderer::DeskRenderer(const Scenario& scenario, DeskRendererOptions options) {
  CheckOptionsOrThrow(options, "DeskRendererOptions");
  impl_ = std::make_unique<Impl>(scenario, options);
  impl_->Setup();
}

DeskRenderer::~DeskRenderer() = default;

const std::string& DeskRenderer::gl_renderer() const { return impl_->context.renderer(); }

int DeskRenderer::static_layer_renders() const { return impl_->static_layer_renders; }

cv::Mat DeskRenderer::RenderState(int camera, const DeskState& state) {
  const CameraTarget& target = impl_->Camera(camera);
  impl_->context.MakeCurrent();
  cv::Mat canvas = impl_->RenderCanvas(target, state);
  if (target.map_x.empty()) return canvas;
  cv::Mat image;
  Impl::Distort(target, canvas, &image);
  return image;
}

void DeskRenderer::Expose(int camera, double t_s, const Demonstrator& demonstrator, ExposureParts* parts) {
  CameraTarget& target = impl_->Camera(camera);
  impl_->context.MakeCurrent();
  const Scenario& scenario = impl_->scenario;
  const ImagingSpec& imaging = scenario.imaging;

  // The shutter is open for `exposure` of the frame period, centred on the
  // frame time; each sample sits at the centre of its share of the window.
  std::vector<DeskState> states;
  const double window_s = imaging.exposure / scenario.fps;
  int samples = 1;
  if (imaging.motion_blur && imaging.exposure > 0 && impl_->options.blur_samples > 1) {
    const double travel_px = MaxImageTravelPx(target, demonstrator.StateAt(t_s - window_s / 2),
                                              demonstrator.StateAt(t_s + window_s / 2));
    samples = std::clamp(static_cast<int>(std::ceil(travel_px / impl_->options.max_blur_step_px)), 1,
                         impl_->options.blur_samples);
  }
  for (int i = 0; i < samples; ++i) {
    const double offset_s = samples == 1 ? 0.0 : window_s * ((i + 0.5) / samples - 0.5);
    states.push_back(demonstrator.StateAt(t_s + offset_s));
  }
  const bool still = std::all_of(states.begin(), states.end(),
                                 [&](const DeskState& s) { return SameScene(s, states.front()); });
  const int renders = still ? 1 : samples;

  // The exposure's average as a fixed-point image of the output size: `base`
  // everywhere, except inside `box` where it is `region`.
  const cv::Mat*& base = parts->base;
  const cv::Mat*& region = parts->region;
  cv::Rect& box = parts->box;
  cv::Mat& whole = parts->whole;
  if (!impl_->options.cache_static_layer) {
    // Integer sums of the 8-bit samples, then their mean in fixed point,
    // exactly as the cached path computes its box.
    cv::Mat mean;
    if (still) {
      impl_->RenderCanvas(target, states.front()).convertTo(mean, CV_16UC3, kFixedOne);
    } else {
      cv::Mat sum = cv::Mat::zeros(target.canvas_height_px, target.canvas_width_px, CV_16UC3);
      for (const auto& s : states) cv::add(sum, impl_->RenderCanvas(target, s), sum, cv::noArray(), CV_16U);
      sum.convertTo(mean, CV_16UC3, kFixedOne / samples);
    }
    Impl::Distort(target, mean, &whole);
    base = &whole;
  } else {
    // Moving this frame: every held block and every block whose pose is
    // not the same over the exposure and at the frames before and after.
    // The neighbouring frames keep a block that moves between frames but
    // not within the (possibly zero) exposure out of the static layer, so
    // the cache is rebuilt when a block starts and when it stops moving,
    // not once per frame.
    const size_t block_count = scenario.blocks.size();
    const DeskState before = demonstrator.StateAt(t_s - 1.0 / scenario.fps);
    const DeskState after = demonstrator.StateAt(t_s + 1.0 / scenario.fps);
    std::vector<bool> block_moving(block_count, false);
    const DeskState& first = states.front();
    if (first.blocks.size() != block_count) {
      throw std::invalid_argument("DeskRenderer: the demonstration's desk state has " +
                                  std::to_string(first.blocks.size()) + " blocks, scenario '" +
                                  scenario.name + "' has " + std::to_string(block_count));
    }
    for (size_t i = 0; i < block_count; ++i) {
      const BlockState& b = first.blocks[i];
      bool moving = i >= before.blocks.size() || i >= after.blocks.size() || !SamePose(b, before.blocks[i]) ||
                    !SamePose(b, after.blocks[i]);
      for (const DeskState& s : states) {
        moving = moving || i >= s.blocks.size() || s.blocks[i].held || s.held_block == b.id ||
                 !SamePose(b, s.blocks[i]);
      }
      block_moving[i] = moving;
    }
    bool cache_holds = target.static_valid && target.static_block_moving == block_moving;
    for (size_t i = 0; cache_holds && i < block_count; ++i) {
      cache_holds = block_moving[i] || SamePose(target.static_blocks[i], first.blocks[i]);
    }
    if (!cache_holds) impl_->RenderStaticLayer(&target, first, block_moving);

    std::vector<RenderVertex>& vertices = target.moving_vertices;
    std::vector<size_t>& first_of = target.sample_first;
    vertices.clear();
    first_of.assign(1, 0);
    cv::Rect canvas_box;
    for (int k = 0; k < renders; ++k) {
      impl_->scene.AppendTriangles(states[static_cast<size_t>(k)], SceneLayer::kMoving, block_moving,
                                   &vertices);
      first_of.push_back(vertices.size());
      canvas_box |= CanvasBox(target, vertices.data() + first_of[k], vertices.data() + first_of[k + 1],
                              impl_->options.near_m);
    }
    base = &target.static_image;
    if (!canvas_box.empty()) {
      // Every sample's triangles in one upload, one draw call per sample.
      impl_->Upload(vertices);
      auto render_sample = [&](int k) {
        impl_->RenderMovingBox(&target, canvas_box, first_of[k], first_of[k + 1] - first_of[k]);
      };
      // The samples' integer sum, then its mean in fixed point.
      target.mean = Scratch(&target.mean_storage, canvas_box.size(), CV_16UC3);
      if (renders == 1) {
        render_sample(0);
        target.readback.convertTo(target.mean, CV_16UC3, kFixedOne);
      } else {
        target.sum = Scratch(&target.sum_storage, canvas_box.size(), CV_16UC3);
        target.sum.setTo(cv::Scalar::all(0));
        for (int k = 0; k < renders; ++k) {
          render_sample(k);
          cv::add(target.sum, target.readback, target.sum, cv::noArray(), CV_16U);
        }
        target.sum.convertTo(target.mean, CV_16UC3, kFixedOne / renders);
      }
      if (target.map_x.empty()) {
        box = canvas_box;
        region = &target.mean;
      } else {
        // Only the output pixels that see the box are remapped; the rest
        // is the static layer's distorted image.
        target.mean.copyTo(target.canvas(canvas_box));
        box = OutputBox(target, canvas_box);
        if (!box.empty()) {
          target.region = Scratch(&target.region_storage, box.size(), CV_16UC3);
          cv::remap(target.canvas, target.region, target.remap_xy(box), target.remap_fraction(box),
                    cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
          region = &target.region;
        }
        target.static_canvas(canvas_box).copyTo(target.canvas(canvas_box));
      }
    }
  }
}

cv::Mat DeskRenderer::RenderFrame(int camera, int frame, const Demonstrator& demonstrator) {
  if (frame < 0)
    throw std::invalid_argument("DeskRenderer: frame must be >= 0, got " + std::to_string(frame));
  const Scenario& scenario = impl_->scenario;
  ExposureParts parts;
  Expose(camera, frame / scenario.fps, demonstrator, &parts);
  const cv::Mat* base = parts.base;
  const cv::Mat* region = parts.region;
  const cv::Rect box = parts.box;
  // Sensor noise, from a generator seeded by (scenario seed, camera, frame)
  // so that any frame can be rendered alone and always looks the same.
  const uint64_t seed =
      SplitMix64(SplitMix64(static_cast<uint64_t>(scenario.seed)) ^
                 SplitMix64((static_cast<uint64_t>(camera) << 40) ^ static_cast<uint64_t>(frame)));
  cv::Mat out(base->size(), CV_8UC3);
  AddNoiseAndQuantize(*base, region, box, impl_->noise_table, seed, &impl_->row_noise, &out);
  return out;
}

cv::Mat DeskRenderer::RenderExposure(int camera, double t_s, const Demonstrator& demonstrator) {
  ExposureParts parts;
  Expose(camera, t_s, demonstrator, &parts);
  cv::Mat out = parts.base->clone();
  if (parts.region != nullptr && !parts.box.empty()) parts.region->copyTo(out(parts.box));
  return out;
}

cv::Mat DeskRenderer::AddSensorNoise(int camera, int frame, const cv::Mat& exposure) {
  impl_->Camera(camera);
  if (exposure.type() != CV_16UC3) {
    throw std::invalid_argument("DeskRenderer::AddSensorNoise: expected a CV_16UC3 exposure");
  }
  // The same generator and seed as RenderFrame's noise.
  const uint64_t seed =
      SplitMix64(SplitMix64(static_cast<uint64_t>(impl_->scenario.seed)) ^
                 SplitMix64((static_cast<uint64_t>(camera) << 40) ^ static_cast<uint64_t>(frame)));
  cv::Mat out(exposure.size(), CV_8UC3);
  AddNoiseAndQuantize(exposure, nullptr, cv::Rect(), impl_->noise_table, seed, &impl_->row_noise, &out);
  return out;
}

void DeskRenderer::SetCameraPose(int camera, const Rigid3d& camera_from_world) {
  CameraTarget& target = impl_->Camera(camera);
  if (target.camera_from_world.matrix() == camera_from_world.matrix()) return;
  target.camera_from_world = camera_from_world;
  target.position_in_world = camera_from_world.inverse().translation();
  target.clip_from_world = (target.clip_from_camera * camera_from_world.matrix()).cast<float>();
  target.static_valid = false;
}

const Rigid3d& DeskRenderer::camera_from_world(int camera) const {
  return impl_->Camera(camera).camera_from_world;
}

void DeskRenderer::SetLighting(double ambient, const Eigen::Vector3d& light_dir) {
  const Eigen::Vector3d light = light_dir.normalized();
  if (ambient == impl_->ambient && light == impl_->light_dir) return;
  impl_->ambient = ambient;
  impl_->light_dir = light;
  impl_->context.MakeCurrent();
  impl_->SetLightUniforms();
  for (auto& c : impl_->cameras) c.static_valid = false;
}

double DeskRenderer::ImageTravelPx(int camera, const DeskState& a, const DeskState& b) {
  return MaxImageTravelPx(impl_->Camera(camera), a, b);
}

std::vector<TagView> DeskRenderer::TagViews(int camera, const DeskState& state) {
  const CameraTarget& target = impl_->Camera(camera);
  impl_->context.MakeCurrent();
  const cv::Mat ids = impl_->RenderIds(target, state);
  const std::vector<SceneTag> tags = impl_->scene.Tags(state);
  const CameraIntrinsics& in = target.spec.intrinsics;
  const DeskRendererOptions& options = impl_->options;
  const double cos_facing = std::cos(options.facing_max_angle_deg * kPi / 180.0);

  std::vector<TagView> views;
  views.reserve(tags.size());
  for (size_t i = 0; i < tags.size(); ++i) {
    const SceneTag& t = tags[i];
    TagView view;
    view.tag = t.tag;
    view.block = t.block;
    const std::array<Eigen::Vector3d, 4> corners = t.CornersInWorld();
    bool in_front = true;
    // The occlusion test covers the tag image with its one-cell white
    // border, 10 of the 8 black cells across: the detector needs that
    // border as much as the black square.
    std::array<Eigen::Vector2d, 4> canvas_corners;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = target.camera_from_world * corners[k];
      const Eigen::Vector3d border_in_world =
          t.center_in_world + kTagImageCells / kTagBlackCells * (corners[k] - t.center_in_world);
      const Eigen::Vector3d q = target.camera_from_world * border_in_world;
      if (!ProjectToPixel(in, p, &view.corners_px[k]) || q.z() <= 1e-9) {
        in_front = false;
        continue;
      }
      canvas_corners[k] =
          Eigen::Vector2d(in.fx * q.x() / q.z() + target.canvas_cx, in.fy * q.y() / q.z() + target.canvas_cy);
    }
    Eigen::Vector3d center_in_camera = target.camera_from_world * t.center_in_world;
    if (in_front) ProjectToPixel(in, center_in_camera, &view.center_px);
    const Eigen::Vector3d to_camera = (target.position_in_world - t.center_in_world).normalized();
    view.facing = t.normal_in_world.dot(to_camera) > cos_facing;
    view.in_image = in_front;
    if (in_front) {
      view.min_edge_px = 1e300;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d& c = view.corners_px[k];
        if (c.x() < 0 || c.y() < 0 || c.x() > in.width_px - 1 || c.y() > in.height_px - 1) {
          view.in_image = false;
        }
        view.min_edge_px = std::min(view.min_edge_px, (view.corners_px[(k + 1) % 4] - c).norm());
      }
    }
    if (in_front && view.facing) {
      // Pixel centres inside the projected tag image; the share of them
      // where the ID buffer shows this tag's own face.
      double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
      for (const auto& c : canvas_corners) {
        lo_x = std::min(lo_x, c.x());
        hi_x = std::max(hi_x, c.x());
        lo_y = std::min(lo_y, c.y());
        hi_y = std::max(hi_y, c.y());
      }
      const int x0 = std::max(0, static_cast<int>(std::ceil(lo_x)));
      const int y0 = std::max(0, static_cast<int>(std::ceil(lo_y)));
      const int x1 = std::min(ids.cols - 1, static_cast<int>(std::floor(hi_x)));
      const int y1 = std::min(ids.rows - 1, static_cast<int>(std::floor(hi_y)));
      long own = 0;
      long total = 0;
      const int own_id = TagObjectId(i);
      for (int y = y0; y <= y1; ++y) {
        const int* row = ids.ptr<int>(y);
        for (int x = x0; x <= x1; ++x) {
          if (!InsideQuad(canvas_corners, Eigen::Vector2d(x, y))) continue;
          ++total;
          if (row[x] == own_id) ++own;
        }
      }
      view.visible_fraction = total > 0 ? static_cast<double>(own) / total : 0.0;
    }
    view.unoccluded = view.in_image && view.visible_fraction >= options.min_visible_fraction;
    view.detectable = view.facing && view.unoccluded && view.min_edge_px >= options.min_detectable_edge_px;
    views.push_back(view);
  }
  return views;
}

}  // namespace heed
