#include "engine/hammer/questions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace heed {

bool QuestionOptions::Check(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(move_margin_fraction >= 0 && move_margin_fraction <= 1)) {
    return fail("QuestionOptions.move_margin_fraction must be in [0, 1]");
  }
  if (!(place_margin_fraction >= 0 && place_margin_fraction <= 1)) {
    return fail("QuestionOptions.place_margin_fraction must be in [0, 1]");
  }
  if (!(place_doubt_gap_m >= 0)) return fail("QuestionOptions.place_doubt_gap_m must be >= 0 m");
  if (!(relevance_threshold >= 0)) return fail("QuestionOptions.relevance_threshold must be >= 0");
  if (!(relevance_band >= 1)) return fail("QuestionOptions.relevance_band must be >= 1");
  if (!(bump_doubt_s >= 0)) return fail("QuestionOptions.bump_doubt_s must be >= 0 s");
  if (!(one_camera_lift_m > 0)) return fail("QuestionOptions.one_camera_lift_m must be > 0 m");
  if (!(two_camera_confirm_s >= 0)) return fail("QuestionOptions.two_camera_confirm_s must be >= 0 s");
  if (!(depth_jump_m > 0)) return fail("QuestionOptions.depth_jump_m must be > 0 m");
  if (!(lift_path_margin_m >= 0)) return fail("QuestionOptions.lift_path_margin_m must be >= 0 m");
  if (!(late_relevance_s >= 0)) return fail("QuestionOptions.late_relevance_s must be >= 0 s");
  if (!(epsilon_band >= 0 && epsilon >= 0))
    return fail("QuestionOptions.epsilon_band and epsilon must be >= 0");
  if (!(reversal_gap_s >= 0)) return fail("QuestionOptions.reversal_gap_s must be >= 0 s");
  if (!(knock_reach_m >= 0)) return fail("QuestionOptions.knock_reach_m must be >= 0 m");
  if (!(turn_back_gap_s >= 0)) return fail("QuestionOptions.turn_back_gap_s must be >= 0 s");
  if (!(missing_place_m >= 0 && place_gap_m >= 0)) {
    return fail("QuestionOptions.missing_place_m and place_gap_m must be >= 0 m");
  }
  return true;
}

void QuestionEvidence::Add(const WorldState& world, const RelevanceFrame& relevance) {
  if (first_frame_ < 0) {
    first_frame_ = world.frame;
    first_t_s_ = world.t_s;
  }
  last_frame_ = world.frame;
  last_t_s_ = world.t_s;
  const std::set<int> relevant(relevance.relevant.begin(), relevance.relevant.end());
  for (const TrackedBlock& b : world.blocks) {
    Sighting s;
    s.frame = world.frame;
    s.seen_by = b.seen_by;
    s.stale = b.stale;
    s.interpolated = b.interpolated;
    s.relevant = relevant.count(b.id) > 0;
    s.position = b.position_in_world;
    if (b.seen_by == 1) s.line = b.single_camera_line;
    sightings_[b.id].push_back(s);
    size_m_[b.id] = b.size_m;
  }
}

const std::vector<QuestionEvidence::Sighting>& QuestionEvidence::Of(int block) const {
  static const std::vector<Sighting> kNone;
  const auto it = sightings_.find(block);
  return it == sightings_.end() ? kNone : it->second;
}

double QuestionEvidence::SizeOf(int block) const {
  const auto it = size_m_.find(block);
  return it == size_m_.end() ? 0.0 : it->second;
}

double QuestionEvidence::fps() const {
  if (last_frame_ > first_frame_ && last_t_s_ > first_t_s_)
    return (last_frame_ - first_frame_) / (last_t_s_ - first_t_s_);
  return 30.0;
}

std::vector<int> QuestionEvidence::blocks() const {
  std::vector<int> out;
  for (const auto& [id, list] : sightings_) out.push_back(id);
  return out;
}

