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
  if (!(settle_fraction >= 0 && settle_fraction <= 1)) {
    return fail("HammerOptions.settle_fraction must be in [0, 1]");
  }
  if (place_min_rest_frames < 0) return fail("HammerOptions.place_min_rest_frames must be >= 0");
  if (!(place_tie_fraction > 0 && place_tie_fraction <= 1)) {
    return fail("HammerOptions.place_tie_fraction must be in (0, 1]");
  }
  if (!(place_distance_tie_m >= 0)) return fail("HammerOptions.place_distance_tie_m must be >= 0 m");
  if (!(shake_grace_s >= 0)) return fail("HammerOptions.shake_grace_s must be >= 0 s");
  if (!(relevance_grace_s >= 0)) return fail("HammerOptions.relevance_grace_s must be >= 0 s");
  if (!(impulse_max_s >= 0)) return fail("HammerOptions.impulse_max_s must be >= 0 s");
  return true;
}

std::string RecognizedAction::ToString() const { return FormatAction(name, args); }

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();
constexpr double kOpen = std::numeric_limits<double>::infinity();

// One inverse model and its bookkeeping.
struct ModelState {
  ModelKey key;
  Confidence confidence;
  // Armed: may start a new episode of lead. Disarmed when it becomes a
  // candidate, armed again once its reported confidence is back at 0.
  bool armed = true;
  bool correct = false;  // last verdict
  int last_update_frame = -1;
  // When the running value last rose from 0, and the actor's position at
  // the start of the motion window then (for the length of a move).
  int rise_frame = -1;
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  double spot_distance_m = 0;
};

// A place model that tied with a place candidate (Fig. 5(d)): one of the
// references the set-down may have meant.
struct PlaceAlternative {
  ModelKey key;
  double spot_distance_m = 0;  // at the last frame it tied
  double peak = 0;             // eq. (2), running value
};

// A model that took the lead, waiting until it is finished.
struct Candidate {
  int serial = 0;  // lead order
  ModelKey key;
  int episode = 0;  // the actor's manipulation episode
  int lead_frame = 0;
  double lead_t_s = 0;
  int begin_frame = 0;
  int end_frame = 0;
  double peak = 0;
  double ratio = 0;
  Eigen::Vector3d rise_position_m = Eigen::Vector3d::Zero();
  double rise_height_m = 0;  // the block's height above the table there
  double max_along_m = 0;  // moves: furthest travel along the direction
  int rest_frames = 0;     // places: still frames at the spot
  Eigen::Vector3d rest_position_m = Eigen::Vector3d::Zero();
  // Places: the tied references, the candidate's own included.
  std::map<ModelKey, PlaceAlternative> alternatives;
  // The reported confidence (eq. 2) of every model of the actor compared
  // with it (eq. 3), at the frame its own reported confidence was highest
  // while it was the candidate: what the runner-up and margin are read
  // from. Its own value is `peak_reported`.
  std::map<std::string, double> peak_readings;
  double peak_reported = 0;
  bool finished = false;
  bool dropped = false;
};

// A recognised action: pending until its blocks' relevance is settled,
// then recorded (in actions()) or dropped.
struct Entry {
  int serial = 0;  // lead order (the candidate's)
  RecognizedAction action;
  int actor = -1;
  int episode = 0;
  bool place = false;
  std::map<ModelKey, PlaceAlternative> alternatives;  // places
  std::map<std::string, double> peak_readings;  // the candidate's
  int set_down_frame = 0;  // places: the frame the place took the lead
  Primitive primitive = Primitive::kMoveUp;
  double travel_m = 0;  // moves: how far the block went along the move
  double height_m = 0;  // moves: the block's height above the table at its start
  bool recorded = false;
  bool dropped = false;
};

// One manipulation episode of a block.
struct Episode {
  int start_frame = 0;
  double start_t_s = 0;
  double end_t_s = kOpen;  // +inf while open
  int end_frame = 0;       // the frame it ended (while open: 0)
  bool departed = false;   // travelled place_min_travel_m
  bool shaken = false;
  // For the impulse rule: ever in the air, the last frame seen moving, and
  // where it started.
  bool elevated = false;
  int last_moving_frame = 0;
  double last_moving_t_s = 0;
  Eigen::Vector3d start_position_m = Eigen::Vector3d::Zero();
  bool impulse = false;
};

// A run of frames [first, last] where a block was relevant; first_t_s is
// the time of `first`.
struct RelevantRun {
  int first = 0;
  int last = 0;
  double first_t_s = 0;
};

