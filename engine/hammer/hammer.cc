#include "engine/hammer/hammer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/options_check.h"

namespace heed {

bool HammerOptions::Check(std::string* error) const {
  if (!motion.Check(error)) return false;
  if (!forward.Check(error)) return false;
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(epsilon >= 0)) return fail("HammerOptions.epsilon must be >= 0");
  if (!(lead_factor > 0)) return fail("HammerOptions.lead_factor must be > 0");
  if (!(rest_s > 0)) return fail("HammerOptions.rest_s must be > 0 s");
  if (!(rest_radius_m > 0)) return fail("HammerOptions.rest_radius_m must be > 0 m");
  if (!(elevated_margin_m >= 0)) return fail("HammerOptions.elevated_margin_m must be >= 0 m");
  if (!(place_min_travel_m >= 0)) return fail("HammerOptions.place_min_travel_m must be >= 0 m");
  if (!(min_move_m >= 0)) return fail("HammerOptions.min_move_m must be >= 0 m");
  if (place_min_rest_frames < 0) return fail("HammerOptions.place_min_rest_frames must be >= 0");
  if (!(place_tie_fraction > 0 && place_tie_fraction <= 1)) {
    return fail("HammerOptions.place_tie_fraction must be in (0, 1]");
  }
  if (!(place_distance_tie_m >= 0)) return fail("HammerOptions.place_distance_tie_m must be >= 0 m");
  if (!(shake_grace_s >= 0)) return fail("HammerOptions.shake_grace_s must be >= 0 s");
  return true;
}

std::string RecognizedAction::ToString() const { return FormatAction(name, args); }

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

// One inverse model and its bookkeeping.
struct ModelState {
  ModelKey key;
  Confidence confidence;
  // Armed: may start a new episode of lead. Disarmed when it is recorded,
  // armed again once its reported confidence is back at 0.
  bool armed = true;
  bool correct = false;  // last verdict
  int last_update_frame = -1;
  // When the running value last rose from 0, and the actor's position at
  // the start of the motion window then (for the length of a move).
  int rise_frame = -1;
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  double spot_distance_m = 0;
};

// A model that took the lead, waiting to be recorded.
struct Candidate {
  int serial = 0;
  ModelKey key;
  ModelKey resolved;  // after the place tie-break
  int episode = 0;    // the actor's manipulation episode
  int lead_frame = 0;
  double lead_t_s = 0;
  int begin_frame = 0;
  int end_frame = 0;
  double peak = 0;
  double ratio = 0;
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  double max_along_m = 0;  // moves: furthest travel along the direction
  int rest_frames = 0;     // places: still frames at the spot
  Eigen::Vector3d rest_position_m = Eigen::Vector3d::Zero();
  bool finished = false;
  bool dropped = false;
};

// What the recogniser keeps about one block.
struct BlockTrack {
  explicit BlockTrack(const MotionOptions& options) : tracker(options) {}
  BlockMotionTracker tracker;
  bool in_episode = false;
  int episode = 0;
  // Where the block has stayed within rest_radius_m of since settled_t_s.
  Eigen::Vector3d settled_position_m = Eigen::Vector3d::Zero();
  double settled_t_s = kNever;
  bool shaken = false;  // the current episode contained a shake
  bool shaking_now = false;
  bool manipulated = false;
  // Where the block started (or last came to rest beside a block) and
  // whether it has since travelled place_min_travel_m from there.
  Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();
  bool departed = false;
  int candidate = -1;  // serial of the open candidate, -1 when none
  int last_action = -1;  // index into actions_ of its last recorded action
  int last_action_episode = -1;
  bool place_lock = false;  // a place was recorded where it rests
  Eigen::Vector3d place_lock_position_m = Eigen::Vector3d::Zero();
};

}  // namespace

struct Hammer::Impl {
  explicit Impl(const HammerOptions& o) : options(o) {}

  const HammerOptions& options;
  std::map<int, BlockTrack> tracks;
  std::map<ModelKey, ModelState> models;
  std::deque<Candidate> queue;
  std::vector<RecognizedAction> actions;
  int next_serial = 0;
  int frame = 0;
  double t_s = 0;
  std::set<int> relevant;
  std::set<int> registered;
  std::map<int, double> trv;

  BlockTrack& Track(int id) {
    auto it = tracks.find(id);
    if (it == tracks.end()) it = tracks.emplace(id, BlockTrack(options.motion)).first;
    return it->second;
  }

