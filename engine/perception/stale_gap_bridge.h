#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "engine/perception/world_state.h"

namespace heed {

struct StaleGapBridgeOptions {
  // How many frames the bridge holds back. A block hidden for fewer frames
  // than this and seen again gets its hidden frames filled in. Default 300
  // (10 s at 30 fps): a fast lift or set-down under the hand, with motion
  // blur on the tags, hides a block for up to about a second, and hesitant
  // and slow demonstrators hold a block hidden in the hand for 3-8.5 s from
  // the grasp (on the development set 300 recovers a slow teacher's block
  // hidden 8.5 s, which 150 loses, and loses nothing; 150 recovered a
  // hesitant teacher's that 90 lost). Recognition runs this far behind the
  // cameras.
  int lag_frames = 300;
  // A gap is filled only when the block moved at least this far across it
  // (metres, default 0: every gap within the window). A frozen (stale)
  // position is no evidence to recognition, so filling even a gap where the
  // block stayed put lets a block hidden by the hand that sets it down, or
  // a reference hidden by the hand beside it, still count as at rest
  // (at 0.005 m a sloppy teacher's hidden set-down lost its place).
  double min_gap_motion_m = 0.0;
  // One-camera depth: while only one camera sees a block, the tracker keeps
  // the depth along that camera's line from the track, so a block that
  // moves along the line (set down or lifted in the line of sight) looks
  // still in depth until both cameras see it again. When they do within the
  // window, the offset along the line between the last one-camera position
  // and the fused one is spread back over the one-camera frames since the
  // previous fused sighting (a ramp: see across_line_noise_m). Only offsets of at
  // least min_depth_correction_m are corrected, and only when the fused
  // position lies within max_line_distance_m of the last one-camera line
  // (otherwise the block moved across the line too, and the offset is not
  // the depth's). Defaults 0.005 m and 0.02 m.
  double min_depth_correction_m = 0.005;
  double max_line_distance_m = 0.02;
  // The ramp rises where the block moved across the line, which the one
  // camera does see (DepthCorrectionShares); motion across it of less than
  // this per frame is the camera's noise. Default 0.0005 m. A linear ramp
  // in time, tried first, spread the descent of a block set down in the
  // line of sight over the seconds it then lay still, too slow for
  // moveDown (three set-downs in the line of sight lost theirs).
  double across_line_noise_m = 0.0005;
  // A block cannot be inside the table: a one-camera position lower than
  // resting on it (centre below half the block's size) is moved along the
  // camera's line up to that height, unless the line is flatter than this
  // slope (the z component of its unit direction; default 0.2), where the
  // move would be long and uncertain.
  double min_line_slope = 0.2;
  // The path of a block hidden across a gap. People lift a block before
  // they carry it and carry it before they set it down, so a block seen
  // again higher than where it was hidden is taken up first and then
  // across, and one seen again lower across first and then down. Each leg
  // takes the share of the gap's time its length has of the path (constant
  // speed). A straight line when either leg is shorter than min_leg_m
  // (default 0.02 m): a carry's own wobble in height, a level carry. On the
  // development set a straight line across such gaps lost a moveUp or
  // moveDown in five demonstrations (a diagonal looks like a carry alone),
  // and taking only gaps that start or end on the table one more (a slow
  // lift hidden half-way up).
  double min_leg_m = 0.02;
  // A block slid along the table while one camera sees it. That camera's
  // depth is off by 2-5 cm while the hand covers part of the tags, along a
  // line of sight that rises away from the table, so the block reads as
  // lifted, carried and set down. The camera's line itself is sure, and a
  // teacher's hand runs straight from where the block rested to where it
  // rests next: a block slid on the table lies where its line meets the
  // table, on that path, while a lifted one lies over the path and its line
  // meets the table beyond it, away from the camera. So when both cameras
  // see the block on the table (centre within slide_on_table_m of half its
  // size, default 0.015 m) at the newest frame and at the previous
  // two-camera sighting, and between them only one camera saw it, its
  // one-camera positions more than slide_min_above_m (0.01 m) above the
  // table are read together: when the points where their lines meet the
  // table lie (median) within slide_path_band_m (0.015 m) of the straight
  // path, across it, and the positions themselves lie at least
  // slide_margin_m (0.01 m) farther from it, each is moved along its line
  // down onto the table, and the hidden frames between are filled again.
  // Measured on pixel traces: one-camera slides had their table points a
  // median 0-0.4 cm across the path and their positions 1.4-2.7 cm; the
  // lifts and shakes of one-camera runs between two-camera rests (3.6-11.8
  // cm up) had their table points 3.1-10.3 cm across it (one of them with
  // its positions 3.0 cm across, hence the margin, not only the band).
  double slide_on_table_m = 0.015;
  double slide_min_above_m = 0.01;
  double slide_path_band_m = 0.015;
  double slide_margin_m = 0.01;
  bool Check(std::string* error) const;
};

// A fixed-lag smoother for the tracker's stale gaps. The hand hides a block
// while it grasps, lifts or sets it down quickly, and motion blur hides its
// tags; the tracker then holds the last position (stale) and the block
// reappears where the motion took it. Recognition judges motion from the
// track, so a lift that happened while the block was hidden would be lost.
// The bridge delays the world states by lag_frames and, when a block is
// seen again within that window, replaces its frozen positions in the gap
// with a straight line between the sightings on either side (marked
// interpolated). It corrects the depth of one-camera stretches the same way
// when both cameras see the block again (see min_depth_correction_m).
// Deterministic; needs only the frames seen so far.
class StaleGapBridge {
 public:
  explicit StaleGapBridge(StaleGapBridgeOptions options = {});

  // Takes the newest world state; returns the one lag_frames older (with
  // its gaps bridged) once the window is full.
  std::optional<WorldState> Push(const WorldState& state);
  // Ends the stream: the states still held, oldest first.
  std::vector<WorldState> Flush();

 private:
  void BridgeGapsEndingAtNewest();
  void CorrectOneCameraDepthEndingAtNewest();
  void PutOneCameraSlidesOnTheTableEndingAtNewest();
  void LiftOutOfTheTable(WorldState* state) const;
  // Fills the frames between `before` and `after` of block `id` with the
  // path between its positions there (marked interpolated).
  void FillGap(int id, size_t before, size_t after);
  // For the frames run_begin..line_end of block `id`, the fraction (0 to 1,
  // rising) of the depth correction each gets.
  std::vector<double> DepthCorrectionShares(int id, size_t run_begin, size_t line_end) const;

  // A straight line, or two legs meeting at corner (corner_fraction of the
  // way through the gap's time).
  struct HiddenPath {
    Eigen::Vector3d from, corner, to;
    double corner_fraction = 0;
    Eigen::Vector3d At(double a) const;  // a in [0, 1] over the gap
  };
  HiddenPath PathAcrossGap(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  StaleGapBridgeOptions options_;
  std::deque<WorldState> window_;
};

}  // namespace heed
