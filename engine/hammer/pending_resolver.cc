#include "engine/hammer/pending_resolver.h"

namespace heed {

void PendingResolver::Resolve(bool force, double t_s, const BlockEpisodes& episodes, ActionFilter* filter,
                              ActionScript* script, HammerFrame* out) const {
  for (auto& [slot, e] : filter->accepted()) {
    if (e.recorded || e.dropped) continue;
    const BlockTrack& actor = episodes.at(e.actor);
    const int start = actor.EpisodeStart(e.episode);
    // The actor must have been relevant in the action's own episode (up to
    // relevance_grace_s after it ended): a block a bump slid, then the
    // teacher grasped later, is not a move of the bump.
    const bool actor_relevant =
        actor.RelevantBetween(start, actor.EpisodeEnd(e.episode) + options_.relevance_grace_s);
    const bool actor_expired = force || t_s - actor.EpisodeEnd(e.episode) >= options_.relevance_grace_s;
    if (!actor_relevant) {
      if (actor_expired) e.dropped = true;
      continue;
    }
    if (e.place) {
      bool all_relevant = true;
      for (const auto& [key, alt] : e.alternatives) all_relevant &= episodes.Relevant(key.reference, start);
      const bool expired =
          force || t_s - places_.Deadline(e.actor, e.set_down_frame, episodes) >= options_.relevance_grace_s;
      if (!all_relevant && !expired) continue;
      const PlaceAlternative* best = places_.Best(e.alternatives, start, false, episodes);
      // No tied reference relevant by the deadline: the set-down beside
      // one credits it (a reference nobody moves never becomes relevant).
      const bool by_set_down = !best && (best = places_.BestSetDown(e.alternatives)) != nullptr;
      if (!best) {
        e.dropped = true;
        continue;
      }
      e.action.args = best->key.Args();
      e.action.name = PrimitiveName(best->key.primitive);
      e.action.peak_confidence = best->peak;
      SetRunnerUp(e.peak_readings, &e.action);
      places_.SetChoice(e.alternatives, start, *best, episodes, &e.action, by_set_down);
    }
    e.recorded = true;
    script->Insert(slot, e.action);
    if (out) out->recorded.push_back(e.action);
  }
  filter->ForgetSettled(episodes);
  if (!out) return;
  for (const auto& [slot, e] : filter->accepted()) {
    if (e.recorded || e.dropped) continue;
    RecognizedAction shown = e.action;
    if (e.place) {
      const int start = episodes.at(e.actor).EpisodeStart(e.episode);
      const PlaceAlternative* best = places_.Best(e.alternatives, start, false, episodes);
      if (!best) best = places_.BestSetDown(e.alternatives);
      if (!best) best = places_.Best(e.alternatives, start, true, episodes);
      shown.name = PrimitiveName(best->key.primitive);
      shown.args = best->key.Args();
      SetRunnerUp(e.peak_readings, &shown);
    }
    out->pending.push_back(shown);
  }
}

}  // namespace heed
