#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/core/camera_model.h"
#include "engine/core/status.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_state.h"
#include "engine/sim/scenario.h"

namespace heed {

struct DeskRendererOptions {
  // Sub-frame samples accumulated over the exposure when motion blur is on;
  // at least 1, default 6.
  int blur_samples = 6;
  // Motion blur takes only as many of those samples as the exposure needs:
  // enough that the fastest moving point (hand, forearm, held block) moves
  // at most this far in the image between two samples. Pixels, > 0,
  // default 1.5. Frames where little moves then cost one or two renders.
  double max_blur_step_px = 1.5;
  // Multisample anti-aliasing samples per pixel (resolved before readback);
  // 1..16, default 1 (off). The tag images are supersampled in the shader
  // (four lookups per pixel) whatever this is, so MSAA smooths only the
  // silhouettes: render_bench BM_RenderFrameMsaa, 640x480, 94 tags over 8
  // frames of task 1 and both cameras, AprilTag corner error against the
  // true projection mean / p95 / max 0.134 / 0.267 / 0.82 px at 1 sample,
  // 0.131 / 0.267 / 0.78 px at 2 and at 4, all 94 found, while a moving
  // frame cost 7.5 ms at 1, 14.9 ms at 2 and 17.6 ms at 4 (llvmpipe).
  int msaa_samples = 1;
  // TagView::facing: largest angle between a tag's outward normal and the
  // ray to the camera, degrees, in (0, 90]; default 70.
  double facing_max_angle_deg = 70.0;
  // TagView::unoccluded: smallest fraction of the tag image's projected
  // pixels that must show the tag itself, in (0, 1]; default 0.99.
  double min_visible_fraction = 0.99;
  // TagView::detectable: shortest projected edge of the black square the
  // AprilTag library reliably decodes, pixels (> 0, default 14). Measured
  // on this renderer's images with tag36h11: at 16 px and above every view
  // decodes, at 12 px about half of them (1.5 px per cell).
  double min_detectable_edge_px = 14.0;
  // With lens distortion the pinhole image is rendered on a larger canvas;
  // its size is capped at this multiple of the image size (>= 1, default 3).
  double max_canvas_scale = 3.0;
  // Near and far clipping distances along the optical axis, metres;
  // 0 < near_m < far_m, defaults 0.02 and 20.
  double near_m = 0.02;
  double far_m = 20.0;
  // RenderFrame draws the static layer (table, markers, obstacles, every
  // block whose pose is the same over the exposure and the neighbouring
  // frames and that is not held) once per camera, keeps its multisampled
  // colour and depth, and per frame redraws only the moving layer (arms,
  // moving or held blocks) inside the box of the canvas it covers, depth
  // tested against the static layer. The cache is rebuilt whenever the
  // static layer's content changes (a block set down somewhere new). false
  // draws the whole desk for every sample, the reference the cached frames
  // are tested against. Default true.
  bool cache_static_layer = true;
  bool Check(std::string* error) const;
};

// Simulator truth about one AprilTag in a rendered view, for tests and the
// evaluation report (the recognizer never reads it).
struct TagView {
  int tag = -1;    // tag36h11 id
  int block = -1;  // block id, or -1 for a table marker
  // The black square's corners in pixels (OpenCV convention: pixel centres
  // at integers, distortion applied; the AprilTag library reports the same
  // points 0.5 px larger in x and y, its origin being the first pixel's
  // corner, AprilRobotics/apriltag#121) in the AprilTag library's detection order: counter-clockwise
  // from the tag's bottom-left as drawn, i.e. tag coordinates (-1, 1),
  // (1, 1), (1, -1), (-1, -1) with tag y pointing down in the tag image.
  std::array<Eigen::Vector2d, 4> corners_px;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  // Angle between the tag's outward normal and the ray to the camera is
  // below DeskRendererOptions::facing_max_angle_deg.
  bool facing = false;
  // All four corners in front of the camera and inside the image.
  bool in_image = false;
  // Fraction of the pixels inside the projected tag image (the black square
  // and its one-cell white border, which the detector needs too) that show
  // this tag's own face (ID-buffer pass); 0 when it does not face the
  // camera or nothing of it is in view.
  double visible_fraction = 0.0;
  // in_image and visible_fraction >= min_visible_fraction.
  bool unoccluded = false;
  // Shortest projected edge of the black square, pixels.
  double min_edge_px = 0.0;
  // facing, unoccluded and min_edge_px >= min_detectable_edge_px: a tag the
  // AprilTag library should find in this view.
  bool detectable = false;
};

// Renders the simulated desk as each scenario camera sees it: OpenGL 3.3 core
// into a framebuffer object of an EGL context on Mesa's surfaceless platform,
// read back to an 8-bit BGR image, then lens distortion, motion blur and
// sensor noise as the scenario's `imaging` asks. Deterministic: the same
// scenario, frame and camera give byte-identical images. Camera indices are
// 0 and 1; any other throws std::invalid_argument. Not thread-safe: one
// renderer is used from one thread at a time (it makes its own context
// current on each call).
class DeskRenderer {
 public:
  // Creates the GL context and uploads geometry and tag textures. Throws
  // std::runtime_error with the EGL/GL reason when no context can be made.
  DeskRenderer(const Scenario& scenario, DeskRendererOptions options = {});
  ~DeskRenderer();
  DeskRenderer(const DeskRenderer&) = delete;
  DeskRenderer& operator=(const DeskRenderer&) = delete;

  // One clean image of `state` from camera 0 or 1 (no blur, no noise).
  cv::Mat RenderState(int camera, const DeskState& state);
  // Frame `frame` of the demonstration as the camera records it: blur over
  // the exposure, then noise seeded by (scenario seed, camera, frame).
  cv::Mat RenderFrame(int camera, int frame, const Demonstrator& demonstrator);

  // The exposure of camera `camera` centred on time t_s (motion blur as
  // RenderFrame), before sensor noise: CV_16UC3, gray levels times
  // kExposureScale, lens distortion applied. RenderFrame(c, i, d) is
  // AddSensorNoise(c, i, RenderExposure(c, i / fps, d)).
  static constexpr double kExposureScale = 256.0;
  cv::Mat RenderExposure(int camera, double t_s, const Demonstrator& demonstrator);
  // Sensor noise seeded by (scenario seed, camera, frame), rounded to 8-bit BGR.
  cv::Mat AddSensorNoise(int camera, int frame, const cv::Mat& exposure);

  // Moves camera `camera` (a knocked camera, SceneEvents); the next renders
  // and TagViews use the new pose. The intrinsics stay.
  void SetCameraPose(int camera, const Rigid3d& camera_from_world);
  const Rigid3d& camera_from_world(int camera) const;
  // Changes the lighting (a light event) for every later render.
  void SetLighting(double ambient, const Eigen::Vector3d& light_dir);
  // How far the fastest moving point (arms, block centres) moves in the
  // camera's image between two states, pixels.
  double ImageTravelPx(int camera, const DeskState& a, const DeskState& b);

  // Every tag of the scene (table markers, then block faces in scenario
  // order) as camera `camera` sees it in `state`.
  std::vector<TagView> TagViews(int camera, const DeskState& state);

  // How often RenderFrame has drawn a camera's static layer since the
  // renderer was made (both cameras summed): a measure of how well the
  // cache holds, for tests and benchmarks.
  int static_layer_renders() const;

  // GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const;

 private:
  struct Impl;
  struct ExposureParts;
  void Expose(int camera, double t_s, const Demonstrator& demonstrator, ExposureParts* parts);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
