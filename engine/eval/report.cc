#include "engine/eval/report.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace heed {

std::string TaskOfScenario(const std::string& name) { return name.substr(0, name.find('-')); }

void ScoreOutcome(ScenarioOutcome* o) {
  o->errors = CompareScripts(o->expected, o->recognized);
  o->registration_errors = RegistrationErrors(o->expected_registered, o->registered);
  std::set<int> a(o->expected_registered.begin(), o->expected_registered.end());
  std::set<int> b(o->registered.begin(), o->registered.end());
  o->correct = o->failure.empty() && o->recognized == o->expected && a == b;
}

std::vector<std::string> QuestionKinds(const ScenarioOutcome& o) {
  // A described question starts with its kind: "sequence question, frames ...".
  std::set<std::string> kinds;
  for (const std::string& q : o.questions) kinds.insert(q.substr(0, q.find(' ')));
  return {kinds.begin(), kinds.end()};
}

std::map<std::string, TaskSummary> EvalReport::Summary() const {
  std::map<std::string, TaskSummary> summary;
  for (const auto& s : scenarios) {
    TaskSummary& t = summary[TaskOfScenario(s.name)];
    ++t.total;
    t.correct += s.correct ? 1 : 0;
    t.additional += s.errors.additional;
    t.confusing += s.errors.confusing;
    t.missing += s.errors.missing;
    t.registration_errors += s.registration_errors;
    t.failed_runs += s.failure.empty() ? 0 : 1;
    t.questions += static_cast<int>(s.questions.size());
    if (!s.questions.empty()) ++(s.correct ? t.asked_right : t.asked_wrong);
  }
  return summary;
}

nlohmann::json EvalReport::ToJson() const {
  nlohmann::json j;
  j["ablation"] = ablation.empty() ? nlohmann::json(nullptr) : nlohmann::json(ablation);
  j["scenarios"] = nlohmann::json::array();
  for (const auto& s : scenarios) {
    nlohmann::json e = {{"name", s.name},
                        {"file", s.file},
                        {"expected", s.expected},
                        {"recognized", s.recognized},
                        {"expected_registered", s.expected_registered},
                        {"registered", s.registered},
                        {"correct", s.correct},
                        {"errors",
                         {{"additional", s.errors.additional},
                          {"confusing", s.errors.confusing},
                          {"missing", s.errors.missing},
                          {"registration", s.registration_errors}}},
                        {"frames", s.frames},
                        {"questions", s.questions},
                        {"asked", !s.questions.empty()},
                        {"question_kinds", QuestionKinds(s)},
                        {"wall_s", s.wall_s}};
    if (!s.failure.empty()) e["failure"] = s.failure;
    if (!s.actions.is_null()) e["actions"] = s.actions;
    if (!s.perception.is_null()) e["perception"] = s.perception;
    j["scenarios"].push_back(e);
  }
  j["summary"] = nlohmann::json::object();
  for (const auto& [task, t] : Summary()) {
    j["summary"][task] = {{"correct", t.correct},         {"total", t.total},
                          {"additional", t.additional},   {"confusing", t.confusing},
                          {"missing", t.missing},         {"registration_errors", t.registration_errors},
                          {"failed_runs", t.failed_runs}, {"questions", t.questions},
                          {"asked_wrong", t.asked_wrong}, {"asked_right", t.asked_right}};
  }
  return j;
}

