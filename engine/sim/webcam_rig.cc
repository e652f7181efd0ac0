#include "engine/sim/webcam_rig.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/options_check.h"

namespace heed {
namespace {

uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double ScriptBegin(const Demonstrator& demonstrator) {
  const auto& timings = demonstrator.step_timings();
  return timings.empty() ? 0.0 : timings.front().begin_s;
}

}  // namespace

bool WebcamRigOptions::Check(std::string* error) const {
  if (!(max_band_step_px > 0)) {
    *error = "max_band_step_px must be > 0, got " + std::to_string(max_band_step_px);
    return false;
  }
  if (max_shutter_bands < 1) {
    *error = "max_shutter_bands must be >= 1, got " + std::to_string(max_shutter_bands);
    return false;
  }
  return true;
}

WebcamRig::WebcamRig(const Scenario& scenario, const Demonstrator& demonstrator, DeskRenderer* renderer,
                     WebcamRigOptions options)
    : scenario_(scenario),
      demonstrator_(demonstrator),
      renderer_(renderer),
      options_(options),
      events_(scenario, ScriptBegin(demonstrator)) {
  CheckOptionsOrThrow(options_, "WebcamRigOptions");
  const ImagingSpec& im = scenario.imaging;
  float_stage_ = im.defocus_px > 0 || im.vignetting > 0 || (im.flicker.on && im.flicker.depth > 0) ||
                 im.auto_exposure.on;
  plain_ = !im.AnyWebcamEffect() && scenario.events.empty();
  for (int c = 0; c < 2; ++c) {
    const CameraSpec& cam = scenario.cameras[static_cast<size_t>(c)];
    plain_ = plain_ && cam.time_offset_s == 0;
    if (im.auto_exposure.on) auto_exposure_[c] = std::make_unique<AutoExposure>(im.auto_exposure);
    link_[c] = std::make_unique<LinkCodec>(im.compression, scenario.fps);
    if (im.vignetting > 0) {
      vignetting_[c] =
          VignettingGain(cv::Size(cam.intrinsics.width_px, cam.intrinsics.height_px), im.vignetting);
    }
  }
}

WebcamRig::~WebcamRig() = default;

long long WebcamRig::link_bytes(int camera) const { return link_[static_cast<size_t>(camera)]->bytes_sent(); }

bool WebcamRig::Dropped(int camera, int frame) const {
  const double rate = scenario_.cameras[static_cast<size_t>(camera)].drop_rate;
  if (!(rate > 0) || frame <= 0) return false;
  const uint64_t h = Mix(Mix(static_cast<uint64_t>(scenario_.seed) ^ 0xD50Bull) ^
                         Mix((static_cast<uint64_t>(camera) << 40) ^ static_cast<uint64_t>(frame)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0) < rate;
}

double WebcamRig::CaptureTime(int camera, int frame) const {
  return frame / scenario_.fps + scenario_.cameras[static_cast<size_t>(camera)].time_offset_s;
}

void WebcamRig::PlaceAt(int camera, double t_s) {
  renderer_->SetCameraPose(camera, events_.CameraFromWorldAt(camera, t_s));
  renderer_->SetLighting(events_.AmbientAt(t_s), events_.LightDirAt(t_s));
}

cv::Mat WebcamRig::Take(int camera, int frame) {
  const size_t c = static_cast<size_t>(camera);
  const ImagingSpec& im = scenario_.imaging;
  const double t = CaptureTime(camera, frame);
  if (plain_) return renderer_->RenderFrame(camera, frame, demonstrator_);

  // Exposure: rolling shutter bands, each rendered (with motion blur) at
  // its rows' time.
  const int rows = scenario_.cameras[c].intrinsics.height_px;
  int bands = 1;
  const double rs = im.rolling_shutter_s;
  if (rs > 0) {
    const double t0 = RowTime(t, rs, 0, rows);
    const double t1 = RowTime(t, rs, rows - 1, rows);
    if (events_.CameraMovesWithin(camera, t0, t1) || events_.LightChangesWithin(t0, t1)) {
      bands = options_.max_shutter_bands;
    } else {
      const double travel =
          renderer_->ImageTravelPx(camera, demonstrator_.StateAt(t0), demonstrator_.StateAt(t1));
      bands = std::clamp(static_cast<int>(std::ceil(travel / options_.max_band_step_px)), 1,
                         options_.max_shutter_bands);
    }
  }
  last_bands_[c] = bands;
  cv::Mat exposure;
  if (bands == 1) {
    PlaceAt(camera, t);
    exposure = renderer_->RenderExposure(camera, t, demonstrator_);
  } else {
    for (int b = 0; b < bands; ++b) {
      const int r0 = b * rows / bands;
      const int r1 = (b + 1) * rows / bands;
      const double tb = RowTime(t, rs, (r0 + r1 - 1) / 2, rows);
      PlaceAt(camera, tb);
      cv::Mat band = renderer_->RenderExposure(camera, tb, demonstrator_);
      if (exposure.empty()) exposure.create(band.size(), band.type());
      band.rowRange(r0, r1).copyTo(exposure.rowRange(r0, r1));
    }
  }
  // Truth (TagViews) after this frame is at the frame's time.
  PlaceAt(camera, t);

  if (float_stage_) {
    cv::Mat f;
    exposure.convertTo(f, CV_32FC3, 1.0 / DeskRenderer::kExposureScale);
    // Optics.
    ApplyDefocus(im.defocus_px, &f);
    if (!vignetting_[c].empty()) cv::multiply(f, vignetting_[c], f);
    // Exposure: flicker per row at the row's time, then the gain.
    if (im.flicker.on && im.flicker.depth > 0) {
      std::vector<double> gain(static_cast<size_t>(f.rows));
      for (int r = 0; r < f.rows; ++r)
        gain[static_cast<size_t>(r)] = FlickerGain(im.flicker, RowTime(t, rs, r, f.rows));
      ApplyRowGains(gain, &f);
    }
    last_gain_[c] = auto_exposure_[c] ? auto_exposure_[c]->Apply(&f) : 1.0;
    f.convertTo(exposure, CV_16UC3, DeskRenderer::kExposureScale);
  }
  // Sensor, then link.
  const cv::Mat image = renderer_->AddSensorNoise(camera, frame, exposure);
  return link_[c]->Transmit(image);
}

WebcamFrame WebcamRig::Render(int frame) {
  if (frame < 0) throw std::invalid_argument("WebcamRig: frame must be >= 0, got " + std::to_string(frame));
  WebcamFrame out;
  out.frame = frame;
  const ImagingSpec& im = scenario_.imaging;
  // Frames whose state carries on (the gain loop, the H.264 reference
  // chain) are exposed even when dropped or skipped.
  const bool stateful = im.auto_exposure.on || im.compression.codec == CompressionSpec::Codec::kH264;
  for (int c = 0; c < 2; ++c) {
    const size_t ci = static_cast<size_t>(c);
    if (frame < next_frame_[ci] && stateful) {
      throw std::invalid_argument("WebcamRig: frame " + std::to_string(frame) + " after frame " +
                                  std::to_string(next_frame_[ci] - 1) +
                                  " (auto exposure and H.264 need the frames in order)");
    }
    if (stateful) {
      for (int k = next_frame_[ci]; k < frame; ++k) Take(c, k);
    }
    out.t_s[ci] = CaptureTime(c, frame);
    out.dropped[ci] = Dropped(c, frame);
    if (!out.dropped[ci] || stateful) {
      cv::Mat image = Take(c, frame);
      if (!out.dropped[ci]) out.image[ci] = image;
    }
    next_frame_[ci] = frame + 1;
  }
  return out;
}

}  // namespace heed
