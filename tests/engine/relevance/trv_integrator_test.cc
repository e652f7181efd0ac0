#include "engine/relevance/trv_integrator.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "engine/relevance/relevance_tracker.h"

namespace heed {
namespace {

constexpr double kFps = 30;

TrackedBlock Seen(double x, int seen_by = 2) {
  TrackedBlock b;
  b.id = 3;
  b.size_m = 0.05;
  b.ever_seen = true;
  b.seen_by = seen_by;
  b.position_in_world = Eigen::Vector3d(x, 0.05, 0.025);
  return b;
}

TrackedBlock Hidden(double x) {
  TrackedBlock b = Seen(x);
  b.stale = true;
  b.seen_by = 0;
  return b;
}

// Feeds `frames` frames of (block, stimulus) from frame `*f` on.
double Feed(TrvIntegrator* trv, int* f, int frames, const TrackedBlock& block, double stimulus) {
  double value = 0;
  for (int i = 0; i < frames; ++i, ++*f) value = trv->Update(block, stimulus, *f / kFps);
  return value;
}

// The candidate form (`--ablate trv-persist`).
RelevanceOptions Persisting() {
  RelevanceOptions options;
  options.persist_s = 1.0;
  options.confirm_by_displacement = true;
  return options;
}

TEST(TrvIntegrator, LiteralFormIsEquationOne) {
  // What `--ablate trv-persist` sets; the default is Heed's form.
  RelevanceOptions options;
  EXPECT_GT(options.persist_s, 0);
  EXPECT_TRUE(options.confirm_by_displacement);
  options.persist_s = 0;
  options.confirm_by_displacement = false;
  TrvIntegrator integrator(options);
  double expected = 0;
  const double stimuli[] = {0, 0.3, 0.5, 0, 0, 0.1, 0, 0, 0, 0};
  for (int f = 0; f < 10; ++f) {
    expected = std::max(0.0, expected + options.alpha * stimuli[f] - options.gamma);
    EXPECT_EQ(integrator.Update(Seen(0), stimuli[f], f / kFps), expected) << "frame " << f;
  }
  integrator.Decay(3);
  EXPECT_EQ(integrator.trv().at(3), std::max(0.0, expected - options.gamma));
}

// A bump: 0.6 s of stimulus while the block slides 4 cm, then it stands
// still again. Nothing credited. A manipulation: 2 s of stimulus while
// the block moves: everything held back is credited once it has lasted
// persist_s.
TEST(TrvIntegrator, BriefImpulseAddsNothingSustainedMotionAddsAll) {
  const RelevanceOptions options = Persisting();
  {
    TrvIntegrator integrator(options);
    int f = 0;
    Feed(&integrator, &f, 15, Seen(0), 0);
    for (int i = 0; i < 18; ++i, ++f) integrator.Update(Seen(0.04 * i / 17.0), 0.5, f / kFps);
    EXPECT_EQ(Feed(&integrator, &f, 30, Seen(0.04), 0), 0.0);
  }
  TrvIntegrator integrator(options);
  int f = 0;
  Feed(&integrator, &f, 15, Seen(0), 0);
  double at_half_second = 0, at_two_s = 0;
  for (int i = 0; i < 60; ++i, ++f) {
    const double v = integrator.Update(Seen(0.1 * i / 59.0), 0.5, f / kFps);
    if (i == 15) at_half_second = v;
    at_two_s = v;
  }
  EXPECT_EQ(at_half_second, 0.0);
  // 60 frames of 10 * 0.5, less the decay of the frames after the release.
  EXPECT_GT(at_two_s, 60 * 5.0 - 60 * options.gamma - 1e-6);
}

// A forearm passing over a block hides it (stale) for 1.5 s and its region
// takes the arm's saliency; the block is seen again where it stood: no
// TRV. The same hidden motion ending with the block seen elsewhere (it was
// grasped and carried) is credited.
TEST(TrvIntegrator, OcclusionWithoutDisplacementAddsNothing) {
  const RelevanceOptions options = Persisting();
  {
    TrvIntegrator integrator(options);
    int f = 0;
    Feed(&integrator, &f, 15, Seen(0), 0);
    Feed(&integrator, &f, 45, Hidden(0), 0.6);
    EXPECT_EQ(Feed(&integrator, &f, 30, Seen(0), 0), 0.0);
  }
  TrvIntegrator integrator(options);
  int f = 0;
  Feed(&integrator, &f, 15, Seen(0), 0);
  Feed(&integrator, &f, 45, Hidden(0), 0.6);
  const double v = Feed(&integrator, &f, 5, Seen(0.12), 0.6);
  EXPECT_GT(v, 40 * 6.0);
  // A one-camera sighting needs the larger displacement: 2 cm is within
  // its depth noise.
  TrvIntegrator one(options);
  f = 0;
  Feed(&one, &f, 15, Seen(0, 1), 0);
  Feed(&one, &f, 45, Hidden(0), 0.6);
  EXPECT_EQ(Feed(&one, &f, 5, Seen(0.02, 1), 0.6), 0.0);
}

TEST(TrvIntegrator, OptionsAreChecked) {
  RelevanceOptions options;
  std::string error;
  options.persist_s = -1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("persist_s"), std::string::npos);
  options.persist_s = 1;
  options.run_gap_s = -0.1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("run_gap_s"), std::string::npos);
}

}  // namespace
}  // namespace heed
