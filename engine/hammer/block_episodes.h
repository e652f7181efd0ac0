#pragma once

#include <limits>
#include <map>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "engine/hammer/block_motion.h"
#include "engine/hammer/hammer_frame.h"
#include "engine/hammer/hammer_options.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {

// The end time of an episode that is still open.
constexpr double kEpisodeOpen = std::numeric_limits<double>::infinity();

// One manipulation episode of a block: from the frame it starts moving
// until it has stayed at one spot on the table for HammerOptions::rest_s.
struct Episode {
  int start_frame = 0;
  double start_t_s = 0;
  double end_t_s = kEpisodeOpen;  // +inf while open
  int end_frame = 0;              // the frame it ended (while open: 0)
  bool departed = false;          // travelled place_min_travel_m
  bool shaken = false;            // a shake was recognised in it
  // For the impulse rule: ever in the air, the last frame seen moving, and
  // where it started.
  bool elevated = false;
  int last_moving_frame = 0;
  double last_moving_t_s = 0;
  Eigen::Vector3d start_position_m = Eigen::Vector3d::Zero();
  bool impulse = false;  // it was a bump's slide (HammerOptions::impulse_max_s)
};

// A run of frames [first, last] where a block was relevant; first_t_s is
// the time of `first`.
struct RelevantRun {
  int first = 0;
  int last = 0;
  double first_t_s = 0;
};

// What the recogniser keeps about one block: its motion, its manipulation
// episodes, where its place models count travel from, and its relevance
// history.
struct BlockTrack {
  explicit BlockTrack(const MotionOptions& options) : tracker(options) {}
  BlockMotionTracker tracker;
  bool in_episode = false;
  int episode = 0;  // 1-based index into episodes, 0 before the first
  std::vector<Episode> episodes;
  // Where the block has stayed within rest_radius_m of since settled_t_s.
  Eigen::Vector3d settled_position_m = Eigen::Vector3d::Zero();
  double settled_t_s = -std::numeric_limits<double>::infinity();
  // Its last motion estimate while seen at rest (invalid once it was seen
  // moving since): where it stands while the hand hides it.
  BlockMotion last_still;
  bool shaken = false;  // the current episode contained a recognised shake
  bool shaking_now = false;
  // In an episode without a recognised shake, and seen this frame: its
  // models are updated.
  bool manipulated = false;
  // Where the block started (or last came to rest beside a block) and
  // whether it has since travelled place_min_travel_m from there: its place
  // models are updated only once it has (Fig. 5(c)).
  Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();
  bool departed = false;
  // Where it last rested outside an episode (for ImpulseEvent's slide).
  Eigen::Vector3d resting_m = Eigen::Vector3d::Zero();
  // Relevance history: runs [first, last] of frames where the block was in
  // RelevanceFrame::relevant (TRV over threshold or registered).
  std::vector<RelevantRun> relevant_runs;

  // True when the block was relevant at some frame >= `from_frame`.
  bool RelevantSince(int from_frame) const;
  // True when it was relevant at some frame >= `from_frame` that was no
  // later than `until_t_s`.
  bool RelevantBetween(int from_frame, double until_t_s) const;
  // The first frame of episode `episode` (1-based); 0 when there is none.
  int EpisodeStart(int episode) const;
  // The end of episode `episode`; kEpisodeOpen while it is open or when
  // there is none.
  double EpisodeEnd(int episode) const;
  // Episode `episode`, or nullptr when there is none.
  const Episode* Find(int episode) const;
};

// What happened to a block's manipulation episodes in one frame, for the
// rest of the recogniser to act on, in the order it happened.
struct EpisodeEvent {
  enum class Kind {
    kStarted,          // an episode began
    kShakeRecognised,  // its shake was recognised: the episode records nothing
    kEnded,            // the episode ended (the block came to rest)
  };
  Kind kind = Kind::kStarted;
  int block = -1;
  int episode = 0;
  // kEnded: the episode was an impulse, a bump's slide
  // (HammerOptions::impulse_max_s); `impulse` tells how far and how long it
  // slid (its `had_actions` and `dropped` are for the caller to fill).
  bool is_impulse = false;
  ImpulseEvent impulse;
};

// Block tracks and their manipulation episodes (docs/recognition.md, "Which
// models are updated"): an episode starts when a block moves out of the
// radius it rested in, lasts while it moves or is in the air, and ends once
// it has stayed at one spot on the table for rest_s. A shake is a
// registration, not an action (section III-C); a short slide of a block
// that never left the table is a bump (the impulse rule).
class BlockEpisodes {
 public:
  explicit BlockEpisodes(const HammerOptions& options) : options_(options) {}

  // The relevance history: `relevant` are the blocks relevant at `frame`.
  void UpdateRelevance(const std::set<int>& relevant, int frame, double t_s);

  // Each block's motion and episodes this frame; returns what happened.
  std::vector<EpisodeEvent> Update(const WorldState& world, const RelevanceFrame& relevance);

  // The block came to rest beside another at `rest_position_m` (a place was
  // accepted there): its place models wait until it leaves that spot again.
  void RestBeside(int block, const Eigen::Vector3d& rest_position_m);

  // Where a place model's reference is, for an actor whose motion estimate
  // is `now`: at rest where it is seen this frame; or, while it is hidden
  // (the hand setting a block down beside it often covers its tags) and not
  // being manipulated, where it was last seen at rest. Nullptr when it
  // cannot be a reference now.
  static const BlockMotion* ReferenceMotion(const BlockTrack& reference, const BlockMotion& now);

  // True when `block` has a track and was relevant at a frame >= from_frame.
  bool Relevant(int block, int from_frame) const;

  // The block's track (made on first use).
  BlockTrack& Track(int block);
  // The block's track; throws std::out_of_range when there is none.
  const BlockTrack& at(int block) const { return tracks_.at(block); }
  // Every block's track, by id.
  std::map<int, BlockTrack>& tracks() { return tracks_; }
  const std::map<int, BlockTrack>& tracks() const { return tracks_; }

 private:
  void StartEpisode(BlockTrack& track, const Eigen::Vector3d& rest_position_m, int frame, double t_s);
  // Whether the demonstrator handled the block (lifted or shook it) in an
  // episode before the current one (HammerOptions::impulse_handled_only).
  static bool HandledBefore(const BlockTrack& track);
  // At the end of an episode: true (with the impulse described) when it
  // was a bump's slide.
  bool EndImpulse(int id, BlockTrack& track, const BlockMotion& m, ImpulseEvent* impulse) const;

  const HammerOptions& options_;
  std::map<int, BlockTrack> tracks_;
};

}  // namespace heed
