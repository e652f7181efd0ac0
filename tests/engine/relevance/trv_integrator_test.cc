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

TrackedBlock SeenAt(const Eigen::Vector3d& p, int seen_by = 2) {
  TrackedBlock b = Seen(0, seen_by);
  b.position_in_world = p;
  return b;
}

// The hand's motion over a block lasts 1.5 s (longer than persist_s), and
// the block ends `to` from where it stood. A knock (4 cm along the table,
// or a one-camera sighting 2.5 cm high, within its depth noise) is not
// confirmed; a lift of 3 cm or a slide of 12 cm is. With confirm_deliberate
// off (`--ablate trv-knock`) the knock is credited too.
double AfterMotionTo(const RelevanceOptions& options, const Eigen::Vector3d& to, int seen_by = 2) {
  TrvIntegrator integrator(options);
  const Eigen::Vector3d from(0, 0.05, 0.025);
  int f = 0;
  Feed(&integrator, &f, 15, SeenAt(from), 0);
  for (int i = 0; i < 45; ++i, ++f) {
    const double s = std::min(1.0, i / 10.0);
    integrator.Update(SeenAt(from + s * to, seen_by), 0.5, f / kFps);
  }
  return Feed(&integrator, &f, 30, SeenAt(from + to, seen_by), 0);
}

TEST(TrvIntegrator, AKnocksSlideIsNotConfirmedALiftOrALongSlideIs) {
  const RelevanceOptions options;  // the defaults: Heed's form
  EXPECT_TRUE(options.confirm_deliberate);
  EXPECT_EQ(AfterMotionTo(options, {0.04, 0.0, 0.0}), 0.0);
  EXPECT_EQ(AfterMotionTo(options, {0.0, 0.03, 0.0}), 0.0);
  EXPECT_EQ(AfterMotionTo(options, {0.03, 0.0, 0.025}, 1), 0.0);
  EXPECT_GT(AfterMotionTo(options, {0.0, 0.0, 0.03}), 100.0);
  EXPECT_GT(AfterMotionTo(options, {0.12, 0.0, 0.0}), 100.0);
  EXPECT_GT(AfterMotionTo(options, {0.03, 0.0, 0.06}, 1), 100.0);
  RelevanceOptions any = options;
  any.confirm_deliberate = false;  // what `--ablate trv-knock` sets
  EXPECT_GT(AfterMotionTo(any, {0.04, 0.0, 0.0}), 100.0);
}

// A hesitant manipulation: lift 6 cm in 0.5 s, stop in the air 0.7 s,
// carry 10 cm in 0.5 s, stop 0.7 s, lower in 0.5 s. No burst of stimulus
// lasts persist_s and every pause is longer than run_gap_s, yet the block
// is held up the whole time: one run, credited. Without confirm_deliberate
// (`--ablate trv-knock`, the form before) each burst is a run of its own
// and nothing is credited.
double AfterHesitantManipulation(const RelevanceOptions& options) {
  TrvIntegrator integrator(options);
  const Eigen::Vector3d from(0, 0.05, 0.025);
  int f = 0;
  Feed(&integrator, &f, 15, SeenAt(from), 0);
  Eigen::Vector3d p = from;
  double v = 0;
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0, 0, 0.06), Eigen::Vector3d(0.10, 0, 0), Eigen::Vector3d(0, 0, -0.06)}) {
    const Eigen::Vector3d start = p;
    for (int i = 1; i <= 15; ++i, ++f) integrator.Update(SeenAt(start + d * (i / 15.0)), 0.5, f / kFps);
    p = start + d;
    v = Feed(&integrator, &f, 21, SeenAt(p), 0);
  }
  return v;
}

TEST(TrvIntegrator, PausesWhileTheBlockIsHeldUpDoNotEndItsRun) {
  RelevanceOptions options;
  EXPECT_GT(AfterHesitantManipulation(options), 100.0);
  options.confirm_deliberate = false;
  EXPECT_EQ(AfterHesitantManipulation(options), 0.0);
}

// A grasped block slid along the table (the format's `slide`): the hand
// closes on it while it stands still (no stimulus: the tracker sees it
// still), it moves `dx` in `slide_frames`, with stimulus until the tracker
// sees it still again (still_window_s, 9 frames), then it stands. With
// `stop_frames` it stops half-way for that long, no stimulus after the
// first 9 frames of the stop. Returns the TRV 1 s after.
double AfterSlide(double dx, int slide_frames, int stop_frames = 0, int seen_by = 2) {
  const RelevanceOptions options;
  TrvIntegrator integrator(options);
  const Eigen::Vector3d from(0, 0.05, 0.025);
  int f = 0;
  Feed(&integrator, &f, 45, SeenAt(from, seen_by), 0);
  auto slide = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, int frames) {
    for (int i = 1; i <= frames; ++i, ++f)
      integrator.Update(SeenAt(a + (b - a) * (i / double(frames)), seen_by), 0.4, f / kFps);
    Feed(&integrator, &f, 9, SeenAt(b, seen_by), 0.4);
  };
  const Eigen::Vector3d to = from + Eigen::Vector3d(dx, 0, 0);
  if (stop_frames > 0) {
    const Eigen::Vector3d mid = 0.5 * (from + to);
    slide(from, mid, slide_frames / 2);
    Feed(&integrator, &f, std::max(0, stop_frames - 9), SeenAt(mid, seen_by), 0);
    slide(mid, to, slide_frames / 2);
  } else {
    slide(from, to, slide_frames);
  }
  return Feed(&integrator, &f, 30, SeenAt(to, seen_by), 0);
}

TEST(TrvIntegrator, ASlideFartherThanAKnockIsCreditedAtOnce) {
  const RelevanceOptions options;
  // 12 cm in 0.3 s (a fast teacher's hand travels 0.45 m/s): the run, with
  // the tracker's 0.3 s to see the block still and the 0.3 s gap, lasts
  // 0.9 s, under persist_s; before, nothing was credited.
  EXPECT_GT(AfterSlide(0.12, 9), options.threshold);
  // Seen by one camera (its depth unsure) beyond its knock reach only from
  // 10 cm on; 11 cm is credited.
  EXPECT_GT(AfterSlide(0.11, 9, 0, 1), options.threshold);
  // A knock: 6 cm (the format's longest bump) in 0.3 s, or 4 cm in 0.2 s.
  EXPECT_EQ(AfterSlide(0.06, 9), 0.0);
  EXPECT_EQ(AfterSlide(0.04, 6), 0.0);
}

TEST(TrvIntegrator, AHesitantSlideThatStopsMidWayIsCredited) {
  const RelevanceOptions options;
  // 12 cm with a 0.8 s stop half-way: each half is 6 cm, a knock's
  // distance; measured from where the block stood before the grasp, the
  // slide is 12 cm. Before, the stop moved the anchor and nothing was
  // credited.
  EXPECT_GT(AfterSlide(0.12, 16, 24), options.threshold);
  // Two knocks' worth with a long rest between them are two knocks.
  EXPECT_EQ(AfterSlide(0.10, 8, 60), 0.0);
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
  options.run_gap_s = 0.3;
  options.anchor_settle_s = -1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("anchor_settle_s"), std::string::npos);
  options.anchor_settle_s = 1;
  options.knock_reach_one_camera_m = 0.5 * options.knock_reach_m;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("knock_reach"), std::string::npos);
  options.knock_reach_one_camera_m = options.knock_reach_m;
  options.deliberate_lift_m = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("deliberate_lift_m"), std::string::npos);
}

}  // namespace
}  // namespace heed