namespace {

bool IsPlaceName(const std::string& name) { return name.rfind("place", 0) == 0; }

// The block a reading names first ("placeLeftOf(1,3)" -> 1), or -1.
int ActorOf(const std::string& reading) {
  const size_t open = reading.find('(');
  if (open == std::string::npos) return -1;
  try {
    return std::stoi(reading.substr(open + 1));
  } catch (...) {
    return -1;
  }
}

std::string Format(const char* format, double a, double b = 0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

using Sighting = QuestionEvidence::Sighting;

// The block's sightings from frame b to frame e (inclusive).
std::vector<const Sighting*> Span(const QuestionEvidence& evidence, int block, int b, int e) {
  std::vector<const Sighting*> out;
  for (const Sighting& s : evidence.Of(block)) {
    if (s.frame >= b && s.frame <= e) out.push_back(&s);
  }
  return out;
}

bool Fresh(const Sighting& s) { return !s.stale && !s.interpolated && s.seen_by > 0; }

bool IsHorizontal(const std::string& name) { return name == "moveLeft" || name == "moveRight"; }

// The index of the next action of the same actor after i, or -1.
int NextOfActor(const std::vector<RecognizedAction>& actions, int i) {
  for (int j = i + 1; j < static_cast<int>(actions.size()); ++j) {
    if (!actions[j].args.empty() && actions[j].args.front() == actions[i].args.front()) return j;
  }
  return -1;
}

Question StepQuestion(const std::string& kind, int step, const RecognizedAction& a,
                      std::vector<std::string> readings, std::string why) {
  Question q;
  q.kind = kind;
  q.step = step;
  q.block = a.args.empty() ? -1 : a.args.front();
  q.begin_frame = a.begin_frame;
  q.end_frame = a.end_frame;
  q.readings = std::move(readings);
  q.why = std::move(why);
  return q;
}

// Horizontal distance from p to the segment a-b.
double DistanceToPath(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d ab = (b - a).head<2>();
  const Eigen::Vector2d ap = (p - a).head<2>();
  const double length2 = ab.squaredNorm();
  const double f = length2 > 0 ? std::clamp(ap.dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (ap - f * ab).norm();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Whether the one-camera sightings of `block` above the table during
// frames [b, e] show a lift rather than a slide (QuestionOptions::
// lift_path_margin_m): the path runs from its last two-camera sighting at
// rest on the table before b to its first after e; the positions lie nearer
// it than the points where the camera's lines meet the table. False when
// that cannot be told (no such sightings, no lines). `path_m` and `table_m`
// get the two medians.
bool OneCameraLiftOnItsPath(const QuestionEvidence& evidence, int block, int b, int e, double lift_m,
                            double margin_m, double* path_m, double* table_m) {
  const std::vector<Sighting>& all = evidence.Of(block);
  const double table_z = 0.5 * evidence.SizeOf(block);
  auto on_table_by_two = [&](const Sighting& s) {
    return Fresh(s) && s.seen_by >= 2 && s.position.z() < table_z + 0.015;
  };
  const Sighting* start = nullptr;
  const Sighting* end = nullptr;
  for (const Sighting& s : all) {
    if (s.frame <= b && on_table_by_two(s)) start = &s;
    if (s.frame >= e && on_table_by_two(s)) {
      end = &s;
      break;
    }
  }
  if (!start || !end) return false;
  std::vector<double> off_path, off_table;
  for (const Sighting& s : all) {
    if (s.frame <= start->frame || s.frame >= end->frame) continue;
    if (!Fresh(s) || s.seen_by != 1 || s.position.z() <= table_z + lift_m) continue;
    if (s.line.z() > -0.2 && s.line.z() < 0.2) continue;  // too flat to meet the table near it
    const Eigen::Vector3d on_table = s.position + (table_z - s.position.z()) / s.line.z() * s.line;
    off_path.push_back(DistanceToPath(s.position, start->position, end->position));
    off_table.push_back(DistanceToPath(on_table, start->position, end->position));
  }
  if (off_path.empty()) return false;
  *path_m = Median(off_path);
  *table_m = Median(off_table);
  return *path_m + margin_m <= *table_m;
}

// Perception: a lift or lowering that only one camera saw. A single
// camera's depth comes from the tags' apparent size and is off by 2-5 cm
// while the hand covers part of them, along that camera's line of sight,
// which rises away from the table: a block slid along the table under the
// hand reads as lifted and set down again. When no two-camera sighting of
// the block from the move to `confirm_frames` after it shows it above the
// table, the vertical move rests on that depth alone. A jump of a
// one-camera position by more than depth_jump_m from one frame to the next
// during the move is a tag pose flip, not motion.
bool PerceptionDoubt(const RecognizedAction& a, const QuestionEvidence& evidence,
                     const QuestionOptions& options, int confirm_frames, std::string* why) {
  if (a.name != "moveUp" && a.name != "moveDown") return false;
  const int block = a.args.front();
  const std::vector<const Sighting*> span = Span(evidence, block, a.begin_frame, a.end_frame);
  if (span.empty()) return false;
  const double table_z = 0.5 * evidence.SizeOf(block);
  bool one_camera_up = false;
  for (const Sighting* s : span) {
    if (Fresh(*s) && s->seen_by == 1 && s->position.z() > table_z + options.one_camera_lift_m)
      one_camera_up = true;
  }
  bool two_cameras_up = false;
  for (const Sighting* s :
       Span(evidence, block, a.begin_frame - confirm_frames, a.end_frame + confirm_frames)) {
    if (Fresh(*s) && s->seen_by >= 2 && s->position.z() > table_z + options.one_camera_lift_m)
      two_cameras_up = true;
  }
  double path_m = -1, table_m = -1;  // set when the lines could be read
  if (one_camera_up && !two_cameras_up &&
      OneCameraLiftOnItsPath(evidence, block, a.begin_frame, a.end_frame, options.one_camera_lift_m,
                             options.lift_path_margin_m, &path_m, &table_m)) {
    // Its camera saw it over the path, not on the table: lifted.
    one_camera_up = false;
  }
  if (one_camera_up && !two_cameras_up) {
    *why = Format(
        "block %.0f was seen above the table by one camera only (its depth is unsure by centimetres), "
        "never by both within %.0f s: it may have slid along the table",
        block, confirm_frames / evidence.fps());
    if (path_m >= 0) {
      *why +=
          Format(" (its camera's line meets the table %.1f cm from its path, its position is %.1f cm off it)",
                 100 * table_m, 100 * path_m);
    }
    return true;
  }
  for (size_t i = 1; i < span.size(); ++i) {
    const Sighting& p = *span[i - 1];
    const Sighting& c = *span[i];
    if (!Fresh(p) || !Fresh(c) || c.frame != p.frame + 1 || (p.seen_by != 1 && c.seen_by != 1)) continue;
    const double jump = (c.position - p.position).norm();
    if (jump > options.depth_jump_m) {
      *why = Format(
          "block %.0f's one-camera position jumped %.1f cm in one frame during the move (a tag pose "
          "flip?)",
          block, 100 * jump);
      return true;
    }
  }
  return false;
}

// Where the block rests after frame `after`: its last fresh sighting within
// `window` frames, on the table (centre within 1.5 cm of half its size).
bool RestsOnTableAfter(const QuestionEvidence& evidence, int block, int after, int window,
                       Eigen::Vector3d* at) {
  const std::vector<const Sighting*> span = Span(evidence, block, after, after + window);
  for (auto it = span.rbegin(); it != span.rend(); ++it) {
    if (!Fresh(**it)) continue;
    if ((*it)->position.z() > 0.5 * evidence.SizeOf(block) + 0.015) return false;
    *at = (*it)->position;
    return true;
  }
  return false;
}

// Block c's last fresh position at or before frame f (or its first after).
bool PositionAt(const QuestionEvidence& evidence, int block, int f, Eigen::Vector3d* at) {
  bool found = false;
  for (const Sighting& s : evidence.Of(block)) {
    if (!Fresh(s)) continue;
    if (s.frame > f && found) break;
    *at = s.position;
    found = true;
    if (s.frame > f) break;
  }
  return found;
}

// Whether the block that actions[step] moves went farther along the table
// over its manipulation (that step and the block's actions straight after
// it) than a knock moves a block: from its last fresh sighting 1 s before
// the step to where it was seen 1.5 s after the last of them.
bool MovedFartherThanAKnock(const QuestionEvidence& evidence, const std::vector<RecognizedAction>& actions,
                            int step, double reach_m) {
  const RecognizedAction& a = actions[step];
  if (a.args.empty()) return false;
  int last = step;
  for (int next = NextOfActor(actions, last); next == last + 1; next = NextOfActor(actions, last))
    last = next;
  const int before = a.begin_frame - static_cast<int>(std::lround(evidence.fps()));
  const int after = actions[last].end_frame + static_cast<int>(std::lround(1.5 * evidence.fps()));
  Eigen::Vector3d from, to;
  if (!PositionAt(evidence, a.args.front(), before, &from) ||
      !PositionAt(evidence, a.args.front(), after, &to))
    return false;
  return (to - from).head<2>().norm() > reach_m;
}

void AskFromEvidence(const std::vector<RecognizedAction>& actions, const std::set<int>& registered,
                     const QuestionOptions& options, const QuestionEvidence& evidence,
                     std::vector<Question>* questions) {
  std::set<int> asked;
  for (const Question& q : *questions) {
    if (q.step >= 0) asked.insert(q.step);
  }
  auto ask = [&](const Question& q) {
    if (q.step >= 0 && !asked.insert(q.step).second) return;
    questions->push_back(q);
  };
  const int late_frames = static_cast<int>(std::lround(options.late_relevance_s * evidence.fps()));
  const int reversal_frames = static_cast<int>(std::lround(options.reversal_gap_s * evidence.fps()));
  const int rest_window = static_cast<int>(std::lround(1.5 * evidence.fps()));
  const int confirm_frames = static_cast<int>(std::lround(options.two_camera_confirm_s * evidence.fps()));
  for (int i = 0; i < static_cast<int>(actions.size()); ++i) {
    const RecognizedAction& a = actions[i];
    if (a.args.empty()) continue;
    const int actor = a.args.front();
    const std::string name = a.ToString();
    const bool place = IsPlaceName(a.name);
    // Perception.
    std::string why;
    if (!a.implied && !place && PerceptionDoubt(a, evidence, options, confirm_frames, &why)) {
      ask(StepQuestion("perception", i, a, {name, "none"}, why));
    }
    // Relevance credited late: the actor was first relevant long after the
    // action ended (the lagged recogniser's look-ahead kept it).
    if (!registered.count(actor)) {
      int first = -1;
      for (const Sighting& s : evidence.Of(actor)) {
        if (s.frame >= a.begin_frame && s.relevant) {
          first = s.frame;
          break;
        }
      }
      if (first > a.end_frame + late_frames) {
        ask(StepQuestion("relevance", i, a, {"relevant", "not relevant"},
                         Format("block %.0f became relevant only %.1f s after the action ended", actor,
                                (first - a.end_frame) / evidence.fps())));
      }
    }
    // HAMMER: a model that barely rose above epsilon (eq. 2).
    if (!a.implied && !place && a.peak_confidence < options.epsilon_band * options.epsilon) {
      ask(StepQuestion("action", i, a, {name, "none"},
                       Format("its model's confidence peaked at %.0f, near epsilon (%.0f)", a.peak_confidence,
                              options.epsilon)));
    }
    const int next = NextOfActor(actions, i);
    // HAMMER: a lift straight after the same block's lowering.
    if (a.name == "moveDown" && next >= 0 && actions[next].name == "moveUp" &&
        actions[next].begin_frame - a.end_frame < reversal_frames) {
      ask(StepQuestion(
          "reversal", next, actions[next], {actions[next].ToString(), "none"},
          Format("a lift %.1f s after the lowering of the same block, with no place between: the hand "
                 "letting go may have lifted it",
                 std::max(0, actions[next].begin_frame - a.end_frame) / evidence.fps())));
    }
    // Sequence: a lift with no carry or lowering after it (or another
    // block's action before the block's next one: one hand).
    if (a.name == "moveUp") {
      const bool hangs =
          next < 0 || next > i + 1 || !(IsHorizontal(actions[next].name) || actions[next].name == "moveDown");
      if (hangs) {
        ask(StepQuestion("sequence", i, a, {name, "none"},
                         next < 0 ? "a lift with no carry or lowering after it"
                                  : "a lift not followed by a carry or a lowering of the same block"));
      }
    }
    // Sequence: a lowering with no lift since the block last came down.
    if (a.name == "moveDown") {
      bool lifted = false;
      for (int j = i - 1; j >= 0; --j) {
        if (actions[j].args.empty() || actions[j].args.front() != actor) continue;
        if (actions[j].name == "moveUp") {
          lifted = true;
          break;
        }
        if (actions[j].name == "moveDown" || IsPlaceName(actions[j].name)) break;
      }
      if (!lifted) {
        ask(StepQuestion("sequence", i, a, {name, "moveUp(" + std::to_string(actor) + ") before it"},
                         "a lowering with no lift of the block before it"));
      }
    }
    // Sequence: the block came to rest beside another with no place, after
    // a lowering or a slide (a horizontal move with no lowering after it).
    const bool sets_down =
        a.name == "moveDown" || (IsHorizontal(a.name) && (next < 0 || actions[next].name != "moveDown"));
    if (sets_down && (next < 0 || !IsPlaceName(actions[next].name))) {
      Eigen::Vector3d rest;
      if (RestsOnTableAfter(evidence, actor, a.end_frame, rest_window, &rest)) {
        for (int other : evidence.blocks()) {
          if (other == actor) continue;
          Eigen::Vector3d c;
          if (!PositionAt(evidence, other, a.end_frame + rest_window, &c)) continue;
          const double offset =
              0.5 * evidence.SizeOf(actor) + 0.5 * evidence.SizeOf(other) + options.place_gap_m;
          for (int side : {-1, 1}) {
            const Eigen::Vector2d spot(c.x() + side * offset, c.y());
            const double d = (rest.head<2>() - spot).norm();
            if (d >= options.missing_place_m) continue;
            const std::string reading = std::string(side > 0 ? "placeRightOf(" : "placeLeftOf(") +
                                        std::to_string(actor) + "," + std::to_string(other) + ")";
            Question q = StepQuestion(
                "sequence", i, a, {"no place", reading},
                Format("block %.0f came to rest %.1f cm from the spot beside block ", actor, 100 * d) +
                    std::to_string(other) + " with no place recorded");
            q.step = -1;  // about what follows the step, not the step
            q.block = actor;
            questions->push_back(q);
          }
        }
      }
    }
  }
}

}  // namespace

std::vector<Question> AskQuestions(const std::vector<RecognizedAction>& actions,
                                   const std::vector<ImpulseEvent>& impulses,
                                   const std::map<int, double>& peak_trv, const std::vector<int>& registered,
                                   const QuestionOptions& options, const QuestionEvidence* evidence) {
  std::vector<Question> questions;
  const std::set<int> registered_set(registered.begin(), registered.end());
  // Per block, the first step naming it (for relevance questions).
  std::map<int, int> first_step;
  for (int i = 0; i < static_cast<int>(actions.size()); ++i) {
    const RecognizedAction& a = actions[i];
    for (size_t k = 0; k < a.args.size(); ++k) {
      // A reference the set-down credited (PlaceRule::kSetDown) was named
      // for where the block came to rest, not for its TRV: a block nobody
      // moves has none, so asking about it would ask on every such place.
      if (k > 0 && a.place_choice == PlaceRule::kSetDown) continue;
      first_step.emplace(a.args[k], i);
    }
    if (a.implied || a.peak_confidence <= 0) continue;
    const std::string name = a.ToString();
    const bool place = IsPlaceName(a.name);
    // The margin is of the reported confidence at the model's peak (eq. 2),
    // against the best other model of the same block (eq. 3's comparison).
    const double own = std::max(a.peak_confidence, 1e-9);
    if (place) {
      // Fig. 5(d): another place of the same block read about as high.
      if (a.runner_up.empty() || !IsPlaceName(a.runner_up) || ActorOf(a.runner_up) != a.args.front())
        continue;
      if (a.margin >= options.place_margin_fraction * own) continue;
      if (a.place_choice == PlaceRule::kRegistered || a.place_choice == PlaceRule::kRelevance ||
          a.place_choice == PlaceRule::kSetDown)
        continue;
      if (a.place_choice == PlaceRule::kCloser && std::abs(a.place_gap_m) >= options.place_doubt_gap_m)
        continue;
      Question q;
      q.kind = "place";
      q.step = i;
      q.begin_frame = a.begin_frame;
      q.end_frame = a.end_frame;
      q.readings = {name, a.runner_up};
      q.why = a.margin < 0
                  ? Format("the tie-break chose it over a reading %.0f higher (Fig. 5(d))", -a.margin)
                  : Format("its place model led the other by %.0f of %.0f only", a.margin, own);
      if (a.place_choice == PlaceRule::kCloser) {
        q.why += Format("; its spot is only %.1f cm nearer", 100 * std::abs(a.place_gap_m));
      } else if (a.place_choice != PlaceRule::kNone) {
        q.why += "; nothing but the " +
                 std::string(a.place_choice == PlaceRule::kTrv ? "references' TRV" : "block ids") +
                 " told them apart";
      }
      questions.push_back(q);
    } else if (!a.runner_up.empty() && a.margin < options.move_margin_fraction * own) {
      Question q;
      q.kind = "action";
      q.step = i;
      q.begin_frame = a.begin_frame;
      q.end_frame = a.end_frame;
      q.readings = {name, a.runner_up, "none"};
      q.why = Format("its model barely led: %.0f ahead at confidence %.0f", a.margin, own);
      questions.push_back(q);
    }
  }
  for (const auto& [block, step] : first_step) {
    if (registered_set.count(block)) continue;
    // A block its own step carried farther than a knock moves one was moved
    // on purpose: a TRV near the threshold is then the short credit a brief
    // deliberate motion gets (a slide, a quick carry), not a doubt.
    if (evidence != nullptr && actions[step].args.front() == block &&
        MovedFartherThanAKnock(*evidence, actions, step, options.knock_reach_m))
      continue;
    const auto peak = peak_trv.find(block);
    const double value = peak == peak_trv.end() ? 0.0 : peak->second;
    if (value >= options.relevance_band * options.relevance_threshold) continue;
    Question q;
    q.kind = "relevance";
    q.block = block;
    q.step = step;
    q.begin_frame = actions[step].begin_frame;
    q.end_frame = actions[step].end_frame;
    q.readings = {"relevant", "not relevant"};
    q.why =
        Format("its TRV (eq. 1) peaked at %.0f, near the threshold %.0f", value, options.relevance_threshold);
    questions.push_back(q);
  }
  if (options.ask_reversals) {
    std::set<int> asked;
    for (const Question& q : questions) asked.insert(q.step);
    // Per block, its previous action (index).
    std::map<int, int> previous;
    for (int i = 0; i < static_cast<int>(actions.size()); ++i) {
      const RecognizedAction& b = actions[i];
      if (b.args.empty()) continue;
      const auto it = previous.find(b.args.front());
      const int before = it == previous.end() ? -1 : it->second;
      previous[b.args.front()] = i;
      if (before < 0) continue;
      const RecognizedAction& a = actions[before];
      const bool turned_back =
          (a.name == "moveLeft" && b.name == "moveRight") || (a.name == "moveRight" && b.name == "moveLeft");
      if (!turned_back) continue;
      const double fps = evidence != nullptr ? evidence->fps() : 30.0;
      if (b.begin_frame - a.end_frame > options.turn_back_gap_s * fps) continue;  // let go between
      const int weaker = a.peak_confidence <= b.peak_confidence ? before : i;
      const int stronger = weaker == i ? before : i;
      if (asked.count(weaker)) continue;
      Question q;
      q.kind = "reversal";
      q.step = weaker;
      q.block = b.args.front();
      q.begin_frame = actions[weaker].begin_frame;
      q.end_frame = actions[weaker].end_frame;
      q.readings = {actions[weaker].ToString(), "none"};
      q.why =
          a.ToString() + " then " + b.ToString() +
          Format(
              " with no lowering between: a carry does not turn back; the weaker (confidence %.0f against "
              "%.0f) may be the hand's wobble",
              actions[weaker].peak_confidence, actions[stronger].peak_confidence);
      questions.push_back(q);
      asked.insert(weaker);
    }
  }
  if (options.ask_impulses) {
    for (const ImpulseEvent& e : impulses) {
      if (!e.had_actions || e.duration_s < options.bump_doubt_s) continue;
      Question q;
      q.kind = "bump";
      q.block = e.block;
      q.begin_frame = e.begin_frame;
      q.end_frame = e.end_frame;
      q.readings = {"bump"};
      q.readings.insert(q.readings.end(), e.dropped.begin(), e.dropped.end());
      q.why = Format("it slid %.0f cm along the table in %.1f s without being lifted: read as a bump",
                     100 * e.displacement_m, e.duration_s);
      questions.push_back(q);
    }
  }
  if (evidence != nullptr) AskFromEvidence(actions, registered_set, options, *evidence, &questions);
  std::stable_sort(questions.begin(), questions.end(),
                   [](const Question& a, const Question& b) { return a.begin_frame < b.begin_frame; });
  return questions;
}

nlohmann::json QuestionToJson(const Question& q) {
  nlohmann::json j;
  j["kind"] = q.kind;
  j["frames"] = {q.begin_frame, q.end_frame};
  if (q.step >= 0) j["step"] = q.step;
  if (q.block >= 0) j["block"] = q.block;
  j["readings"] = q.readings;
  j["why"] = q.why;
  return j;
}

bool QuestionFromJson(const nlohmann::json& j, Question* q, std::string* error) {
  auto fail = [error](const std::string& what) {
    if (error) *error = "question: " + what;
    return false;
  };
  if (!j.is_object()) return fail("not an object");
  if (!j.contains("kind") || !j["kind"].is_string()) return fail("\"kind\" must be a string");
  if (!j.contains("frames") || !j["frames"].is_array() || j["frames"].size() != 2 ||
      !j["frames"][0].is_number_integer() || !j["frames"][1].is_number_integer()) {
    return fail("\"frames\" must be [begin, end]");
  }
  if (!j.contains("readings") || !j["readings"].is_array() || j["readings"].empty()) {
    return fail("\"readings\" must be a non-empty array");
  }
  Question out;
  out.kind = j["kind"].get<std::string>();
  out.begin_frame = j["frames"][0].get<int>();
  out.end_frame = j["frames"][1].get<int>();
  for (const auto& r : j["readings"]) {
    if (!r.is_string()) return fail("\"readings\" must hold strings");
    out.readings.push_back(r.get<std::string>());
  }
  if (j.contains("step")) {
    if (!j["step"].is_number_integer() || j["step"].get<int>() < 0)
      return fail("\"step\" must be an index >= 0");
    out.step = j["step"].get<int>();
  }
  if (j.contains("block")) {
    if (!j["block"].is_number_integer()) return fail("\"block\" must be an integer");
    out.block = j["block"].get<int>();
  }
  if (out.step < 0 && out.block < 0) return fail("needs a \"step\" or a \"block\"");
  out.why = j.value("why", std::string());
  *q = out;
  return true;
}

}  // namespace heed
