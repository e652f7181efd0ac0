#include "engine/task/task_script.h"


#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace heed {

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

TaskScriptResult Fail(const std::string& source, const std::string& where, const std::string& why) {
  TaskScriptResult result;
  result.status = Status::Error(source + ": " + (where.empty() ? "" : where + ": ") + why);
  return result;
}

std::string TypeName(const nlohmann::json& j) { return j.type_name(); }

}  // namespace

std::string TaskScriptToJson(const ApprovedTask& task) {
  nlohmann::json j;
  j["format"] = kTaskScriptFormat;
  j["name"] = task.name;
  j["registered"] = task.registered;
  j["steps"] = nlohmann::json::array();
  for (const TaskAction& a : task.steps) j["steps"].push_back({{"action", a.name}, {"args", a.args}});
  return j.dump(2) + "\n";
}

std::string TaskScriptToText(const ApprovedTask& task) {
  std::string text = "# task: " + task.name + "\n# registered:";
  for (int id : task.registered) text += " " + std::to_string(id);
  text += "\n";
  for (const TaskAction& a : task.steps) text += a.ToString() + "\n";
  return text;
}

TaskScriptResult ParseTaskScriptJson(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return Fail(source, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return Fail(source, "(top level)", "expected an object, got " + TypeName(j));
  if (!j.contains("format")) return Fail(source, "format", std::string("missing; expected \"") + kTaskScriptFormat + "\"");
  if (!j["format"].is_string() || j["format"].get<std::string>() != kTaskScriptFormat) {
    return Fail(source, "format",
                std::string("expected \"") + kTaskScriptFormat + "\", got " + j["format"].dump());
  }
  TaskScriptResult result;
  if (!j.contains("name") || !j["name"].is_string()) {
    return Fail(source, "name", "expected a string");
  }
  result.task.name = j["name"].get<std::string>();
  if (j.contains("registered")) {
    const nlohmann::json& r = j["registered"];
    if (!r.is_array()) return Fail(source, "registered", "expected an array of block ids, got " + TypeName(r));
    std::set<int> ids;
    for (size_t i = 0; i < r.size(); ++i) {
      if (!r[i].is_number_integer() || r[i].get<long long>() < 0) {
        return Fail(source, "registered[" + std::to_string(i) + "]",
                    "expected a block id (integer >= 0), got " + r[i].dump());
      }
      ids.insert(r[i].get<int>());
    }
    result.task.registered.assign(ids.begin(), ids.end());
  }
  if (!j.contains("steps") || !j["steps"].is_array()) {
    return Fail(source, "steps", "expected an array of steps");
  }
  const nlohmann::json& steps = j["steps"];
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string at = "steps[" + std::to_string(i) + "]";
    const nlohmann::json& s = steps[i];
    if (!s.is_object()) return Fail(source, at, "expected an object, got " + TypeName(s));
    if (!s.contains("action") || !s["action"].is_string()) {
      return Fail(source, at + ".action", "expected an action name (string)");
    }
    if (!s.contains("args") || !s["args"].is_array()) {
      return Fail(source, at + ".args", "expected an array of block ids");
    }
    TaskAction action;
    action.name = s["action"].get<std::string>();
    for (size_t k = 0; k < s["args"].size(); ++k) {
      const nlohmann::json& a = s["args"][k];
      if (!a.is_number_integer() || a.get<long long>() < 0 || a.get<long long>() > 1000000000) {
        return Fail(source, at + ".args[" + std::to_string(k) + "]",
                    "expected a block id (integer >= 0), got " + a.dump());
      }
      action.args.push_back(a.get<int>());
    }
    Status valid = ValidateAction(action);
    if (!valid.ok()) {
      const bool name_problem = valid.message().rfind("unknown action", 0) == 0;
      return Fail(source, at + (name_problem ? ".action" : ".args"), valid.message());
    }
    result.task.steps.push_back(action);
  }
  return result;
}

TaskScriptResult ParseTaskScriptText(const std::string& text, const std::string& source) {
  TaskScriptResult result;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto trim = [](std::string s) {
    const size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return std::string();
    const size_t e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = "line " + std::to_string(line_no);
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::string body = trim(line.substr(1));
      if (body.rfind("task:", 0) == 0) {
        result.task.name = trim(body.substr(5));
      } else if (body.rfind("registered:", 0) == 0) {
        std::istringstream ids(body.substr(11));
        std::string token;
        std::set<int> registered;
        while (ids >> token) {
          if (token.find_first_not_of("0123456789") != std::string::npos || token.size() > 9) {
            return Fail(source, where, "registered: expected block ids, got \"" + token + "\"");
          }
          registered.insert(std::stoi(token));
        }
        result.task.registered.assign(registered.begin(), registered.end());
      }
      continue;
    }
    TaskAction action;
    Status parsed = ParseAction(line, &action);
    if (!parsed.ok()) return Fail(source, where, parsed.message());
    result.task.steps.push_back(action);
  }
  return result;
}

TaskScriptResult ReadTaskScriptFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (EndsWith(path, ".json")) return ParseTaskScriptJson(buffer.str(), path);
  return ParseTaskScriptText(buffer.str(), path);
}

Status WriteTaskScriptFile(const std::string& path, const ApprovedTask& task) {
  return WriteFileAtomically(path, EndsWith(path, ".json") ? TaskScriptToJson(task)
                                                           : TaskScriptToText(task));
}


}  // namespace heed
