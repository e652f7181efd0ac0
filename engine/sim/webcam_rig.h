#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/sim/camera_effects.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/link_codec.h"
#include "engine/sim/scenario.h"
#include "engine/sim/scene_events.h"

namespace heed {

struct WebcamRigOptions {
  // A rolling shutter is rendered as horizontal bands of rows, each at its
  // own time: as many bands as it takes for the fastest moving point to
  // move at most max_band_step_px between neighbouring bands (> 0, default
  // 1.0 px), at most max_shutter_bands (>= 1, default 16). While a camera
  // is knocked or the lighting changes during the readout, the most bands.
  double max_band_step_px = 1.0;
  int max_shutter_bands = 16;
  bool Check(std::string* error) const;
};

// One frame time of the two simulated webcams.
struct WebcamFrame {
  int frame = 0;
  // When each camera took its frame: frame / fps + its time_offset_s (the
  // middle row's time under a rolling shutter), as the stream stamps it.
  std::array<double, 2> t_s{0.0, 0.0};
  // 8-bit BGR as the link delivers it; empty where the frame was dropped.
  std::array<cv::Mat, 2> image;
  std::array<bool, 2> dropped{false, false};
};

// The scenario's two cameras as webcams (shared/spec/scenario.md, imaging,
// cameras[i].time_offset_s and drop_rate, events): each frame is rendered
// at the camera's own time, in the page's order of effects: optics
// (defocus, vignetting), exposure (rolling shutter as row bands rendered at
// their own times, flicker per row, auto exposure, motion blur), sensor
// (noise), link (MJPEG or H.264), then dropped or delivered. Camera bumps
// move the renderer's camera and light events change its lighting, so the
// renderer's TagViews after a frame give that frame's truth. Deterministic
// from the scenario's seed. A scenario with none of these effects gives
// exactly DeskRenderer::RenderFrame's images. Frames are rendered in
// increasing order (auto exposure and H.264 carry state from frame to
// frame); a skipped frame is still exposed and sent for their sake.
class WebcamRig {
 public:
  // `renderer` and `demonstrator` must outlive the rig. Throws
  // std::invalid_argument when the options fail Check().
  WebcamRig(const Scenario& scenario, const Demonstrator& demonstrator, DeskRenderer* renderer,
            WebcamRigOptions options = {});
  ~WebcamRig();

  WebcamFrame Render(int frame);

  // Whether camera `camera`'s frame `frame` never arrives (seeded; the
  // first frame of each camera always arrives).
  bool Dropped(int camera, int frame) const;
  double CaptureTime(int camera, int frame) const;
  const SceneEvents& events() const { return events_; }
  // Shutter bands rendered for the last frame of each camera (1 = global).
  int last_bands(int camera) const { return last_bands_[static_cast<size_t>(camera)]; }
  // Gain of each camera's auto exposure on its last frame (1 without).
  double last_gain(int camera) const { return last_gain_[static_cast<size_t>(camera)]; }
  // Compressed bytes each camera's link has sent.
  long long link_bytes(int camera) const;

 private:
  // Exposes, processes and sends frame `frame` of camera `camera`.
  cv::Mat Take(int camera, int frame);
  // Puts the renderer's camera and lighting at time t_s.
  void PlaceAt(int camera, double t_s);

  const Scenario& scenario_;
  const Demonstrator& demonstrator_;
  DeskRenderer* renderer_;
  WebcamRigOptions options_;
  SceneEvents events_;
  bool plain_ = true;         // no effect beyond RenderFrame's
  bool float_stage_ = false;  // defocus, vignetting, flicker or auto exposure
  std::array<int, 2> next_frame_{0, 0};
  std::array<int, 2> last_bands_{1, 1};
  std::array<double, 2> last_gain_{1.0, 1.0};
  std::array<std::unique_ptr<AutoExposure>, 2> auto_exposure_;
  std::array<std::unique_ptr<LinkCodec>, 2> link_;
  std::array<cv::Mat, 2> vignetting_;
};

}  // namespace heed