  Candidate* FindCandidate(int serial) {
    if (serial < 0) return nullptr;
    for (Candidate& c : queue) {
      if (c.serial == serial) return &c;
    }
    return nullptr;
  }

  double Reported(const ModelState& m) const { return m.confidence.Reported(options.epsilon); }

  double Trv(int id) const {
    auto it = trv.find(id);
    return it == trv.end() ? 0.0 : it->second;
  }

  // Place tie-break (Fig. 5(d)): true when a's reference is preferred to
  // b's: a registered reference first, then the closer spot, then the
  // more task-relevant (higher TRV) reference, then the lower id.
  bool PreferPlace(const ModelState& a, const ModelState& b) const {
    const bool ra = registered.count(a.key.reference) > 0;
    const bool rb = registered.count(b.key.reference) > 0;
    if (ra != rb) return ra;
    if (std::abs(a.spot_distance_m - b.spot_distance_m) > options.place_distance_tie_m) {
      return a.spot_distance_m < b.spot_distance_m;
    }
    const double ta = Trv(a.key.reference), tb = Trv(b.key.reference);
    if (ta != tb) return ta > tb;
    return a.key < b.key;
  }

  // Leader order within an actor's group: higher reported confidence;
  // on an exact tie moves before places, places by PreferPlace.
  bool Leads(const ModelState& a, const ModelState& b) const {
    const double ca = Reported(a), cb = Reported(b);
    if (ca != cb) return ca > cb;
    const bool pa = IsPlace(a.key.primitive), pb = IsPlace(b.key.primitive);
    if (pa != pb) return !pa;
    if (pa) return PreferPlace(a, b);
    return a.key < b.key;
  }

  void StartEpisode(BlockTrack& track, const Eigen::Vector3d& rest_position_m) {
    track.in_episode = true;
    ++track.episode;
    track.shaken = false;
    track.anchor_m = rest_position_m;
    track.departed = false;
    track.place_lock = false;
  }

  void FinishCandidate(BlockTrack& track) {
    Candidate* c = FindCandidate(track.candidate);
    if (c) c->finished = true;
    track.candidate = -1;
  }

  void DropCandidates(int actor, int episode) {
    for (Candidate& c : queue) {
      if (c.key.actor == actor && c.episode == episode) {
        c.dropped = true;
        c.finished = true;
      }
    }
    tracks.at(actor).candidate = -1;
  }

  // Motion, manipulation episodes and the place anchor of every block.
  void UpdateBlocks(const WorldState& world, const RelevanceFrame& relevance) {
    const std::set<int> shaking(relevance.shaking.begin(), relevance.shaking.end());
    for (const TrackedBlock& block : world.blocks) {
      BlockTrack& track = Track(block.id);
      const BlockMotion& m = track.tracker.Update(block, world.frame, world.t_s);
      track.shaking_now = shaking.count(block.id) > 0;
      track.manipulated = false;
      if (!m.valid) continue;  // hidden: no evidence this frame
      const bool elevated = m.position_m.z() > 0.5 * m.size_m + options.elevated_margin_m;
      // Still = staying within a radius of one position; the radius grows
      // with the noise so jitter neither keeps a resting block's episode
      // open nor starts a new one.
      const double radius_m = std::max(options.rest_radius_m, m.margin_m);
      if (track.settled_t_s == kNever ||
          (m.position_m - track.settled_position_m).norm() > radius_m) {
        track.settled_position_m = m.position_m;
        track.settled_t_s = world.t_s;
      }
      const bool settled = world.t_s - track.settled_t_s > options.rest_s;
      if (track.shaking_now) {
        // A shake is a registration, not an action (section III-C): the
        // whole episode it belongs to records nothing.
        if (!track.in_episode) StartEpisode(track, track.settled_position_m);
        if (!track.shaken) {
          track.shaken = true;
          DropCandidates(block.id, track.episode);
        }
      } else if (m.moving && !settled) {
        if (!track.in_episode) StartEpisode(track, track.settled_position_m);
      } else if (track.in_episode && !elevated && settled) {
        track.in_episode = false;
        FinishCandidate(track);
      }
      if (track.in_episode && !track.departed &&
          (m.position_m - track.anchor_m).norm() >= options.place_min_travel_m) {
        track.departed = true;
      }
      track.manipulated = track.in_episode && !track.shaken && !track.shaking_now;
    }
  }

