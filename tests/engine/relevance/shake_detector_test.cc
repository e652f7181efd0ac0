#include "engine/relevance/shake_detector.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFps = 30.0;

// Runs `frames` frames of positions from `position(t_s)` with tracker noise
// and every fifth frame unobserved (unless `all_observed`); returns the first
// frame recognised as a shake, or -1.
template <typename PositionAt>
int FirstRecognition(int frames, PositionAt position, uint32_t seed, int* shaking_frames = nullptr,
                     bool all_observed = false) {
  ShakeDetector detector;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  int first = -1;
  int shaking = 0;
  for (int frame = 0; frame < frames; ++frame) {
    const double t_s = frame / kFps;
    const Eigen::Vector3d p = position(t_s) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const ShakeUpdate update = detector.Update(frame, t_s, p, all_observed || frame % 5 != 4);
    if (update.recognised_now && first < 0) first = frame;
    if (update.shaking) ++shaking;
  }
  if (shaking_frames != nullptr) *shaking_frames = shaking;
  return first;
}

TEST(ShakeDetector, RecognisesADiagonalShake) {
  // 6 Hz, 2 cm, along the table's diagonal, from 1 s to 2.5 s.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const int first = FirstRecognition(
      120,
      [&](double t) -> Eigen::Vector3d {
        const double a = (t > 1.0 && t < 2.5) ? 0.02 * std::sin(2 * kPi * 6 * (t - 1.0)) : 0.0;
        return Eigen::Vector3d(0.1, 0.0, 0.03) + a * axis;
      },
      1);
  EXPECT_GE(first, 30);
  EXPECT_LE(first, 75);
}

TEST(ShakeDetector, SlowBackAndForthIsNotAShake) {
  // 1 Hz (half period 0.5 s): a deliberate back-and-forth, not a shake.
  int shaking = 0;
  const int first = FirstRecognition(
      150, [](double t) { return Eigen::Vector3d(0.05 * std::sin(2 * kPi * 1.0 * t), 0.0, 0.03); }, 2,
      &shaking);
  EXPECT_EQ(first, -1);
  EXPECT_EQ(shaking, 0);
}

TEST(ShakeDetector, SmallJitterIsNotAShake) {
  // 4 Hz but 5 mm: under the swing threshold (tracker noise, hand tremor).
  const int first = FirstRecognition(
      120, [](double t) { return Eigen::Vector3d(0.0, 0.0, 0.03 + 0.005 * std::sin(2 * kPi * 4.0 * t)); }, 3);
  EXPECT_EQ(first, -1);
}

TEST(ShakeDetector, SingleFrameGlitchesAreNotAShake) {
  // A resting block whose position jumps 3 cm for single frames (a bad
  // one-camera depth estimate): every fourth frame (the rhythm of a 4 Hz
  // shake), then every other frame.
  for (int period : {4, 2}) {
    int shaking = 0;
    const int first = FirstRecognition(
        90,
        [period](double t) {
          const int frame = static_cast<int>(std::lround(t * kFps));
          const bool glitch = frame > 20 && frame < 60 && frame % period == 0;
          return Eigen::Vector3d(0.0, 0.0, glitch ? 0.06 : 0.03);
        },
        4, &shaking, true);
    EXPECT_EQ(first, -1) << "period " << period;
    EXPECT_EQ(shaking, 0) << "period " << period;
  }
}

TEST(ShakeDetector, RecognisesOncePerEpisode) {
  // Two shakes separated by a still second: two recognitions.
  ShakeDetector detector;
  int recognitions = 0;
  for (int frame = 0; frame < 200; ++frame) {
    const double t = frame / kFps;
    const bool on = (t > 0.5 && t < 2.0) || (t > 3.5 && t < 5.0);
    const double z = 0.03 + (on ? 0.03 * std::sin(2 * kPi * 4 * t) : 0.0);
    recognitions += detector.Update(frame, t, Eigen::Vector3d(0, 0, z), true).recognised_now;
  }
  EXPECT_EQ(recognitions, 2);
  EXPECT_FALSE(detector.in_episode());
}

}  // namespace
}  // namespace heed
