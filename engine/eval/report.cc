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
                        {"wall_s", s.wall_s}};
    if (!s.failure.empty()) e["failure"] = s.failure;
    j["scenarios"].push_back(e);
  }
  j["summary"] = nlohmann::json::object();
  for (const auto& [task, t] : Summary()) {
    j["summary"][task] = {{"correct", t.correct},
                          {"total", t.total},
                          {"additional", t.additional},
                          {"confusing", t.confusing},
                          {"missing", t.missing},
                          {"registration_errors", t.registration_errors},
                          {"failed_runs", t.failed_runs}};
  }
  return j;
}

std::string EvalReport::FormatTable() const {
  std::string out;
  char line[256];
  for (const auto& [task, t] : Summary()) {
    std::snprintf(line, sizeof(line), "%s%s: %d of %d correct\n", task.c_str(),
                  ablation.empty() ? "" : (" (ablation: " + ablation + " off)").c_str(), t.correct, t.total);
    out += line;
    std::snprintf(line, sizeof(line),
                  "  %-22s %5d\n  %-22s %5d\n  %-22s %5d\n  %-22s %5d\n",
                  "additional actions", t.additional, "confusing actions", t.confusing, "missing actions",
                  t.missing, "registration errors", t.registration_errors);
    out += line;
    if (t.failed_runs > 0) {
      std::snprintf(line, sizeof(line), "  %-22s %5d\n", "runs that failed", t.failed_runs);
      out += line;
    }
  }
  for (const auto& s : scenarios) {
    if (s.correct) continue;
    out += "  wrong: " + s.name + ":";
    if (!s.failure.empty()) out += " run failed: " + s.failure;
    for (const auto& a : s.recognized) out += " " + a;
    out += "\n";
  }
  return out;
}

}  // namespace heed