  // Eq. (2) for the models of one manipulated actor, then eq. (3) within
  // them. Returns the group's leader (or nullptr) and its conf_ratio.
  const ModelState* UpdateActor(int actor, BlockTrack& track, HammerFrame* out, double* ratio_out) {
    const BlockMotion& now = track.tracker.current();
    const BlockMotion& before =
        track.tracker.AtOrBefore(now.t_s - options.forward.prediction_horizon_s);

    std::vector<ModelKey> keys;
    for (Primitive p : {Primitive::kMoveUp, Primitive::kMoveDown, Primitive::kMoveLeft,
                        Primitive::kMoveRight}) {
      keys.push_back(ModelKey{p, actor, -1});
    }
    if (track.departed) {
      for (auto& [ref, ref_track] : tracks) {
        if (ref == actor || !relevant.count(ref)) continue;
        const BlockMotion& r = ref_track.tracker.current();
        // A reference must be at rest where it is now, and known this frame.
        if (!r.valid || r.frame != now.frame || r.moving) continue;
        keys.push_back(ModelKey{Primitive::kPlaceLeftOf, actor, ref});
        keys.push_back(ModelKey{Primitive::kPlaceRightOf, actor, ref});
      }
    }

    std::vector<ModelState*> group;
    for (const ModelKey& key : keys) {
      ModelState& model = models[key];
      model.key = key;
      ForwardVerdict verdict;
      if (IsPlace(key.primitive)) {
        verdict = PredictPlace(key.primitive, before, now,
                               tracks.at(key.reference).tracker.current(), options.forward);
      } else {
        verdict = PredictMove(key.primitive, before, now, options.forward);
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
      if (Reported(model) <= 0) model.armed = true;
      const std::string name = key.ToString();
      out->updated.push_back(name);
      if (verdict.correct) out->correct.push_back(name);
      group.push_back(&model);
    }

    // Eq. (3) over the models compared for this actor this frame: those
    // updated, except the ones already recorded whose prediction has just
    // failed. Such a model is the action that has ended; its leftover
    // confidence falls by 1 + N_r a frame but, after a long carry, would
    // otherwise outlast the short lowering that follows (docs/recognition.md).
    double sum = 0;
    int compared = 0;
    ModelState* leader = nullptr;
    for (ModelState* m : group) {
      const bool finished_action = !m->correct && !m->armed && m->confidence.running() > 0;
      if (finished_action) continue;
      sum += Reported(*m);
      ++compared;
      if (!leader || Leads(*m, *leader)) leader = m;
    }
    const double mu = compared == 0 ? 0.0 : sum / compared;
    const double ratio = leader ? ConfRatio(Reported(*leader), mu, options.lead_factor) : 0.0;
    *ratio_out = ratio;
    if (!leader || Reported(*leader) <= 0) return nullptr;

    Candidate* current = FindCandidate(track.candidate);
    if (ratio > 1.0 && (!current || !(current->key == leader->key)) && leader->armed) {
      // A new episode of lead: the model becomes a candidate action.
      FinishCandidate(track);
      Candidate c;
      c.serial = next_serial++;
      c.key = leader->key;
      c.resolved = leader->key;
      c.episode = track.episode;
      c.lead_frame = now.frame;
      c.lead_t_s = now.t_s;
      c.begin_frame = leader->rise_frame;
      c.end_frame = now.frame;
      c.rise_position_m = leader->rise_position_m;
      queue.push_back(c);
      track.candidate = c.serial;
      leader->armed = false;
      current = &queue.back();
    }
    if (current && current->key == leader->key) current->ratio = std::max(current->ratio, ratio);

    if (current) {
      ModelState& model = models.at(current->key);
      if (model.last_update_frame == now.frame) {
        if (model.correct) {
          current->end_frame = now.frame;
          current->peak = std::max(current->peak, model.confidence.running());
        }
        if (IsPlace(current->key.primitive) && model.correct) {
          if (!now.moving) {
            ++current->rest_frames;
            current->rest_position_m = now.position_m;
          }
          // Near-ties with other place models of the same block go to the
          // preferred reference (Fig. 5(d)).
          const ModelState* best = &model;
          for (const ModelState* m : group) {
            if (!IsPlace(m->key.primitive) || !m->correct || Reported(*m) <= 0) continue;
            if (Reported(*m) < options.place_tie_fraction * Reported(model)) continue;
            if (PreferPlace(*m, *best)) best = m;
          }
          current->resolved = best->key;
          current->peak = std::max(current->peak, best->confidence.running());
        }
        if (Reported(model) <= 0) FinishCandidate(track);
      }
      if (!IsPlace(current->key.primitive)) {
        const double along = (now.position_m - current->rise_position_m).dot(
            MoveDirection(current->key.primitive));
        current->max_along_m = std::max(current->max_along_m, along);
      }
    }
    return leader;
  }

  // Records (or drops) candidates from the front of the queue, keeping the
  // order in which they took the lead.
  void Commit(bool force, HammerFrame* out) {
    while (!queue.empty()) {
      Candidate& c = queue.front();
      if (c.dropped) {
        queue.pop_front();
        continue;
      }
      if (!c.finished && !force) break;
      BlockTrack& track = tracks.at(c.key.actor);
      const bool ready = force || !track.in_episode || track.episode != c.episode ||
                         t_s - c.lead_t_s >= options.shake_grace_s;
      if (!ready) break;
      Record(c, track, out);
      queue.pop_front();
    }
  }

  void Record(const Candidate& c, BlockTrack& track, HammerFrame* out) {
    const bool place = IsPlace(c.key.primitive);
    if (!place && c.max_along_m < options.min_move_m) return;  // an adjustment
    if (place) {
      if (c.rest_frames < options.place_min_rest_frames) return;  // never rested there
      if (track.place_lock &&
          (c.rest_position_m - track.place_lock_position_m).norm() < options.place_min_travel_m) {
        return;  // one place action per set-down
      }
    }
    const ModelKey key = place ? c.resolved : c.key;
    if (!place && track.last_action >= 0 && track.last_action_episode == c.episode) {
      RecognizedAction& last = actions[track.last_action];
      if (last.name == PrimitiveName(key.primitive) && last.args == key.Args()) {
        // The same move resumed after a hesitation: one action.
        last.end_frame = std::max(last.end_frame, c.end_frame);
        last.peak_confidence = std::max(last.peak_confidence, c.peak);
        last.conf_ratio = std::max(last.conf_ratio, c.ratio);
        if (out) out->extended.push_back(track.last_action);
        return;
      }
    }
    RecognizedAction action;
    action.name = PrimitiveName(key.primitive);
    action.args = key.Args();
    action.begin_frame = c.begin_frame;
    action.end_frame = c.end_frame;
    action.lead_frame = c.lead_frame;
    action.peak_confidence = c.peak;
    action.conf_ratio = c.ratio;
    actions.push_back(action);
    if (out) out->recorded.push_back(action);
    track.last_action = static_cast<int>(actions.size()) - 1;
    track.last_action_episode = c.episode;
    if (place) {
      track.place_lock = true;
      track.place_lock_position_m = c.rest_position_m;
      // Place models wait until the block leaves this spot again.
      track.anchor_m = c.rest_position_m;
      track.departed = (track.tracker.current().position_m - c.rest_position_m).norm() >=
                       options.place_min_travel_m;
    }
  }
};

Hammer::Hammer(const HammerOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "Hammer");
  impl_ = std::make_unique<Impl>(options_);
}