Status EvalReportFromJson(const nlohmann::json& j, const std::string& source, EvalReport* report) {
  EvalReport out;
  if (!j.is_object() || !j.contains("scenarios") || !j["scenarios"].is_array()) {
    return Status::Error(source + ": not a `heed eval --json` report (no \"scenarios\" array)");
  }
  if (j.contains("ablation") && !j["ablation"].is_null()) {
    if (!j["ablation"].is_string()) return Status::Error(source + ": \"ablation\" is not a string");
    out.ablation = j["ablation"].get<std::string>();
  }
  const nlohmann::json& scenarios = j["scenarios"];
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const nlohmann::json& e = scenarios[i];
    ScenarioOutcome o;
    try {
      o.name = e.at("name").get<std::string>();
      o.file = e.value("file", std::string());
      o.expected = e.at("expected").get<std::vector<std::string>>();
      o.recognized = e.at("recognized").get<std::vector<std::string>>();
      o.expected_registered = e.at("expected_registered").get<std::vector<int>>();
      o.registered = e.at("registered").get<std::vector<int>>();
      o.failure = e.value("failure", std::string());
      o.frames = e.value("frames", 0);
      o.wall_s = e.value("wall_s", 0.0);
      o.questions = e.value("questions", std::vector<std::string>());
      if (e.contains("actions")) o.actions = e["actions"];
      if (e.contains("perception")) o.perception = e["perception"];
    } catch (const nlohmann::json::exception& ex) {
      return Status::Error(source + ": scenarios[" + std::to_string(i) + "]: " + ex.what());
    }
    ScoreOutcome(&o);
    out.scenarios.push_back(std::move(o));
  }
  *report = std::move(out);
  return Status::Ok();
}

Status MergeReports(const std::vector<EvalReport>& parts, EvalReport* merged) {
  EvalReport out;
  std::set<std::string> seen;
  for (size_t p = 0; p < parts.size(); ++p) {
    if (p > 0 && parts[p].ablation != out.ablation) {
      return Status::Error("report " + std::to_string(p + 1) + " was run with ablation \"" +
                           parts[p].ablation + "\", report 1 with \"" + out.ablation +
                           "\": they do not make one table");
    }
    if (p == 0) out.ablation = parts[p].ablation;
    for (const ScenarioOutcome& s : parts[p].scenarios) {
      if (!seen.insert(s.name).second) {
        return Status::Error("scenario " + s.name + " is in more than one report (report " +
                             std::to_string(p + 1) + "); shards must not overlap");
      }
      out.scenarios.push_back(s);
    }
  }
  *merged = std::move(out);
  return Status::Ok();
}

std::string EvalReport::FormatTable() const {
  std::string out;
  char line[256];
  for (const auto& [task, t] : Summary()) {
    std::snprintf(line, sizeof(line), "%s%s: %d of %d correct\n", task.c_str(),
                  ablation.empty() ? "" : (" (ablation: " + ablation + " off)").c_str(), t.correct, t.total);
    out += line;
    std::snprintf(line, sizeof(line), "  %-22s %5d\n  %-22s %5d\n  %-22s %5d\n  %-22s %5d\n",
                  "additional actions", t.additional, "confusing actions", t.confusing, "missing actions",
                  t.missing, "registration errors", t.registration_errors);
    out += line;
    if (t.failed_runs > 0) {
      std::snprintf(line, sizeof(line), "  %-22s %5d\n", "runs that failed", t.failed_runs);
      out += line;
    }
    const int wrong = t.total - t.correct;
    std::snprintf(line, sizeof(line), "  %-22s %5d (asked on %d of %d wrong, %d of %d right)\n", "questions",
                  t.questions, t.asked_wrong, wrong, t.asked_right, t.correct);
    out += line;
  }
  for (const auto& s : scenarios) {
    if (s.correct) continue;
    out += "  wrong: " + s.name + ":";
    if (!s.failure.empty()) out += " run failed: " + s.failure;
    for (const auto& a : s.recognized) out += " " + a;
    out += "\n";
  }
  out += "per demonstration (result, questions asked, their kinds):\n";
  for (const auto& s : scenarios) {
    std::string kinds;
    for (const std::string& k : QuestionKinds(s)) kinds += (kinds.empty() ? "" : ", ") + k;
    std::snprintf(line, sizeof(line), "  %-40s %-6s %2zu %s\n", s.name.c_str(), s.correct ? "right" : "WRONG",
                  s.questions.size(), kinds.c_str());
    out += line;
  }
  for (const auto& s : scenarios) {
    for (const auto& q : s.questions)
      out += "  asks (" + s.name + (s.correct ? ", right" : ", wrong") + "): " + q + "\n";
  }
  return out;
}

}  // namespace heed