// What the recogniser keeps about one block.
struct BlockTrack {
  explicit BlockTrack(const MotionOptions& options) : tracker(options) {}
  BlockMotionTracker tracker;
  bool in_episode = false;
  int episode = 0;  // 1-based index into episodes, 0 before the first
  std::vector<Episode> episodes;
  // Where the block has stayed within rest_radius_m of since settled_t_s.
  Eigen::Vector3d settled_position_m = Eigen::Vector3d::Zero();
  double settled_t_s = kNever;
  // Its last motion estimate while seen at rest (invalid once it was seen
  // moving since): where it stands while the hand hides it.
  BlockMotion last_still;
  bool shaken = false;  // the current episode contained a shake
  bool shaking_now = false;
  bool manipulated = false;
  // Where the block started (or last came to rest beside a block) and
  // whether it has since travelled place_min_travel_m from there.
  Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();
  // Where it last rested outside an episode (for ImpulseEvent's slide).
  Eigen::Vector3d resting_m = Eigen::Vector3d::Zero();
  bool departed = false;
  int candidate = -1;  // serial of the open candidate, -1 when none
  int last_entry = -1;  // serial of its last accepted action, -1 when none
  int place_lock = -1;  // serial of the place accepted where it rests, or -1
  Eigen::Vector3d place_lock_position_m = Eigen::Vector3d::Zero();
  // Relevance history: runs [first, last] of frames where the block was in
  // RelevanceFrame::relevant (TRV over threshold or registered).
  std::vector<RelevantRun> relevant_runs;

  // True when the block was relevant at some frame >= `from_frame`.
  bool RelevantSince(int from_frame) const {
    return !relevant_runs.empty() && relevant_runs.back().last >= from_frame;
  }
  // True when it was relevant at some frame >= `from_frame` that was no
  // later than `until_t_s`.
  bool RelevantBetween(int from_frame, double until_t_s) const {
    for (auto it = relevant_runs.rbegin(); it != relevant_runs.rend(); ++it) {
      if (it->last < from_frame) return false;
      if (it->first_t_s <= until_t_s) return true;
    }
    return false;
  }
};

}  // namespace

struct Hammer::Impl {
  explicit Impl(const HammerOptions& o) : options(o) {}

  const HammerOptions& options;
  std::map<int, BlockTrack> tracks;
  std::map<ModelKey, ModelState> models;
  std::deque<Candidate> queue;
  std::map<int, Entry> entries;  // by serial: accepted actions, pending or settled
  std::vector<RecognizedAction> actions;
  std::vector<ImpulseEvent> impulses;
  std::vector<int> action_serials;  // serial of each of actions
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

  Entry* FindEntry(int serial) {
    auto it = entries.find(serial);
    return it == entries.end() ? nullptr : &it->second;
  }

  double Reported(const ModelState& m) const { return m.confidence.Reported(options.epsilon); }

  double Trv(int id) const {
    auto it = trv.find(id);
    return it == trv.end() ? 0.0 : it->second;
  }

  // Place tie-break (Fig. 5(d)): true when reference a is preferred to b:
  // a registered reference first, then the closer spot, then the more
  // task-relevant (higher TRV) reference, then the lower id. `rule`, when
  // given, gets the name of the one that decided (RecognizedAction::
  // place_choice).
  bool PreferReference(const ModelKey& a, double a_distance_m, const ModelKey& b, double b_distance_m,
                       std::string* rule = nullptr) const {
    auto decided = [rule](const char* name, bool a_first) {
      if (rule) *rule = name;
      return a_first;
    };
    const bool ra = registered.count(a.reference) > 0;
    const bool rb = registered.count(b.reference) > 0;
    if (ra != rb) return decided("registered", ra);
    if (std::abs(a_distance_m - b_distance_m) > options.place_distance_tie_m) {
      return decided("closer", a_distance_m < b_distance_m);
    }
    const double ta = Trv(a.reference), tb = Trv(b.reference);
    if (ta != tb) return decided("trv", ta > tb);
    return decided("id", a < b);
  }
  bool PreferPlace(const ModelState& a, const ModelState& b) const {
    return PreferReference(a.key, a.spot_distance_m, b.key, b.spot_distance_m);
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
    track.place_lock = -1;
  }

  void FinishCandidate(BlockTrack& track) {
    Candidate* c = FindCandidate(track.candidate);
    if (c) c->finished = true;
    track.candidate = -1;
  }

  // A shake: the episode's candidates and its still pending actions go.
  void DropCandidates(int actor, int episode) {
    for (Candidate& c : queue) {
      if (c.key.actor == actor && c.episode == episode) {
        c.dropped = true;
        c.finished = true;
      }
    }
    for (auto& [serial, e] : entries) {
      if (e.actor == actor && e.episode == episode && !e.recorded) e.dropped = true;
    }
    tracks.at(actor).candidate = -1;
  }

