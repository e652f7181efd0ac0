#include "engine/hammer/lead_candidates.h"

#include <algorithm>

#include "engine/hammer/forward_models.h"

namespace heed {

LeadCandidate* CandidateQueue::Open(int actor) {
  auto it = open_.find(actor);
  if (it == open_.end()) return nullptr;
  for (LeadCandidate& c : queue_) {
    if (c.slot == it->second) return &c;
  }
  return nullptr;
}

void CandidateQueue::Finish(int actor) {
  LeadCandidate* c = Open(actor);
  if (c) c->finished = true;
  open_.erase(actor);
}

void CandidateQueue::FinishAll() {
  while (!open_.empty()) Finish(open_.begin()->first);
}

void CandidateQueue::DropEpisode(int actor, int episode) {
  for (LeadCandidate& c : queue_) {
    if (c.key.actor == actor && c.episode == episode) {
      c.dropped = true;
      c.finished = true;
    }
  }
  open_.erase(actor);
}

bool CandidateQueue::HasWaiting(int actor, int episode) const {
  for (const LeadCandidate& q : queue_) {
    if (q.key.actor == actor && q.episode == episode && !q.dropped) return true;
  }
  return false;
}

void CandidateQueue::Follow(int actor, const BlockTrack& track, const ActorLead& lead, ModelBank& bank,
                            bool first_of_episode) {
  const BlockMotion& now = track.tracker.current();
  ModelState* leader = lead.leader;
  LeadCandidate* current = Open(actor);
  if (lead.ratio > 1.0 && (!current || !(current->key == leader->key)) && leader->armed) {
    // A new episode of lead: the model becomes a candidate action.
    Finish(actor);
    LeadCandidate c;
    c.slot = slots_.Next();
    c.key = leader->key;
    c.episode = track.episode;
    c.lead_frame = now.frame;
    c.lead_t_s = now.t_s;
    c.begin_frame = leader->rise_frame;
    c.end_frame = now.frame;
    c.rise_position_m = leader->rise_position_m;
    c.rise_height_m = leader->rise_position_m.z() - 0.5 * now.size_m;
    queue_.push_back(c);
    open_.insert_or_assign(actor, c.slot);
    leader->armed = false;
    current = &queue_.back();
  }
  if (current && current->key == leader->key) current->ratio = std::max(current->ratio, lead.ratio);
  if (!current) return;

  const ModelState& model = bank.at(current->key);
  if (model.last_update_frame == now.frame) {
    if (model.correct) {
      current->end_frame = now.frame;
      current->peak = std::max(current->peak, model.confidence.running());
    }
    if (bank.Reported(model) > current->peak_reported) {
      // For the teacher only (RecognizedAction::runner_up / margin); no
      // decision reads it.
      current->peak_reported = bank.Reported(model);
      current->peak_readings.clear();
      for (const ModelState* m : lead.compared) current->peak_readings[m->key.ToString()] = bank.Reported(*m);
      current->peak_readings[current->key.ToString()] = bank.Reported(model);
    }
    if (IsPlace(current->key.primitive) && model.correct) {
      if (!now.moving) {
        ++current->rest_frames;
        current->rest_position_m = now.position_m;
      }
      // Near-ties with other place models of the same block (Fig. 5(d)):
      // every tied reference is kept; the preferred one among those that
      // turn out relevant is chosen when the action is settled.
      // Set down on the table: not moving, not held above it.
      const bool on_table =
          !now.moving && now.position_m.z() - 0.5 * now.size_m <= options_.elevated_margin_m;
      for (const ModelState* m : lead.group) {
        if (!IsPlace(m->key.primitive) || !m->correct || bank.Reported(*m) <= 0) continue;
        if (m != &model && bank.Reported(*m) < options_.place_tie_fraction * bank.Reported(model)) continue;
        PlaceAlternative& alt = current->alternatives[m->key];
        alt.key = m->key;
        alt.spot_distance_m = m->spot_distance_m;
        alt.peak = std::max(alt.peak, m->confidence.running());
        if (on_table)
          alt.set_down_m = std::min(alt.set_down_m, (now.position_m - m->spot_m).head<2>().norm());
      }
    }
    if (bank.Reported(model) <= 0) Finish(actor);
  }
  if (!IsPlace(current->key.primitive)) {
    double along = (now.position_m - current->rise_position_m).dot(MoveDirection(current->key.primitive));
    if (current->key.primitive == Primitive::kMoveUp && first_of_episode) {
      // The first lift of a manipulation is as high as the block got above
      // the table it rested on: most of a short, quick lift is over before
      // its model rises.
      along = std::max(along, now.position_m.z() - 0.5 * now.size_m);
    }
    current->max_along_m = std::max(current->max_along_m, along);
  }
}

}  // namespace heed
