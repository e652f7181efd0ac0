#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "engine/core/status.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_state.h"
#include "engine/sim/scenario.h"

namespace heed {

struct DeskRendererOptions {
  // Sub-frame samples accumulated over the exposure when motion blur is on.
  int blur_samples = 6;
  bool Check(std::string* error) const;
};

// Renders the simulated desk as each scenario camera sees it: OpenGL 3.3 core
// into a framebuffer object of an EGL context on Mesa's surfaceless platform,
// read back to an 8-bit BGR image, then lens distortion, motion blur and
// sensor noise as the scenario's `imaging` asks. Deterministic: the same
// scenario, frame and camera give byte-identical images.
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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