  // Whether the demonstrator handled the block (lifted or shook it) in an
  // episode before the current one (HammerOptions::impulse_handled_only).
  static bool HandledBefore(const BlockTrack& track) {
    for (size_t i = 0; i + 1 < track.episodes.size(); ++i) {
      if (track.episodes[i].elevated || track.episodes[i].shaken) return true;
    }
    return false;
  }

  // At the end of an episode: one that never left the table and moved for
  // less than impulse_max_s was a bump (HammerOptions::impulse_max_s); like
  // a shake, its candidates and pending actions go. The block stays where
  // it came to rest: its next episode (and place references) start there.
  void EndImpulse(int id, BlockTrack& track, const BlockMotion& m, HammerFrame* out) {
    Episode& ep = track.episodes.back();
    if (options.impulse_max_s <= 0 || ep.elevated || ep.shaken) return;
    if (ep.last_moving_t_s - ep.start_t_s >= options.impulse_max_s) return;
    if (options.impulse_handled_only && !HandledBefore(track)) return;
    ep.impulse = true;
    ImpulseEvent event;
    event.block = id;
    event.begin_frame = ep.start_frame;
    event.end_frame = ep.last_moving_frame;
    event.displacement_m = (m.position_m - ep.start_position_m).norm();
    event.duration_s = ep.last_moving_t_s - ep.start_t_s;
    std::map<int, std::string> dropped;  // by serial: lead order
    for (const Candidate& c : queue) {
      if (c.key.actor == id && c.episode == track.episode && !c.dropped) dropped[c.serial] = c.key.ToString();
    }
    for (const auto& [serial, e] : entries) {
      if (e.actor == id && e.episode == track.episode && !e.recorded && !e.dropped) {
        dropped[serial] = e.action.ToString();
      }
    }
    for (const auto& [serial, name] : dropped) event.dropped.push_back(name);
    event.had_actions = !dropped.empty();
    DropCandidates(id, track.episode);
    impulses.push_back(event);
    if (out) out->impulses.push_back(event);
  }

  // The relevance history of every block.
  void UpdateRelevance() {
    for (int id : relevant) {
      BlockTrack& track = Track(id);
      if (!track.relevant_runs.empty() && track.relevant_runs.back().last == frame - 1) {
        track.relevant_runs.back().last = frame;
      } else if (track.relevant_runs.empty() || track.relevant_runs.back().last < frame) {
        track.relevant_runs.push_back(RelevantRun{frame, frame, t_s});
      }
    }
  }

