#include "engine/hammer/action_filter.h"

#include <algorithm>

#include "engine/hammer/forward_models.h"

namespace heed {

namespace {

bool IsVertical(Primitive p) { return p == Primitive::kMoveUp || p == Primitive::kMoveDown; }

}  // namespace

const ActionFilter::ActorState* ActionFilter::Actor(int actor) const {
  auto it = actors_.find(actor);
  return it == actors_.end() ? nullptr : &it->second;
}

const AcceptedAction* ActionFilter::LastAccepted(int actor) const {
  const ActorState* a = Actor(actor);
  if (!a || !a->last) return nullptr;
  auto it = accepted_.find(*a->last);
  return it == accepted_.end() ? nullptr : &it->second;
}

void ActionFilter::OnEpisodeStart(int actor) { actors_[actor].place_lock.reset(); }

void ActionFilter::DropEpisode(int actor, int episode) {
  for (auto& [slot, e] : accepted_) {
    if (e.actor == actor && e.episode == episode && !e.recorded) e.dropped = true;
  }
}

void ActionFilter::PendingNames(int actor, int episode, std::map<ActionSlot, std::string>* names) const {
  for (const auto& [slot, e] : accepted_) {
    if (e.actor == actor && e.episode == episode && !e.recorded && !e.dropped)
      (*names)[slot] = e.action.ToString();
  }
}

void ActionFilter::Commit(bool force, double t_s, CandidateQueue* candidates, BlockEpisodes* episodes,
                          ActionScript* script, HammerFrame* out) {
  std::deque<LeadCandidate>& queue = candidates->queue();
  while (!queue.empty()) {
    const LeadCandidate& c = queue.front();
    if (c.dropped) {
      queue.pop_front();
      continue;
    }
    if (!c.finished && !force) break;
    const BlockTrack& track = episodes->at(c.key.actor);
    const bool ready = force || !track.in_episode || track.episode != c.episode ||
                       t_s - c.lead_t_s >= options_.shake_grace_s;
    if (!ready) break;
    Accept(c, episodes, script, out);
    const int actor = c.key.actor, episode = c.episode;
    queue.pop_front();
    if (episodes->at(actor).EpisodeEnd(episode) < kEpisodeOpen) {
      ImplyEndLowering(actor, episode, *candidates, *episodes);
    }
  }
}

// Lowered at its end though no lowering was seen: the hand hid it, or it
// was too short or quick for its model (as the lifts AddImpliedLift
// covers). Implied as before a place (AddImpliedLowering).
void ActionFilter::ImplyEndLowering(int actor, int episode, const CandidateQueue& candidates,
                                    const BlockEpisodes& episodes) {
  if (candidates.HasWaiting(actor, episode)) return;
  const Episode* ep = episodes.at(actor).Find(episode);
  if (!ep || ep->shaken || ep->impulse) return;
  const std::vector<const AcceptedAction*> moves = MovesSinceSetDown(actor, episode);
  if (moves.empty()) return;
  const AcceptedAction& last = *moves.front();
  if (IsVertical(last.primitive)) return;
  if (last.height_m < options_.min_move_m) return;  // carried along the table
  // `last` is a carry, which a model led: the slot after it is free for
  // the lowering that ends its manipulation.
  const ActionSlot slot = last.slot.ImpliedAfter();
  if (accepted_.count(slot)) return;
  const int end_frame = std::max(ep->end_frame, last.action.end_frame);
  AddImplied(slot, actor, episode, Primitive::kMoveDown, last.height_m, last.action.end_frame, end_frame,
             end_frame);
}

bool ActionFilter::SameSetDown(const LeadCandidate& c) const {
  const ActorState* a = Actor(c.key.actor);
  return a && a->place_lock &&
         (c.rest_position_m - a->place_lock_position_m).norm() < options_.place_min_travel_m;
}

void ActionFilter::Accept(const LeadCandidate& c, BlockEpisodes* episodes, ActionScript* script,
                          HammerFrame* out) {
  const bool place = IsPlace(c.key.primitive);
  if (!place && c.max_along_m < options_.min_move_m) return;  // an adjustment
  if (place) {
    if (c.rest_frames < options_.place_min_rest_frames) return;  // never rested there
    if (SameSetDown(c)) {
      // One place action per set-down. While the first is pending, the
      // references of this one are more it may have meant.
      auto first = accepted_.find(*actors_.at(c.key.actor).place_lock);
      if (first != accepted_.end() && !first->second.recorded && !first->second.dropped) {
        for (const auto& [key, alt] : c.alternatives) {
          if (!first->second.alternatives.count(key)) first->second.alternatives[key] = alt;
        }
      }
      return;
    }
  }
  if (!place && SettlesBack(c)) return;
  if (!place) {
    if (const AcceptedAction* found = MoveResumed(c, *episodes)) {
      AcceptedAction& resumed = accepted_.at(found->slot);
      resumed.travel_m += c.max_along_m;
      RecognizedAction grown = resumed.action;
      grown.end_frame = std::max(grown.end_frame, c.end_frame);
      grown.peak_confidence = std::max(grown.peak_confidence, c.peak);
      grown.conf_ratio = std::max(grown.conf_ratio, c.ratio);
      resumed.action = grown;
      if (resumed.recorded) {
        const int index = script->Replace(resumed.slot, grown);
        if (out && index >= 0) out->extended.push_back(index);
      }
      return;
    }
  }
  if (!place && !IsVertical(c.key.primitive)) AddImpliedLift(c, *episodes);
  if (place) AddImpliedLowering(c);
  AcceptedAction e;
  e.slot = c.slot;
  e.actor = c.key.actor;
  e.episode = c.episode;
  e.place = place;
  e.primitive = c.key.primitive;
  e.travel_m = c.max_along_m;
  e.height_m = c.rise_height_m;
  e.action.name = PrimitiveName(c.key.primitive);
  e.action.args = c.key.Args();
  e.action.begin_frame = c.begin_frame;
  e.action.end_frame = c.end_frame;
  e.action.lead_frame = c.lead_frame;
  e.action.peak_confidence = c.peak;
  e.action.conf_ratio = c.ratio;
  e.peak_readings = c.peak_readings;
  SetRunnerUp(e.peak_readings, &e.action);
  if (place) {
    e.alternatives = c.alternatives;
    if (e.alternatives.empty()) e.alternatives[c.key] = PlaceAlternative{c.key, 0, c.peak};
    e.set_down_frame = c.lead_frame;
  }
  accepted_.insert_or_assign(e.slot, e);
  ActorState& actor = actors_[c.key.actor];
  actor.last = e.slot;
  if (place) {
    actor.place_lock = e.slot;
    actor.place_lock_position_m = c.rest_position_m;
    // Place models wait until the block leaves this spot again.
    episodes->RestBeside(c.key.actor, c.rest_position_m);
  }
}

// The same move resumed in this manipulation: an earlier move of the
// episode with the same name and block, with no move back the other way
// and no set-down since. A hesitant lift that goes on while the carry has
// begun (up, across, up again, across again) is one lift and one carry:
// the moves after a hesitation are one action (Table I), whether or not
// another direction was also moving in between.
const AcceptedAction* ActionFilter::MoveResumed(const LeadCandidate& c, const BlockEpisodes& episodes) const {
  const Eigen::Vector3d direction = MoveDirection(c.key.primitive);
  const std::vector<const AcceptedAction*> moves = MovesSinceSetDown(c.key.actor, c.episode);
  for (const AcceptedAction* e : moves) {
    if (MoveDirection(e->primitive).dot(direction) < -0.5) return nullptr;
    if (e->action.name == PrimitiveName(c.key.primitive) && e->action.args == c.key.Args()) return e;
  }
  // Nothing of this episode was accepted before it, or nothing that moved
  // the other way: a slide may be going on from the last episode.
  return SlideResumed(c, episodes);
}

// A slide stopped long enough to end its episode and then pushed on the
// same way (HammerOptions::slide_resume_gap_s): the block never left the
// table in either episode, the new one started soon after the old one
// ended, and the old one's last accepted action is the same move (a place
// there, or a move back since, says the stop was meant).
const AcceptedAction* ActionFilter::SlideResumed(const LeadCandidate& c,
                                                 const BlockEpisodes& episodes) const {
  if (options_.slide_resume_gap_s <= 0 || c.episode < 2 || IsVertical(c.key.primitive)) return nullptr;
  const BlockTrack& track = episodes.at(c.key.actor);
  const Episode* now = track.Find(c.episode);
  const Episode* before = track.Find(c.episode - 1);
  if (!now || !before || now->elevated || before->elevated || before->shaken || before->impulse)
    return nullptr;
  if (!(now->start_t_s - before->end_t_s <= options_.slide_resume_gap_s)) return nullptr;
  for (auto it = accepted_.rbegin(); it != accepted_.rend(); ++it) {
    const AcceptedAction& e = it->second;
    if (e.actor != c.key.actor || e.dropped) continue;
    if (e.episode == c.episode) {
      if (MoveDirection(e.primitive).dot(MoveDirection(c.key.primitive)) < -0.5) return nullptr;
      continue;
    }
    if (e.episode != c.episode - 1 || e.place) return nullptr;
    return e.action.name == PrimitiveName(c.key.primitive) && e.action.args == c.key.Args() ? &e : nullptr;
  }
  return nullptr;
}

// Straight back a short way after a move of this manipulation (less than
// settle_fraction of its travel): settling after an overshoot or a bob at
// the top of a lift, an adjustment (Table I), not an action. Moves at
// right angles in between do not hide the move it settles: an overshoot
// is often taken back while the lowering has begun.
bool ActionFilter::SettlesBack(const LeadCandidate& c) const {
  const Eigen::Vector3d direction = MoveDirection(c.key.primitive);
  for (const AcceptedAction* e : MovesSinceSetDown(c.key.actor, c.episode)) {
    const double along = MoveDirection(e->primitive).dot(direction);
    if (along > 0.5) return false;  // the same way: not back
    if (along < -0.5) return c.max_along_m < options_.settle_fraction * e->travel_m;
  }
  return false;
}

std::vector<const AcceptedAction*> ActionFilter::MovesSinceSetDown(int actor, int episode) const {
  std::vector<const AcceptedAction*> moves;
  for (auto it = accepted_.rbegin(); it != accepted_.rend(); ++it) {
    const AcceptedAction& e = it->second;
    if (e.actor != actor || e.dropped) continue;
    if (e.episode != episode || e.place) break;
    moves.push_back(&e);
  }
  return moves;
}

// A carry that is the first move of its manipulation and starts with the
// block in the air (at least min_move_m above the table) was lifted first,
// however slowly or briefly: the lift is added before it, marked implied
// (no model led it, so its confidence is 0). A short lift (4-7 cm) seen by
// one camera, or a slow one, stays inside the forward models' noise
// margin, but the block cannot be carried at that height without it.
void ActionFilter::AddImpliedLift(const LeadCandidate& c, const BlockEpisodes& episodes) {
  if (c.rise_height_m < options_.min_move_m) return;
  for (const auto& [slot, e] : accepted_) {
    if (e.actor == c.key.actor && e.episode == c.episode && !e.dropped) return;  // not the first move
  }
  AddImplied(c.slot.ImpliedBefore(), c.key.actor, c.episode, Primitive::kMoveUp, c.rise_height_m,
             episodes.at(c.key.actor).EpisodeStart(c.episode), c.begin_frame, c.lead_frame);
}

// The same the other way: a place that follows a carry in the air, with
// no moveDown since, was lowered onto the table before it.
void ActionFilter::AddImpliedLowering(const LeadCandidate& c) {
  const std::vector<const AcceptedAction*> moves = MovesSinceSetDown(c.key.actor, c.episode);
  if (moves.empty()) return;
  const AcceptedAction& last = *moves.front();
  if (IsVertical(last.primitive)) return;
  if (last.height_m < options_.min_move_m) return;  // carried along the table
  AddImplied(c.slot.ImpliedBefore(), c.key.actor, c.episode, Primitive::kMoveDown, last.height_m,
             last.action.end_frame, c.begin_frame, c.lead_frame);
}

void ActionFilter::AddImplied(ActionSlot slot, int actor, int episode, Primitive primitive, double travel_m,
                              int begin_frame, int end_frame, int lead_frame) {
  AcceptedAction e;
  e.slot = slot;
  e.actor = actor;
  e.episode = episode;
  e.primitive = primitive;
  e.travel_m = travel_m;
  e.action.name = PrimitiveName(primitive);
  e.action.args = {actor};
  e.action.begin_frame = begin_frame;
  e.action.end_frame = end_frame;
  e.action.lead_frame = lead_frame;
  e.action.implied = true;
  accepted_.insert_or_assign(slot, e);
  ActorState& a = actors_[actor];
  if (!a.last || *a.last < slot) a.last = slot;
}

void ActionFilter::ShowLeading(const CandidateQueue& candidates, const BlockEpisodes& episodes,
                               HammerFrame* out) const {
  for (const LeadCandidate& c : candidates.queue()) {
    if (c.dropped) continue;
    const bool place = IsPlace(c.key.primitive);
    ModelKey shown_key = c.key;
    if (place) {
      if (c.rest_frames < options_.place_min_rest_frames) continue;
      if (SameSetDown(c)) continue;
      const PlaceAlternative* best = nullptr;
      for (const auto& [key, alt] : c.alternatives) {
        if (!best || preference_.Prefers(alt.key, alt.spot_distance_m, best->key, best->spot_distance_m))
          best = &alt;
      }
      if (best) shown_key = best->key;
    } else {
      if (c.max_along_m < options_.min_move_m) continue;
      if (SettlesBack(c)) continue;
      if (MoveResumed(c, episodes)) continue;
    }
    RecognizedAction a;
    a.name = PrimitiveName(shown_key.primitive);
    a.args = shown_key.Args();
    a.begin_frame = c.begin_frame;
    a.end_frame = c.end_frame;
    a.lead_frame = c.lead_frame;
    a.peak_confidence = c.peak;
    a.conf_ratio = c.ratio;
    SetRunnerUp(c.peak_readings, &a);
    out->leading.push_back(a);
  }
}

void ActionFilter::ForgetSettled(const BlockEpisodes& episodes) {
  for (auto it = accepted_.begin(); it != accepted_.end();) {
    const AcceptedAction& e = it->second;
    const ActorState* a = Actor(e.actor);
    const bool reachable = (a && a->last == e.slot) || (a && a->place_lock == e.slot) ||
                           episodes.at(e.actor).episode == e.episode;
    if ((e.recorded || e.dropped) && !reachable) {
      it = accepted_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace heed
