#include "engine/hammer/hammer.h"

#include <map>
#include <string>

#include "engine/core/options_check.h"
#include "engine/hammer/action_filter.h"
#include "engine/hammer/action_script.h"
#include "engine/hammer/block_episodes.h"
#include "engine/hammer/lead_candidates.h"
#include "engine/hammer/model_bank.h"
#include "engine/hammer/pending_resolver.h"
#include "engine/hammer/place_resolver.h"
#include "engine/hammer/reference_preference.h"

namespace heed {

struct Hammer::Impl {
  explicit Impl(const HammerOptions& o)
      : options(o),
        preference(o.place_distance_tie_m),
        episodes(o),
        bank(o, preference),
        candidates(o),
        filter(o, preference),
        places(o, preference),
        resolver(o, places) {}

  const HammerOptions& options;
  ReferencePreference preference;  // this frame's registrations and TRVs
  BlockEpisodes episodes;
  ModelBank bank;
  CandidateQueue candidates;
  ActionFilter filter;
  PlaceResolver places;
  PendingResolver resolver;
  ActionScript script;
  std::vector<ImpulseEvent> impulses;
  double t_s = 0;  // of the last frame

  // What an episode's start, recognised shake or end means for the
  // candidates and accepted actions of its block.
  void OnEpisodeEvent(const EpisodeEvent& event, HammerFrame* out) {
    switch (event.kind) {
      case EpisodeEvent::Kind::kStarted:
        filter.OnEpisodeStart(event.block);
        break;
      case EpisodeEvent::Kind::kShakeRecognised:
        // A shake is a registration, not an action (section III-C): the
        // episode's candidates and its still pending actions go.
        candidates.DropEpisode(event.block, event.episode);
        filter.DropEpisode(event.block, event.episode);
        break;
      case EpisodeEvent::Kind::kEnded:
        candidates.Finish(event.block);
        if (event.is_impulse) DropImpulse(event, out);
        filter.ImplyEndLowering(event.block, event.episode, candidates, episodes);
        break;
    }
  }

  // A bump (HammerOptions::impulse_max_s): like a shake, its candidates
  // and pending actions go; the teacher may be asked about those.
  void DropImpulse(const EpisodeEvent& event, HammerFrame* out) {
    ImpulseEvent impulse = event.impulse;
    std::map<ActionSlot, std::string> dropped;  // lead order
    for (const LeadCandidate& c : candidates.queue()) {
      if (c.key.actor == event.block && c.episode == event.episode && !c.dropped)
        dropped[c.slot] = c.key.ToString();
    }
    filter.PendingNames(event.block, event.episode, &dropped);
    for (const auto& [slot, name] : dropped) impulse.dropped.push_back(name);
    impulse.had_actions = !dropped.empty();
    candidates.DropEpisode(event.block, event.episode);
    filter.DropEpisode(event.block, event.episode);
    impulses.push_back(impulse);
    if (out) out->impulses.push_back(impulse);
  }
};

Hammer::Hammer(const HammerOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "Hammer");
  impl_ = std::make_unique<Impl>(options_);
}

Hammer::~Hammer() = default;

const std::vector<RecognizedAction>& Hammer::actions() const { return impl_->script.actions(); }

const std::vector<ImpulseEvent>& Hammer::impulses() const { return impl_->impulses; }

HammerFrame Hammer::Update(const WorldState& world, const RelevanceFrame& relevance,
                           const std::set<int>& relevant_ahead) {
  Impl& s = *impl_;
  HammerFrame out;
  out.frame = world.frame;
  out.t_s = world.t_s;
  s.t_s = world.t_s;
  std::set<int> relevant;
  if (options_.ignore_relevance) {
    for (const TrackedBlock& b : world.blocks) relevant.insert(b.id);
  } else {
    relevant.insert(relevance.relevant.begin(), relevance.relevant.end());
  }
  s.preference.Observe(relevance.registered, relevance.trv);

  s.episodes.UpdateRelevance(relevant, world.frame, world.t_s);
  for (const EpisodeEvent& event : s.episodes.Update(world, relevance)) s.OnEpisodeEvent(event, &out);

  // A manipulated block's models are made and updated once it has been
  // relevant in this manipulation episode, or is known to become relevant
  // (gate_models); the pending resolver then settles each action
  // (docs/recognition.md, "Relevance over an episode").
  for (auto& [id, track] : s.episodes.tracks()) {
    if (!track.manipulated) continue;
    out.manipulated.push_back(id);
    if (options_.gate_models && !track.RelevantSince(track.EpisodeStart(track.episode)) &&
        relevant_ahead.count(id) == 0) {
      out.gated.push_back(id);
      continue;
    }
    const ActorLead lead = s.bank.Update(id, s.episodes, &out);
    if (!lead.leader || s.bank.Reported(*lead.leader) <= 0) continue;
    const AcceptedAction* last = s.filter.LastAccepted(id);
    s.candidates.Follow(id, track, lead, s.bank, !last || last->episode != track.episode);
    if (s.bank.Reported(*lead.leader) > out.leader_confidence) {
      out.leader = lead.leader->key.ToString();
      out.leader_confidence = s.bank.Reported(*lead.leader);
      out.leader_conf_ratio = lead.ratio;
    }
  }

  s.filter.Commit(false, s.t_s, &s.candidates, &s.episodes, &s.script, &out);
  s.resolver.Resolve(false, s.t_s, s.episodes, &s.filter, &s.script, &out);
  s.bank.Report(&out);
  s.filter.ShowLeading(s.candidates, s.episodes, &out);
  return out;
}

std::vector<RecognizedAction> Hammer::Finish() {
  Impl& s = *impl_;
  s.candidates.FinishAll();
  HammerFrame out;
  s.filter.Commit(true, s.t_s, &s.candidates, &s.episodes, &s.script, &out);
  s.resolver.Resolve(true, s.t_s, s.episodes, &s.filter, &s.script, &out);
  return out.recorded;
}

}  // namespace heed
