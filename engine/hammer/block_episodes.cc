#include "engine/hammer/block_episodes.h"

#include <algorithm>

namespace heed {

bool BlockTrack::RelevantSince(int from_frame) const {
  return !relevant_runs.empty() && relevant_runs.back().last >= from_frame;
}

bool BlockTrack::RelevantBetween(int from_frame, double until_t_s) const {
  for (auto it = relevant_runs.rbegin(); it != relevant_runs.rend(); ++it) {
    if (it->last < from_frame) return false;
    if (it->first_t_s <= until_t_s) return true;
  }
  return false;
}

const Episode* BlockTrack::Find(int index) const {
  if (index < 1 || index > static_cast<int>(episodes.size())) return nullptr;
  return &episodes[index - 1];
}

int BlockTrack::EpisodeStart(int index) const {
  const Episode* e = Find(index);
  return e ? e->start_frame : 0;
}

double BlockTrack::EpisodeEnd(int index) const {
  const Episode* e = Find(index);
  return e ? e->end_t_s : kEpisodeOpen;
}

BlockTrack& BlockEpisodes::Track(int id) {
  auto it = tracks_.find(id);
  if (it == tracks_.end()) it = tracks_.emplace(id, BlockTrack(options_.motion)).first;
  return it->second;
}

bool BlockEpisodes::Relevant(int id, int from_frame) const {
  auto it = tracks_.find(id);
  return it != tracks_.end() && it->second.RelevantSince(from_frame);
}

void BlockEpisodes::UpdateRelevance(const std::set<int>& relevant, int frame, double t_s) {
  for (int id : relevant) {
    BlockTrack& track = Track(id);
    if (!track.relevant_runs.empty() && track.relevant_runs.back().last == frame - 1) {
      track.relevant_runs.back().last = frame;
    } else if (track.relevant_runs.empty() || track.relevant_runs.back().last < frame) {
      track.relevant_runs.push_back(RelevantRun{frame, frame, t_s});
    }
  }
}

void BlockEpisodes::StartEpisode(BlockTrack& track, const Eigen::Vector3d& rest_position_m, int frame,
                                 double t_s) {
  track.in_episode = true;
  ++track.episode;
  Episode e;
  e.start_frame = frame;
  e.start_t_s = t_s;
  e.last_moving_frame = frame;
  e.last_moving_t_s = t_s;
  e.start_position_m = rest_position_m;
  track.episodes.push_back(e);
  track.shaken = false;
  track.anchor_m = rest_position_m;
  track.departed = false;
}

bool BlockEpisodes::HandledBefore(const BlockTrack& track) {
  for (size_t i = 0; i + 1 < track.episodes.size(); ++i) {
    if (track.episodes[i].elevated || track.episodes[i].shaken) return true;
  }
  return false;
}

// An episode that never left the table and moved for less than
// impulse_max_s, no farther than impulse_max_travel_m, was a bump
// (HammerOptions::impulse_max_s): like a shake, it
// records nothing. The block stays where it came to rest: its next episode
// (and place references) start there.
bool BlockEpisodes::EndImpulse(int id, BlockTrack& track, const BlockMotion& m, ImpulseEvent* impulse) const {
  Episode& ep = track.episodes.back();
  if (options_.impulse_max_s <= 0 || ep.elevated || ep.shaken) return false;
  if (ep.last_moving_t_s - ep.start_t_s >= options_.impulse_max_s) return false;
  if (options_.impulse_handled_only && !HandledBefore(track)) return false;
  // A slide of a grasped block goes farther than a knock sends one.
  if ((m.position_m - ep.start_position_m).head<2>().norm() > options_.impulse_max_travel_m) return false;
  ep.impulse = true;
  *impulse = ImpulseEvent();
  impulse->block = id;
  impulse->begin_frame = ep.start_frame;
  impulse->end_frame = ep.last_moving_frame;
  impulse->displacement_m = (m.position_m - ep.start_position_m).norm();
  impulse->duration_s = ep.last_moving_t_s - ep.start_t_s;
  return true;
}

std::vector<EpisodeEvent> BlockEpisodes::Update(const WorldState& world, const RelevanceFrame& relevance) {
  std::vector<EpisodeEvent> events;
  auto event = [&events](EpisodeEvent::Kind kind, int block, int episode) -> EpisodeEvent& {
    EpisodeEvent e;
    e.kind = kind;
    e.block = block;
    e.episode = episode;
    events.push_back(e);
    return events.back();
  };
  const std::set<int> shaking(relevance.shaking.begin(), relevance.shaking.end());
  const std::set<int> recognised_shakes(relevance.shakes_recognised.begin(),
                                        relevance.shakes_recognised.end());
  for (const TrackedBlock& block : world.blocks) {
    BlockTrack& track = Track(block.id);
    const BlockMotion& m = track.tracker.Update(block, world.frame, world.t_s);
    if (m.valid) {
      track.last_still = m;
      track.last_still.valid = !m.moving;
    }
    track.shaking_now = shaking.count(block.id) > 0;
    track.manipulated = false;
    if (!m.valid) continue;  // hidden: no evidence this frame
    const bool elevated = m.position_m.z() > 0.5 * m.size_m + options_.elevated_margin_m;
    // Still = staying within a radius of one position; the radius grows
    // with the noise so jitter neither keeps a resting block's episode
    // open nor starts a new one.
    const double radius_m = std::max(options_.rest_radius_m, m.margin_m);
    const bool first_sighting = track.settled_t_s == -std::numeric_limits<double>::infinity();
    if (first_sighting) track.resting_m = m.position_m;
    if (first_sighting || (m.position_m - track.settled_position_m).norm() > radius_m) {
      track.settled_position_m = m.position_m;
      track.settled_t_s = world.t_s;
    }
    const bool settled = world.t_s - track.settled_t_s > options_.rest_s;
    if (track.shaking_now || recognised_shakes.count(block.id) > 0) {
      // A shake is a registration, not an action (section III-C): once it
      // is recognised, the whole episode it belongs to records nothing.
      // While it is flagged the manipulation goes on (no rest ends it).
      if (!track.in_episode) {
        StartEpisode(track, track.settled_position_m, world.frame, world.t_s);
        event(EpisodeEvent::Kind::kStarted, block.id, track.episode);
      }
      if (!track.shaken && recognised_shakes.count(block.id) > 0) {
        track.shaken = true;
        track.episodes.back().shaken = true;
        event(EpisodeEvent::Kind::kShakeRecognised, block.id, track.episode);
      }
    } else if (m.moving && !settled) {
      if (!track.in_episode) {
        StartEpisode(track, track.settled_position_m, world.frame, world.t_s);
        track.episodes.back().start_position_m = track.resting_m;
        event(EpisodeEvent::Kind::kStarted, block.id, track.episode);
      }
    } else if (track.in_episode && !elevated && settled) {
      track.in_episode = false;
      track.episodes.back().end_t_s = world.t_s;
      track.episodes.back().end_frame = world.frame;
      ImpulseEvent impulse;
      const bool is_impulse = EndImpulse(block.id, track, m, &impulse);
      EpisodeEvent& ended = event(EpisodeEvent::Kind::kEnded, block.id, track.episode);
      ended.is_impulse = is_impulse;
      ended.impulse = impulse;
    }
    if (!track.in_episode && settled) track.resting_m = m.position_m;
    if (track.in_episode) {
      Episode& ep = track.episodes.back();
      if (elevated) ep.elevated = true;
      if (m.moving) {
        ep.last_moving_frame = world.frame;
        ep.last_moving_t_s = world.t_s;
      }
    }
    if (track.in_episode && !track.departed &&
        (m.position_m - track.anchor_m).norm() >= options_.place_min_travel_m) {
      track.departed = true;
      track.episodes.back().departed = true;
    }
    // Frames the relevance stage flags as shaking stay evidence until the
    // shake is recognised: a quick wobble of a jittery track is flagged
    // too, and the actions of a real shake are still waiting out
    // shake_grace_s when it is recognised, so they are dropped then.
    track.manipulated = track.in_episode && !track.shaken;
  }
  return events;
}

void BlockEpisodes::RestBeside(int block, const Eigen::Vector3d& rest_position_m) {
  BlockTrack& track = tracks_.at(block);
  track.anchor_m = rest_position_m;
  track.departed =
      (track.tracker.current().position_m - rest_position_m).norm() >= options_.place_min_travel_m;
}

const BlockMotion* BlockEpisodes::ReferenceMotion(const BlockTrack& ref_track, const BlockMotion& now) {
  const BlockMotion& r = ref_track.tracker.current();
  if (r.valid && r.frame == now.frame) return r.moving ? nullptr : &r;
  if (ref_track.in_episode || !ref_track.last_still.valid) return nullptr;
  return &ref_track.last_still;
}

}  // namespace heed