  // Motion, manipulation episodes and the place anchor of every block.
  void UpdateBlocks(const WorldState& world, const RelevanceFrame& relevance, HammerFrame* out) {
    const std::set<int> shaking(relevance.shaking.begin(), relevance.shaking.end());
    const std::set<int> recognised_shakes(relevance.shakes_recognised.begin(), relevance.shakes_recognised.end());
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
      const bool elevated = m.position_m.z() > 0.5 * m.size_m + options.elevated_margin_m;
      // Still = staying within a radius of one position; the radius grows
      // with the noise so jitter neither keeps a resting block's episode
      // open nor starts a new one.
      const double radius_m = std::max(options.rest_radius_m, m.margin_m);
      if (track.settled_t_s == kNever) track.resting_m = m.position_m;  // first sighting
      if (track.settled_t_s == kNever ||
          (m.position_m - track.settled_position_m).norm() > radius_m) {
        track.settled_position_m = m.position_m;
        track.settled_t_s = world.t_s;
      }
      const bool settled = world.t_s - track.settled_t_s > options.rest_s;
      if (track.shaking_now || recognised_shakes.count(block.id) > 0) {
        // A shake is a registration, not an action (section III-C): once it
        // is recognised, the whole episode it belongs to records nothing.
        // While it is flagged the manipulation goes on (no rest ends it).
        if (!track.in_episode) StartEpisode(track, track.settled_position_m);
        if (!track.shaken && recognised_shakes.count(block.id) > 0) {
          track.shaken = true;
          track.episodes.back().shaken = true;
          DropCandidates(block.id, track.episode);
        }
      } else if (m.moving && !settled) {
        if (!track.in_episode) {
          StartEpisode(track, track.settled_position_m);
          track.episodes.back().start_position_m = track.resting_m;
        }
      } else if (track.in_episode && !elevated && settled) {
        track.in_episode = false;
        track.episodes.back().end_t_s = world.t_s;
        track.episodes.back().end_frame = world.frame;
        FinishCandidate(track);
        EndImpulse(block.id, track, m, out);
        ImplyEndLowering(block.id, track.episode);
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
          (m.position_m - track.anchor_m).norm() >= options.place_min_travel_m) {
        track.departed = true;
        track.episodes.back().departed = true;
      }
      // Frames the relevance stage flags as shaking stay evidence until the
      // shake is recognised: a quick wobble of a jittery track is flagged
      // too, and the actions of a real shake are still waiting out
      // shake_grace_s when it is recognised, so they are dropped then.
      track.manipulated = track.in_episode && !track.shaken;
    }
  }

  // Where a place model's reference is: at rest where it is seen this
  // frame; or, while it is hidden (the hand setting a block down beside it
  // often covers its tags) and not being manipulated, where it was last
  // seen at rest. Nullptr when it cannot be a reference now.
  static const BlockMotion* ReferenceMotion(const BlockTrack& ref_track, const BlockMotion& now) {
    const BlockMotion& r = ref_track.tracker.current();
    if (r.valid && r.frame == now.frame) return r.moving ? nullptr : &r;
    if (ref_track.in_episode || !ref_track.last_still.valid) return nullptr;
    return &ref_track.last_still;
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
      // Every other block may be the reference, relevant now or not: its
      // relevance is judged over the episode when the action is settled.
      for (auto& [ref, ref_track] : tracks) {
        if (ref == actor || ReferenceMotion(ref_track, now) == nullptr) continue;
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
        verdict = PredictPlace(key.primitive, before, now, *ReferenceMotion(tracks.at(key.reference), now),
                               options.forward);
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
    // updated, except the ones that already led and whose prediction has
    // just failed. Such a model is the action that has ended; its leftover
    // confidence falls by 1 + N_r a frame but, after a long carry, would
    // otherwise outlast the short lowering that follows (docs/recognition.md).
    double sum = 0;
    int compared = 0;
    ModelState* leader = nullptr;
    std::vector<const ModelState*> compared_models;
    for (ModelState* m : group) {
      const bool finished_action = !m->correct && !m->armed && m->confidence.running() > 0;
      if (finished_action) continue;
      sum += Reported(*m);
      ++compared;
      compared_models.push_back(m);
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
      // Serials go in threes: the one before a candidate is kept for the
      // lift or lowering it may imply (AddImplied), the one after it for
      // the lowering that ends its manipulation (ImplyEndLowering).
      next_serial += 3;
      c.serial = next_serial;
      c.key = leader->key;
      c.episode = track.episode;
      c.lead_frame = now.frame;
      c.lead_t_s = now.t_s;
      c.begin_frame = leader->rise_frame;
      c.end_frame = now.frame;
      c.rise_position_m = leader->rise_position_m;
      c.rise_height_m = leader->rise_position_m.z() - 0.5 * now.size_m;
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
        if (Reported(model) > current->peak_reported) {
          // For the teacher only (RecognizedAction::runner_up / margin);
          // no decision reads it.
          current->peak_reported = Reported(model);
          current->peak_readings.clear();
          for (const ModelState* m : compared_models) current->peak_readings[m->key.ToString()] = Reported(*m);
          current->peak_readings[current->key.ToString()] = Reported(model);
        }
        if (IsPlace(current->key.primitive) && model.correct) {
          if (!now.moving) {
            ++current->rest_frames;
            current->rest_position_m = now.position_m;
          }
          // Near-ties with other place models of the same block (Fig.
          // 5(d)): every tied reference is kept; the preferred one among
          // those that turn out relevant is chosen when the action is
          // settled.
          for (const ModelState* m : group) {
            if (!IsPlace(m->key.primitive) || !m->correct || Reported(*m) <= 0) continue;
            if (m != &model && Reported(*m) < options.place_tie_fraction * Reported(model)) continue;
            PlaceAlternative& alt = current->alternatives[m->key];
            alt.key = m->key;
            alt.spot_distance_m = m->spot_distance_m;
            alt.peak = std::max(alt.peak, m->confidence.running());
          }
        }
        if (Reported(model) <= 0) FinishCandidate(track);
      }
      if (!IsPlace(current->key.primitive)) {
        double along = (now.position_m - current->rise_position_m).dot(MoveDirection(current->key.primitive));
        const Entry* last = FindEntry(track.last_entry);
        if (current->key.primitive == Primitive::kMoveUp && (!last || last->episode != track.episode)) {
          // The first lift of a manipulation is as high as the block got
          // above the table it rested on: most of a short, quick lift is
          // over before its model rises.
          along = std::max(along, now.position_m.z() - 0.5 * now.size_m);
        }
        current->max_along_m = std::max(current->max_along_m, along);
      }
    }
    return leader;
  }

  // Accepts (or drops) finished candidates from the front of the queue,
  // keeping the order in which they took the lead.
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
      Accept(c, track, out);
      const int actor = c.key.actor, episode = c.episode;
      queue.pop_front();
      if (EpisodeEnd(actor, episode) < kOpen) ImplyEndLowering(actor, episode);
    }
  }

  // A manipulation that ended with the block at rest on the table, whose
  // last move since its last place was a carry in the air, was lowered at
  // its end though no lowering was seen (the hand hid it, or it was too
  // short or quick for its model, as the lifts AddImpliedLift covers): the
  // moveDown is implied, as before a place (AddImpliedLowering). Waits
  // until the episode's candidates are all accepted.
  void ImplyEndLowering(int actor, int episode) {
    for (const Candidate& q : queue) {
      if (q.key.actor == actor && q.episode == episode && !q.dropped) return;
    }
    const BlockTrack& track = tracks.at(actor);
    if (episode < 1 || episode > static_cast<int>(track.episodes.size())) return;
    const Episode& ep = track.episodes[episode - 1];
    if (ep.shaken || ep.impulse) return;
    const std::vector<Entry*> moves = MovesSinceSetDown(actor, episode);
    if (moves.empty()) return;
    const Entry& last = *moves.front();
    if (last.primitive == Primitive::kMoveUp || last.primitive == Primitive::kMoveDown) return;
    if (last.height_m < options.min_move_m) return;  // carried along the table
    if (entries.count(last.serial + 1)) return;
    const int end_frame = std::max(ep.end_frame, last.action.end_frame);
    AddImpliedEntry(last.serial + 1, actor, episode, Primitive::kMoveDown, last.height_m, last.action.end_frame,
                    end_frame, end_frame);
  }

  // The Table I checks; a candidate that passes becomes a pending entry
  // (or extends / joins an earlier one).
  void Accept(const Candidate& c, BlockTrack& track, HammerFrame* out) {
    const bool place = IsPlace(c.key.primitive);
    if (!place && c.max_along_m < options.min_move_m) return;  // an adjustment
    if (place) {
      if (c.rest_frames < options.place_min_rest_frames) return;  // never rested there
      if (track.place_lock >= 0 &&
          (c.rest_position_m - track.place_lock_position_m).norm() < options.place_min_travel_m) {
        // One place action per set-down. While the first is pending, the
        // references of this one are more it may have meant.
        Entry* first = FindEntry(track.place_lock);
        if (first && !first->recorded && !first->dropped) {
          for (const auto& [key, alt] : c.alternatives) {
            if (!first->alternatives.count(key)) first->alternatives[key] = alt;
          }
        }
        return;
      }
    }
    if (!place && SettlesBack(c)) return;
    if (!place) {
      if (Entry* resumed = MoveResumed(c)) {
        resumed->travel_m += c.max_along_m;
        RecognizedAction grown = resumed->action;
        grown.end_frame = std::max(grown.end_frame, c.end_frame);
        grown.peak_confidence = std::max(grown.peak_confidence, c.peak);
        grown.conf_ratio = std::max(grown.conf_ratio, c.ratio);
        resumed->action = grown;
        if (resumed->recorded) {
          const int index = ActionIndex(resumed->serial);
          actions[index] = grown;
          if (out) out->extended.push_back(index);
        }
        return;
      }
    }
    if (!place && c.key.primitive != Primitive::kMoveUp && c.key.primitive != Primitive::kMoveDown) {
      AddImpliedLift(c);
    }
    if (place) AddImpliedLowering(c);
    Entry e;
    e.serial = c.serial;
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
    entries[e.serial] = e;
    track.last_entry = e.serial;
    if (place) {
      track.place_lock = e.serial;
      track.place_lock_position_m = c.rest_position_m;
      // Place models wait until the block leaves this spot again.
      track.anchor_m = c.rest_position_m;
      track.departed = (track.tracker.current().position_m - c.rest_position_m).norm() >=
                       options.place_min_travel_m;
    }
  }

  // The same move resumed in this manipulation: an earlier move of the
  // episode with the same name and block, with no move back the other way
  // and no set-down since. A hesitant lift that goes on while the carry has
  // begun (up, across, up again, across again) is one lift and one carry:
  // the moves after a hesitation are one action (Table I), whether or not
  // another direction was also moving in between.
  Entry* MoveResumed(const Candidate& c) {
    const Eigen::Vector3d direction = MoveDirection(c.key.primitive);
    for (Entry* e : MovesSinceSetDown(c)) {
      if (MoveDirection(e->primitive).dot(direction) < -0.5) return nullptr;
      if (e->action.name == PrimitiveName(c.key.primitive) && e->action.args == c.key.Args()) return e;
    }
    return nullptr;
  }

  // Straight back a short way after a move of this manipulation (less than
  // settle_fraction of its travel): settling after an overshoot or a bob at
  // the top of a lift, an adjustment (Table I), not an action. Moves at
  // right angles in between do not hide the move it settles: an overshoot
  // is often taken back while the lowering has begun.
  bool SettlesBack(const Candidate& c) {
    const Eigen::Vector3d direction = MoveDirection(c.key.primitive);
    for (const Entry* e : MovesSinceSetDown(c)) {
      const double along = MoveDirection(e->primitive).dot(direction);
      if (along > 0.5) return false;  // the same way: not back
      if (along < -0.5) return c.max_along_m < options.settle_fraction * e->travel_m;
    }
    return false;
  }

  // The moves of c's actor in c's manipulation since its last place, newest
  // first (not dropped ones).
  std::vector<Entry*> MovesSinceSetDown(const Candidate& c) { return MovesSinceSetDown(c.key.actor, c.episode); }
  std::vector<Entry*> MovesSinceSetDown(int actor, int episode) {
    std::vector<Entry*> moves;
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
      Entry& e = it->second;
      if (e.actor != actor || e.dropped) continue;
      if (e.episode != episode || e.place) break;
      moves.push_back(&e);
    }
    return moves;
  }

  // A carry that is the first move of its manipulation and starts with the
  // block in the air (at least min_move_m above the table) was lifted
  // first, however slowly or briefly: the lift is added before it, marked
  // implied (no model led it, so its confidence is 0). A short lift seen by
  // one camera, or a slow one, stays inside the forward models' noise
  // margin (task 2's 4-7 cm moveUp(3)), but the block cannot be carried at
  // that height without it.
  void AddImpliedLift(const Candidate& c) {
    if (c.rise_height_m < options.min_move_m) return;
    for (const auto& [serial, e] : entries) {
      if (e.actor == c.key.actor && e.episode == c.episode && !e.dropped) return;  // not the first move
    }
    AddImplied(c, Primitive::kMoveUp, EpisodeStart(c.key.actor, c.episode), c.rise_height_m);
  }

  // The same the other way: a place that follows a carry in the air, with
  // no moveDown since, was lowered onto the table before it.
  void AddImpliedLowering(const Candidate& c) {
    const std::vector<Entry*> moves = MovesSinceSetDown(c);
    if (moves.empty()) return;
    const Entry& last = *moves.front();
    if (last.primitive == Primitive::kMoveUp || last.primitive == Primitive::kMoveDown) return;
    if (last.height_m < options.min_move_m) return;  // carried along the table
    AddImplied(c, Primitive::kMoveDown, last.action.end_frame, last.height_m);
  }

  // An implied move of c's actor just before c in the script (the serial
  // before c's), from begin_frame to c's rise.
  void AddImplied(const Candidate& c, Primitive primitive, int begin_frame, double travel_m) {
    AddImpliedEntry(c.serial - 1, c.key.actor, c.episode, primitive, travel_m, begin_frame, c.begin_frame,
                    c.lead_frame);
  }
  // An implied move (no model led it: confidence 0) at `serial`.
  void AddImpliedEntry(int serial, int actor, int episode, Primitive primitive, double travel_m, int begin_frame,
                       int end_frame, int lead_frame) {
    Entry e;
    e.serial = serial;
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
    entries[serial] = e;
    BlockTrack& track = tracks.at(actor);
    track.last_entry = std::max(track.last_entry, serial);
  }

  // HammerFrame::leading: the open candidates as they stand, for display.
  // Mirrors Accept's checks without changing any state.
  void ShowLeading(HammerFrame* out) {
    for (const Candidate& c : queue) {
      if (c.dropped) continue;
      const BlockTrack& track = tracks.at(c.key.actor);
      const bool place = IsPlace(c.key.primitive);
      ModelKey shown_key = c.key;
      if (place) {
        if (c.rest_frames < options.place_min_rest_frames) continue;
        if (track.place_lock >= 0 &&
            (c.rest_position_m - track.place_lock_position_m).norm() < options.place_min_travel_m) {
          continue;
        }
        const PlaceAlternative* best = nullptr;
        for (const auto& [key, alt] : c.alternatives) {
          if (!best || PreferReference(alt.key, alt.spot_distance_m, best->key, best->spot_distance_m)) best = &alt;
        }
        if (best) shown_key = best->key;
      } else {
        if (c.max_along_m < options.min_move_m) continue;
        if (SettlesBack(c)) continue;
        if (MoveResumed(c)) continue;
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

  // The runner-up reading of an action: the best other model among those
  // compared with its model at its peak, and how far ahead the action's
  // model was (its reported confidence minus the runner-up's; negative
  // when a place tie-break, Fig. 5(d), chose a reference whose model read
  // lower). With no other reading the margin is the whole confidence.
  static void SetRunnerUp(const std::map<std::string, double>& readings, RecognizedAction* a) {
    const std::string name = a->ToString();
    const auto own = readings.find(name);
    const double own_value = own == readings.end() ? 0.0 : own->second;
    a->runner_up.clear();
    double best = 0;
    for (const auto& [other, value] : readings) {
      if (other == name || value <= 0) continue;
      if (a->runner_up.empty() || value > best) {
        a->runner_up = other;
        best = value;
      }
    }
    a->margin = own_value - best;
  }

  int ActionIndex(int serial) const {
    auto it = std::lower_bound(action_serials.begin(), action_serials.end(), serial);
    return static_cast<int>(it - action_serials.begin());
  }

  // The end of the actor's episode `episode`, +inf while it is open.
  double EpisodeEnd(int actor, int episode) const {
    const BlockTrack& track = tracks.at(actor);
    if (episode < 1 || episode > static_cast<int>(track.episodes.size())) return kOpen;
    return track.episodes[episode - 1].end_t_s;
  }
  int EpisodeStart(int actor, int episode) const {
    const BlockTrack& track = tracks.at(actor);
    if (episode < 1 || episode > static_cast<int>(track.episodes.size())) return 0;
    return track.episodes[episode - 1].start_frame;
  }

  // When the relevance of a place's reference is settled: the end of the
  // next manipulation of another block starting after the set-down; +inf
  // until then. Only a manipulation of the task counts: one that travelled,
  // not a shake, not an impulse, of a block relevant in it. A knock of a
  // block nobody handled (devset task1-fast-r1-distract) would otherwise
  // settle the place before its reference, grasped next, became relevant.
  double PlaceDeadline(const Entry& e) const {
    double deadline = kOpen;
    for (const auto& [id, track] : tracks) {
      if (id == e.actor) continue;
      for (const Episode& ep : track.episodes) {
        if (ep.start_frame > e.set_down_frame && ep.departed && !ep.shaken && !ep.impulse &&
            track.RelevantBetween(ep.start_frame, ep.end_t_s + options.relevance_grace_s)) {
          deadline = std::min(deadline, ep.end_t_s);
        }
      }
    }
    return deadline;
  }

  bool Relevant(int id, int from_frame) const {
    auto it = tracks.find(id);
    return it != tracks.end() && it->second.RelevantSince(from_frame);
  }

  // The preferred alternative among those whose reference has been
  // relevant since `from_frame` (or among all, with `any`); nullptr when
  // none qualifies.
  const PlaceAlternative* BestAlternative(const Entry& e, int from_frame, bool any) const {
    const PlaceAlternative* best = nullptr;
    for (const auto& [key, alt] : e.alternatives) {
      if (!any && !Relevant(key.reference, from_frame)) continue;
      if (!best || PreferReference(alt.key, alt.spot_distance_m, best->key, best->spot_distance_m)) {
        best = &alt;
      }
    }
    return best;
  }

  // RecognizedAction::place_choice: which rule of PreferReference put
  // `best` before the next relevant alternative of the set-down.
  void SetPlaceChoice(const Entry& e, int from_frame, const PlaceAlternative& best, RecognizedAction* a) const {
    const PlaceAlternative* next = nullptr;
    bool other_tied = false;
    for (const auto& [key, alt] : e.alternatives) {
      if (key == best.key) continue;
      other_tied = true;
      if (!Relevant(key.reference, from_frame)) continue;
      if (!next || PreferReference(alt.key, alt.spot_distance_m, next->key, next->spot_distance_m)) next = &alt;
    }
    a->place_gap_m = 0;
    if (!next) {
      a->place_choice = other_tied ? "relevance" : "";
      return;
    }
    a->place_gap_m = next->spot_distance_m - best.spot_distance_m;
    PreferReference(best.key, best.spot_distance_m, next->key, next->spot_distance_m, &a->place_choice);
  }

  // Records or drops the pending entries whose relevance is settled
  // (all of them with `force`, at the end of the stream).
  void Resolve(bool force, HammerFrame* out) {
    for (auto& [serial, e] : entries) {
      if (e.recorded || e.dropped) continue;
      const int start = EpisodeStart(e.actor, e.episode);
      // The actor must have been relevant in the action's own episode (up
      // to relevance_grace_s after it ended): a bump slid it, then the
      // teacher grasped it later, is not a move of the bump.
      const bool actor_relevant =
          tracks.at(e.actor).RelevantBetween(start, EpisodeEnd(e.actor, e.episode) + options.relevance_grace_s);
      const bool actor_expired = force || t_s - EpisodeEnd(e.actor, e.episode) >= options.relevance_grace_s;
      if (!actor_relevant) {
        if (actor_expired) e.dropped = true;
        continue;
      }
      if (e.place) {
        bool all_relevant = true;
        for (const auto& [key, alt] : e.alternatives) all_relevant &= Relevant(key.reference, start);
        const bool expired = force || t_s - PlaceDeadline(e) >= options.relevance_grace_s;
        if (!all_relevant && !expired) continue;
        const PlaceAlternative* best = BestAlternative(e, start, false);
        if (!best) {
          e.dropped = true;
          continue;
        }
        e.action.args = best->key.Args();
        e.action.name = PrimitiveName(best->key.primitive);
        e.action.peak_confidence = best->peak;
        SetRunnerUp(e.peak_readings, &e.action);
        SetPlaceChoice(e, start, *best, &e.action);
      }
      e.recorded = true;
      const int index = ActionIndex(serial);
      actions.insert(actions.begin() + index, e.action);
      action_serials.insert(action_serials.begin() + index, serial);
      if (out) out->recorded.push_back(e.action);
    }
    // Settled entries are kept for the hesitation and set-down rules until
    // their block has moved on; drop the ones no rule can reach any more.
    for (auto it = entries.begin(); it != entries.end();) {
      const Entry& e = it->second;
      const BlockTrack& track = tracks.at(e.actor);
      const bool reachable =
          track.last_entry == e.serial || track.place_lock == e.serial || track.episode == e.episode;
      if ((e.recorded || e.dropped) && !reachable) {
        it = entries.erase(it);
      } else {
        ++it;
      }
    }
    if (!out) return;
    for (const auto& [serial, e] : entries) {
      if (e.recorded || e.dropped) continue;
      RecognizedAction shown = e.action;
      if (e.place) {
        const int start = EpisodeStart(e.actor, e.episode);
        const PlaceAlternative* best = BestAlternative(e, start, false);
        if (!best) best = BestAlternative(e, start, true);
        shown.name = PrimitiveName(best->key.primitive);
        shown.args = best->key.Args();
        SetRunnerUp(e.peak_readings, &shown);
      }
      out->pending.push_back(shown);
    }
  }
};

Hammer::Hammer(const HammerOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "Hammer");
  impl_ = std::make_unique<Impl>(options_);
}

Hammer::~Hammer() = default;

const std::vector<RecognizedAction>& Hammer::actions() const { return impl_->actions; }

const std::vector<ImpulseEvent>& Hammer::impulses() const { return impl_->impulses; }

HammerFrame Hammer::Update(const WorldState& world, const RelevanceFrame& relevance,
                           const std::set<int>& relevant_ahead) {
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

  s.UpdateRelevance();
  s.UpdateBlocks(world, relevance, &out);

  // A manipulated block's models are made and updated once it has been
  // relevant in this manipulation episode, or is known to become relevant
  // (gate_models); the episode rule of Resolve then settles each action
  // (docs/recognition.md, "Relevance over an episode").
  for (auto& [id, track] : s.tracks) {
    if (!track.manipulated) continue;
    out.manipulated.push_back(id);
    if (options_.gate_models && !track.RelevantSince(s.EpisodeStart(id, track.episode)) &&
        relevant_ahead.count(id) == 0) {
      out.gated.push_back(id);
      continue;
    }
    double ratio = 0;
    const ModelState* leader = s.UpdateActor(id, track, &out, &ratio);
    if (leader && s.Reported(*leader) > out.leader_confidence) {
      out.leader = leader->key.ToString();
      out.leader_confidence = s.Reported(*leader);
      out.leader_conf_ratio = ratio;
    }
  }

  s.Commit(false, &out);
  s.Resolve(false, &out);
  for (const auto& [key, model] : s.models) out.confidence[key.ToString()] = s.Reported(model);
  s.ShowLeading(&out);
  return out;
}

std::vector<RecognizedAction> Hammer::Finish() {
  Impl& s = *impl_;
  for (auto& [id, track] : s.tracks) s.FinishCandidate(track);
  HammerFrame out;
  s.Commit(true, &out);
  s.Resolve(true, &out);
  return out.recorded;
}

}  // namespace heed
