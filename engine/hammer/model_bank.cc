#include "engine/hammer/model_bank.h"

#include "engine/hammer/forward_models.h"

namespace heed {

bool ModelBank::Leads(const ModelState& a, const ModelState& b) const {
  const double ca = Reported(a), cb = Reported(b);
  if (ca != cb) return ca > cb;
  const bool pa = IsPlace(a.key.primitive), pb = IsPlace(b.key.primitive);
  if (pa != pb) return !pa;
  if (pa) return preference_.Prefers(a.key, a.spot_distance_m, b.key, b.spot_distance_m);
  return a.key < b.key;
}

ActorLead ModelBank::Update(int actor, const BlockEpisodes& episodes, HammerFrame* out) {
  const BlockTrack& track = episodes.at(actor);
  const BlockMotion& now = track.tracker.current();
  const BlockMotion& before = track.tracker.AtOrBefore(now.t_s - options_.forward.prediction_horizon_s);

  std::vector<ModelKey> keys;
  for (Primitive p :
       {Primitive::kMoveUp, Primitive::kMoveDown, Primitive::kMoveLeft, Primitive::kMoveRight}) {
    keys.push_back(ModelKey{p, actor, -1});
  }
  if (track.departed) {
    // Every other block may be the reference, relevant now or not: its
    // relevance is judged over the episode when the action is settled.
    for (const auto& [ref, ref_track] : episodes.tracks()) {
      if (ref == actor || BlockEpisodes::ReferenceMotion(ref_track, now) == nullptr) continue;
      keys.push_back(ModelKey{Primitive::kPlaceLeftOf, actor, ref});
      keys.push_back(ModelKey{Primitive::kPlaceRightOf, actor, ref});
    }
  }

  ActorLead lead;
  for (const ModelKey& key : keys) {
    ModelState& model = models_[key];
    model.key = key;
    ForwardVerdict verdict;
    if (IsPlace(key.primitive)) {
      verdict =
          PredictPlace(key.primitive, before, now,
                       *BlockEpisodes::ReferenceMotion(episodes.at(key.reference), now), options_.forward);
    } else {
      verdict = PredictMove(key.primitive, before, now, options_.forward);
    }
    const bool was_zero = model.confidence.running() <= 0;
    model.confidence.Update(verdict.correct);
    if (was_zero && model.confidence.running() > 0) {
      model.rise_frame = now.frame;
      model.rise_position_m = now.position_m;
    }
    model.correct = verdict.correct;
    model.last_update_frame = now.frame;
    model.spot_distance_m = verdict.spot_distance_m;
    model.spot_m = verdict.spot_m;
    if (Reported(model) <= 0) model.armed = true;
    const std::string name = key.ToString();
    out->updated.push_back(name);
    if (verdict.correct) out->correct.push_back(name);
    lead.group.push_back(&model);
  }

  // Eq. (3) over the models compared for this actor this frame: those
  // updated, except the ones that already led and whose prediction has
  // just failed. Such a model is the action that has ended; its leftover
  // confidence falls by 1 + N_r a frame but, after a long carry, would
  // otherwise outlast the short lowering that follows (docs/recognition.md).
  double sum = 0;
  int compared = 0;
  for (ModelState* m : lead.group) {
    const bool finished_action = !m->correct && !m->armed && m->confidence.running() > 0;
    if (finished_action) continue;
    sum += Reported(*m);
    ++compared;
    lead.compared.push_back(m);
    if (!lead.leader || Leads(*m, *lead.leader)) lead.leader = m;
  }
  const double mu = compared == 0 ? 0.0 : sum / compared;
  lead.ratio = lead.leader ? ConfRatio(Reported(*lead.leader), mu, options_.lead_factor) : 0.0;
  return lead;
}

void ModelBank::Report(HammerFrame* out) const {
  for (const auto& [key, model] : models_) out->confidence[key.ToString()] = Reported(model);
}

}  // namespace heed
