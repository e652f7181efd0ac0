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
  return true;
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

}  // namespace

std::vector<Question> AskQuestions(const std::vector<RecognizedAction>& actions,
                                   const std::vector<ImpulseEvent>& impulses,
                                   const std::map<int, double>& peak_trv, const std::vector<int>& registered,
                                   const QuestionOptions& options) {
  std::vector<Question> questions;
  const std::set<int> registered_set(registered.begin(), registered.end());
  // Per block, the first step naming it (for relevance questions).
  std::map<int, int> first_step;
  for (int i = 0; i < static_cast<int>(actions.size()); ++i) {
    const RecognizedAction& a = actions[i];
    for (int b : a.args) first_step.emplace(b, i);
    if (a.implied || a.peak_confidence <= 0) continue;
    const std::string name = a.ToString();
    const bool place = IsPlaceName(a.name);
    // The margin is of the reported confidence at the model's peak (eq. 2),
    // against the best other model of the same block (eq. 3's comparison).
    const double own = std::max(a.peak_confidence, 1e-9);
    if (place) {
      // Fig. 5(d): another place of the same block read about as high.
      if (a.runner_up.empty() || !IsPlaceName(a.runner_up) || ActorOf(a.runner_up) != a.args.front()) continue;
      if (a.margin >= options.place_margin_fraction * own) continue;
      if (a.place_choice == PlaceRule::kRegistered || a.place_choice == PlaceRule::kRelevance) continue;
      if (a.place_choice == PlaceRule::kCloser && std::abs(a.place_gap_m) >= options.place_doubt_gap_m) continue;
      Question q;
      q.kind = "place";
      q.step = i;
      q.begin_frame = a.begin_frame;
      q.end_frame = a.end_frame;
      q.readings = {name, a.runner_up};
      q.why = a.margin < 0 ? Format("the tie-break chose it over a reading %.0f higher (Fig. 5(d))", -a.margin)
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
    q.why = Format("its TRV (eq. 1) peaked at %.0f, near the threshold %.0f", value, options.relevance_threshold);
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
      const bool turned_back = (a.name == "moveLeft" && b.name == "moveRight") ||
                               (a.name == "moveRight" && b.name == "moveLeft");
      if (!turned_back) continue;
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
      q.why = a.ToString() + " then " + b.ToString() +
              Format(" with no lowering between: a carry does not turn back; the weaker (confidence %.0f against "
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
  if (!j.contains("frames") || !j["frames"].is_array() || j["frames"].size() != 2 || !j["frames"][0].is_number_integer() ||
      !j["frames"][1].is_number_integer()) {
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
    if (!j["step"].is_number_integer() || j["step"].get<int>() < 0) return fail("\"step\" must be an index >= 0");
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