Hammer::~Hammer() = default;

const std::vector<RecognizedAction>& Hammer::actions() const { return impl_->actions; }

HammerFrame Hammer::Update(const WorldState& world, const RelevanceFrame& relevance) {
  Impl& s = *impl_;
  HammerFrame out;
  out.frame = world.frame;
  out.t_s = world.t_s;
  s.frame = world.frame;
  s.t_s = world.t_s;
  s.relevant.clear();
  if (options_.ignore_relevance) {
    for (const TrackedBlock& b : world.blocks) s.relevant.insert(b.id);
  } else {
    s.relevant.insert(relevance.relevant.begin(), relevance.relevant.end());
  }
  s.registered = std::set<int>(relevance.registered.begin(), relevance.registered.end());
  s.trv = relevance.trv;

  s.UpdateBlocks(world, relevance);

  for (auto& [id, track] : s.tracks) {
    if (!track.manipulated || !s.relevant.count(id)) continue;
    out.manipulated.push_back(id);
    double ratio = 0;
    const ModelState* leader = s.UpdateActor(id, track, &out, &ratio);
    if (leader && s.Reported(*leader) > out.leader_confidence) {
      out.leader = leader->key.ToString();
      out.leader_confidence = s.Reported(*leader);
      out.leader_conf_ratio = ratio;
    }
  }

  s.Commit(false, &out);
  for (const auto& [key, model] : s.models) out.confidence[key.ToString()] = s.Reported(model);
  return out;
}

std::vector<RecognizedAction> Hammer::Finish() {
  Impl& s = *impl_;
  for (auto& [id, track] : s.tracks) s.FinishCandidate(track);
  HammerFrame out;
  s.Commit(true, &out);
  return out.recorded;
}

}  // namespace heed
