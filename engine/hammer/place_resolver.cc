#include "engine/hammer/place_resolver.h"

#include <algorithm>

namespace heed {

const PlaceAlternative* PlaceResolver::Best(const std::map<ModelKey, PlaceAlternative>& alternatives,
                                            int from_frame, bool any, const BlockEpisodes& episodes) const {
  const PlaceAlternative* best = nullptr;
  for (const auto& [key, alt] : alternatives) {
    if (!any && !episodes.Relevant(key.reference, from_frame)) continue;
    if (!best || preference_.Prefers(alt.key, alt.spot_distance_m, best->key, best->spot_distance_m))
      best = &alt;
  }
  return best;
}

bool PlaceResolver::Credited(const PlaceAlternative& alt) const {
  return alt.set_down_m < options_.place_set_down_credit_m;
}

const PlaceAlternative* PlaceResolver::BestSetDown(
    const std::map<ModelKey, PlaceAlternative>& alternatives) const {
  const PlaceAlternative* best = nullptr;
  for (const auto& [key, alt] : alternatives) {
    if (!Credited(alt)) continue;
    if (!best || preference_.Prefers(alt.key, alt.spot_distance_m, best->key, best->spot_distance_m))
      best = &alt;
  }
  return best;
}

void PlaceResolver::SetChoice(const std::map<ModelKey, PlaceAlternative>& alternatives, int from_frame,
                              const PlaceAlternative& best, const BlockEpisodes& episodes,
                              RecognizedAction* a, bool by_set_down) const {
  const PlaceAlternative* next = nullptr;
  bool other_tied = false;
  for (const auto& [key, alt] : alternatives) {
    if (key == best.key) continue;
    other_tied = true;
    if (by_set_down ? !Credited(alt) : !episodes.Relevant(key.reference, from_frame)) continue;
    if (!next || preference_.Prefers(alt.key, alt.spot_distance_m, next->key, next->spot_distance_m))
      next = &alt;
  }
  a->place_gap_m = 0;
  if (!next) {
    a->place_choice = by_set_down  ? PlaceRule::kSetDown
                      : other_tied ? PlaceRule::kRelevance
                                   : PlaceRule::kNone;
    return;
  }
  a->place_gap_m = next->spot_distance_m - best.spot_distance_m;
  preference_.Prefers(best.key, best.spot_distance_m, next->key, next->spot_distance_m, &a->place_choice);
}

double PlaceResolver::Deadline(int actor, int set_down_frame, const BlockEpisodes& episodes) const {
  double deadline = kEpisodeOpen;
  for (const auto& [id, track] : episodes.tracks()) {
    if (id == actor) continue;
    for (const Episode& ep : track.episodes) {
      if (ep.start_frame > set_down_frame && ep.departed && !ep.shaken && !ep.impulse &&
          track.RelevantBetween(ep.start_frame, ep.end_t_s + options_.relevance_grace_s)) {
        deadline = std::min(deadline, ep.end_t_s);
      }
    }
  }
  return deadline;
}

}  // namespace heed
