#include "engine/task/task_script.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/nesting_depth.h"

namespace heed {

namespace {

using Json = nlohmann::json;
// Written in the order docs/task-script.md gives, for people reading files.
using OrderedJson = nlohmann::ordered_json;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Well-formed UTF-8 (no overlong forms, surrogates or code points past
// U+10FFFF). The JSON form is UTF-8 by definition and nlohmann_json throws
// when it writes anything else, so the text reader refuses a name that the
// JSON writer could not save (found writing tests/fuzz/task_script_fuzzer).
bool IsUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;  // truncated sequence
    for (size_t k = 1; k <= n; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return false;
    }
    i += n + 1;
  }
  return true;
}

// Reads typed fields of one JSON value; the first failure is kept with its
// JSON path, the way engine/sim/scenario_loader.cc reports them.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  bool ok() const { return error_.empty(); }
  Status status() const { return ok() ? Status::Ok() : Status::Error(error_); }

  bool Fail(const std::string& where, const std::string& why) {
    if (ok()) error_ = source_ + ": " + (where.empty() ? "" : where + ": ") + why;
    return false;
  }
  bool Object(const Json& j, const std::string& where) {
    if (j.is_object()) return true;
    return Fail(where.empty() ? "(top level)" : where,
                std::string("expected an object, got ") + j.type_name());
  }
  // A required member; fails naming it when absent.
  const Json* Member(const Json& j, const std::string& key, const std::string& path,
                     const std::string& expected) {
    if (!j.contains(key)) {
      Fail(Join(path, key), "missing; expected " + expected);
      return nullptr;
    }
    return &j[key];
  }
  bool Number(const Json& j, const std::string& where, double* out, bool positive = false) {
    if (!j.is_number() || !std::isfinite(j.get<double>()) || (positive && j.get<double>() <= 0)) {
      return Fail(where, std::string(positive ? "expected a positive number" : "expected a number") +
                             ", got " + j.dump());
    }
    *out = j.get<double>();
    return true;
  }
  bool Int(const Json& j, const std::string& where, int* out, long long min = -1) {
    if (!j.is_number_integer() || j.get<long long>() < min || j.get<long long>() > 1000000000) {
      return Fail(where, "expected an integer >= " + std::to_string(min) + ", got " + j.dump());
    }
    *out = j.get<int>();
    return true;
  }
  bool String(const Json& j, const std::string& where, std::string* out) {
    if (!j.is_string()) return Fail(where, std::string("expected a string, got ") + j.type_name());
    *out = j.get<std::string>();
    return true;
  }
  bool Point(const Json& j, const std::string& where, double* x, double* y) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
      return Fail(where, "expected [x, y] in metres, got " + j.dump());
    }
    *x = j[0].get<double>();
    *y = j[1].get<double>();
    return true;
  }

 private:
  std::string source_;
  std::string error_;
};

const std::set<std::string>& FaceNames() {
  static const std::set<std::string> names = {"top", "front", "right", "back", "left"};
  return names;
}

OrderedJson DeskToJsonValue(const TaskDesk& desk) {
  OrderedJson j;
  j["table"] = {{"size", {desk.table_width_m, desk.table_depth_m}}, {"markers", OrderedJson::array()}};
  for (const DeskMarker& m : desk.markers) {
    j["table"]["markers"].push_back({{"tag", m.tag}, {"center", {m.x_m, m.y_m}}, {"size", m.size_m}});
  }
  j["gap"] = desk.gap_m;
  j["blocks"] = OrderedJson::array();
  for (const DeskBlock& b : desk.blocks) {
    OrderedJson jb = {{"id", b.id}, {"size", b.size_m}, {"tags", OrderedJson::object()}};
    for (const auto& [face, tag] : b.tags) jb["tags"][face] = tag;
    if (b.has_position) jb["position"] = {b.x_m, b.y_m};
    j["blocks"].push_back(jb);
  }
  return j;
}

bool ReadDesk(const Json& j, const std::string& path, Reader* r, TaskDesk* desk) {
  if (!r->Object(j, path)) return false;
  TaskDesk d;
  if (j.contains("table")) {
    const std::string tp = Join(path, "table");
    const Json& t = j["table"];
    if (!r->Object(t, tp)) return false;
    if (t.contains("size")) {
      const Json& s = t["size"];
      if (!s.is_array() || s.size() != 2 || !s[0].is_number() || !s[1].is_number() ||
          s[0].get<double>() <= 0 || s[1].get<double>() <= 0) {
        return r->Fail(Join(tp, "size"), "expected [width, depth] in metres, both positive, got " + s.dump());
      }
      d.table_width_m = s[0].get<double>();
      d.table_depth_m = s[1].get<double>();
    }
    if (t.contains("markers")) {
      const std::string mp = Join(tp, "markers");
      if (!t["markers"].is_array()) return r->Fail(mp, "expected an array of markers");
      for (size_t i = 0; i < t["markers"].size(); ++i) {
        const Json& m = t["markers"][i];
        const std::string at = Index(mp, i);
        if (!r->Object(m, at)) return false;
        DeskMarker marker;
        const Json* tag = r->Member(m, "tag", at, "a tag id");
        const Json* center = r->Member(m, "center", at, "[x, y] in metres");
        const Json* size = r->Member(m, "size", at, "a positive size in metres");
        if (!tag || !center || !size || !r->Int(*tag, Join(at, "tag"), &marker.tag, 0) ||
            !r->Point(*center, Join(at, "center"), &marker.x_m, &marker.y_m) ||
            !r->Number(*size, Join(at, "size"), &marker.size_m, true)) {
          return false;
        }
        d.markers.push_back(marker);
      }
    }
  }
  if (j.contains("gap") && !r->Number(j["gap"], Join(path, "gap"), &d.gap_m)) return false;
  if (d.gap_m < 0) return r->Fail(Join(path, "gap"), "expected a gap >= 0 m, got " + j["gap"].dump());
  const Json* blocks = r->Member(j, "blocks", path, "an array of blocks");
  if (!blocks) return false;
  if (!blocks->is_array()) return r->Fail(Join(path, "blocks"), "expected an array of blocks");
  std::set<int> ids;
  std::set<int> tags;
  for (const DeskMarker& m : d.markers) tags.insert(m.tag);
  for (size_t i = 0; i < blocks->size(); ++i) {
    const Json& b = (*blocks)[i];
    const std::string at = Index(Join(path, "blocks"), i);
    if (!r->Object(b, at)) return false;
    DeskBlock block;
    const Json* id = r->Member(b, "id", at, "a block id");
    const Json* size = r->Member(b, "size", at, "the cube edge in metres");
    if (!id || !size || !r->Int(*id, Join(at, "id"), &block.id, 0) ||
        !r->Number(*size, Join(at, "size"), &block.size_m, true)) {
      return false;
    }
    if (!ids.insert(block.id).second) {
      return r->Fail(Join(at, "id"), "block " + std::to_string(block.id) + " is named twice");
    }
    if (b.contains("tags")) {
      const Json& t = b["tags"];
      if (!r->Object(t, Join(at, "tags"))) return false;
      for (auto it = t.begin(); it != t.end(); ++it) {
        const std::string fp = Join(Join(at, "tags"), it.key());
        if (!FaceNames().count(it.key())) {
          return r->Fail(fp, "expected a face: top, front, right, back or left");
        }
        int tag = -1;
        if (!r->Int(it.value(), fp, &tag, 0)) return false;
        if (!tags.insert(tag).second)
          return r->Fail(fp, "tag " + std::to_string(tag) + " is used twice on the desk");
        block.tags[it.key()] = tag;
      }
    }
    if (b.contains("position")) {
      if (!r->Point(b["position"], Join(at, "position"), &block.x_m, &block.y_m)) return false;
      block.has_position = true;
    }
    d.blocks.push_back(block);
  }
  *desk = std::move(d);
  return true;
}

TaskScriptResult Fail(const std::string& source, const std::string& where, const std::string& why) {
  TaskScriptResult result;
  result.status = Status::Error(source + ": " + (where.empty() ? "" : where + ": ") + why);
  return result;
}

}  // namespace

const char* StepOriginName(StepOrigin origin) {
  switch (origin) {
    case StepOrigin::kConfirmed:
      return "confirmed";
    case StepOrigin::kCorrected:
      return "corrected";
    case StepOrigin::kInserted:
      return "inserted";
    case StepOrigin::kImplied:
      return "implied";
  }
  return "unknown";
}

bool ParseStepOrigin(const std::string& name, StepOrigin* origin) {
  for (StepOrigin o :
       {StepOrigin::kConfirmed, StepOrigin::kCorrected, StepOrigin::kInserted, StepOrigin::kImplied}) {
    if (name == StepOriginName(o)) {
      *origin = o;
      return true;
    }
  }
  return false;
}

bool TaskDesk::HasPositions() const {
  if (blocks.empty()) return false;
  for (const DeskBlock& b : blocks) {
    if (!b.has_position) return false;
  }
  return true;
}

const DeskBlock* TaskDesk::FindBlock(int id) const {
  for (const DeskBlock& b : blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

DeskBlock* TaskDesk::FindBlock(int id) {
  return const_cast<DeskBlock*>(static_cast<const TaskDesk*>(this)->FindBlock(id));
}

std::string TaskDeskToJson(const TaskDesk& desk) { return DeskToJsonValue(desk).dump(2) + "\n"; }

Status ParseTaskDeskJson(const std::string& text, const std::string& source, TaskDesk* desk) {
  Json j;
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    return Status::Error(source + ": not a desk: " + deep);
  }
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // exception, not parse_error: a number beyond a double ("1e400") is
    // out_of_range.406 (found by tests/fuzz/task_script_fuzzer).
    return Status::Error(source + ": not valid JSON: " + e.what());
  }
  Reader r(source);
  ReadDesk(j, "", &r, desk);
  return r.status();
}

std::string TaskScriptToJson(const ApprovedTask& task) {
  OrderedJson j;
  j["format"] = kTaskScriptFormat;
  j["name"] = task.name;
  if (!task.approved_by.empty() || !task.approved_at.empty()) {
    j["approved"] = {{"by", task.approved_by}, {"at", task.approved_at}};
  }
  if (!task.desk.empty()) j["desk"] = DeskToJsonValue(task.desk);
  j["registered"] = task.registered;
  if (!task.registrations.empty()) {
    j["registrations"] = OrderedJson::array();
    for (const TaskRegistration& reg : task.registrations) {
      j["registrations"].push_back({{"block", reg.block}, {"frame", reg.frame}});
    }
  }
  j["steps"] = OrderedJson::array();
  for (size_t i = 0; i < task.steps.size(); ++i) {
    const TaskAction& a = task.steps[i];
    OrderedJson s = {{"action", a.name}, {"args", a.args}, {"text", a.ToString()}};
    if (i < task.records.size()) {
      const StepRecord& rec = task.records[i];
      s["provenance"] = StepOriginName(rec.origin);
      s["frames"] = {{"begin", rec.begin_frame}, {"end", rec.end_frame}, {"lead", rec.lead_frame}};
      s["confidence"] = rec.confidence;
      s["conf_ratio"] = rec.conf_ratio;
      if (!rec.recognized.name.empty()) s["recognized"] = rec.recognized.ToString();
      if (rec.agreement_of > 0) s["agreement"] = {{"agree", rec.agreement}, {"of", rec.agreement_of}};
    }
    j["steps"].push_back(s);
  }
  // The paper's notation, for a person reading the file; not read back.
  j["script"] = OrderedJson::array();
  for (const TaskAction& a : task.steps) j["script"].push_back(a.ToString());
  return j.dump(2) + "\n";
}

std::string TaskScriptToText(const ApprovedTask& task) {
  std::string text = "# task: " + task.name + "\n# registered:";
  for (int id : task.registered) text += " " + std::to_string(id);
  text += "\n";
  if (!task.approved_by.empty() || !task.approved_at.empty()) {
    text += "# approved: " + task.approved_by + " " + task.approved_at + "\n";
  }
  for (const TaskAction& a : task.steps) text += a.ToString() + "\n";
  return text;
}

TaskScriptResult ParseTaskScriptJson(const std::string& text, const std::string& source) {
  Json j;
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    return Fail(source, "", "not a task script: " + deep);
  }
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error or out_of_range.406 (1e400)
    return Fail(source, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return Fail(source, "(top level)", std::string("expected an object, got ") + j.type_name());
  if (!j.contains("format"))
    return Fail(source, "format", std::string("missing; expected \"") + kTaskScriptFormat + "\"");
  if (!j["format"].is_string() || j["format"].get<std::string>() != kTaskScriptFormat) {
    return Fail(source, "format",
                std::string("expected \"") + kTaskScriptFormat + "\", got " + j["format"].dump());
  }
  TaskScriptResult result;
  Reader r(source);
  if (!j.contains("name") || !j["name"].is_string()) {
    return Fail(source, "name", "expected a string");
  }
  result.task.name = j["name"].get<std::string>();
  if (j.contains("approved")) {
    const Json& a = j["approved"];
    if (!r.Object(a, "approved")) return {r.status(), {}};
    if (a.contains("by") && !r.String(a["by"], "approved.by", &result.task.approved_by))
      return {r.status(), {}};
    if (a.contains("at") && !r.String(a["at"], "approved.at", &result.task.approved_at))
      return {r.status(), {}};
  }
  if (j.contains("desk") && !ReadDesk(j["desk"], "desk", &r, &result.task.desk)) return {r.status(), {}};
  if (j.contains("registered")) {
    const Json& reg = j["registered"];
    if (!reg.is_array())
      return Fail(source, "registered",
                  std::string("expected an array of block ids, got ") + reg.type_name());
    std::set<int> ids;
    for (size_t i = 0; i < reg.size(); ++i) {
      if (!reg[i].is_number_integer() || reg[i].get<long long>() < 0 ||
          reg[i].get<long long>() > 1000000000) {
        return Fail(source, Index("registered", i),
                    "expected a block id (integer >= 0), got " + reg[i].dump());
      }
      const int id = reg[i].get<int>();
      if (!result.task.desk.empty() && !result.task.desk.FindBlock(id)) {
        return Fail(source, Index("registered", i),
                    "block " + std::to_string(id) + " is not on the task's desk");
      }
      ids.insert(id);
    }
    result.task.registered.assign(ids.begin(), ids.end());
  }
  if (j.contains("registrations")) {
    const Json& regs = j["registrations"];
    if (!regs.is_array()) return Fail(source, "registrations", "expected an array of {block, frame}");
    for (size_t i = 0; i < regs.size(); ++i) {
      const std::string at = Index("registrations", i);
      if (!r.Object(regs[i], at)) return {r.status(), {}};
      TaskRegistration reg;
      const Json* block = r.Member(regs[i], "block", at, "a block id");
      if (!block || !r.Int(*block, Join(at, "block"), &reg.block, 0)) return {r.status(), {}};
      if (regs[i].contains("frame") && !r.Int(regs[i]["frame"], Join(at, "frame"), &reg.frame, -1)) {
        return {r.status(), {}};
      }
      if (!result.task.desk.empty() && !result.task.desk.FindBlock(reg.block)) {
        return Fail(source, Join(at, "block"),
                    "block " + std::to_string(reg.block) + " is not on the task's desk");
      }
      result.task.registrations.push_back(reg);
    }
  }
  if (!j.contains("steps") || !j["steps"].is_array()) {
    return Fail(source, "steps", "expected an array of steps");
  }
  const Json& steps = j["steps"];
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string at = Index("steps", i);
    const Json& s = steps[i];
    if (!s.is_object()) return Fail(source, at, std::string("expected an object, got ") + s.type_name());
    if (!s.contains("action") || !s["action"].is_string()) {
      return Fail(source, at + ".action", "expected an action name (string)");
    }
    if (!s.contains("args") || !s["args"].is_array()) {
      return Fail(source, at + ".args", "expected an array of block ids");
    }
    TaskAction action;
    action.name = s["action"].get<std::string>();
    for (size_t k = 0; k < s["args"].size(); ++k) {
      const Json& a = s["args"][k];
      if (!a.is_number_integer() || a.get<long long>() < 0 || a.get<long long>() > 1000000000) {
        return Fail(source, Index(at + ".args", k), "expected a block id (integer >= 0), got " + a.dump());
      }
      action.args.push_back(a.get<int>());
    }
    Status valid = ValidateAction(action);
    if (!valid.ok()) {
      const bool name_problem = valid.message().rfind("unknown action", 0) == 0;
      return Fail(source, at + (name_problem ? ".action" : ".args"), valid.message());
    }
    if (!result.task.desk.empty()) {
      for (size_t k = 0; k < action.args.size(); ++k) {
        if (!result.task.desk.FindBlock(action.args[k])) {
          return Fail(source, Index(at + ".args", k),
                      "block " + std::to_string(action.args[k]) + " is not on the task's desk");
        }
      }
    }
    StepRecord rec;
    if (s.contains("provenance")) {
      std::string name;
      if (!r.String(s["provenance"], at + ".provenance", &name)) return {r.status(), {}};
      if (!ParseStepOrigin(name, &rec.origin)) {
        return Fail(
            source, at + ".provenance",
            "expected \"confirmed\", \"corrected\", \"inserted\" or \"implied\", got \"" + name + "\"");
      }
    }
    if (s.contains("frames")) {
      const Json& f = s["frames"];
      const std::string fp = at + ".frames";
      if (!r.Object(f, fp)) return {r.status(), {}};
      if ((f.contains("begin") && !r.Int(f["begin"], fp + ".begin", &rec.begin_frame)) ||
          (f.contains("end") && !r.Int(f["end"], fp + ".end", &rec.end_frame)) ||
          (f.contains("lead") && !r.Int(f["lead"], fp + ".lead", &rec.lead_frame))) {
        return {r.status(), {}};
      }
    }
    if ((s.contains("confidence") && !r.Number(s["confidence"], at + ".confidence", &rec.confidence)) ||
        (s.contains("conf_ratio") && !r.Number(s["conf_ratio"], at + ".conf_ratio", &rec.conf_ratio))) {
      return {r.status(), {}};
    }
    if (s.contains("recognized")) {
      std::string recognized;
      if (!r.String(s["recognized"], at + ".recognized", &recognized)) return {r.status(), {}};
      Status parsed = ParseAction(recognized, &rec.recognized);
      if (!parsed.ok()) return Fail(source, at + ".recognized", parsed.message());
    }
    if (s.contains("agreement")) {
      // Optional (a task voted from several demonstrations); readers
      // before it ignore it.
      const Json& g = s["agreement"];
      const std::string gp = at + ".agreement";
      if (!r.Object(g, gp)) return {r.status(), {}};
      const Json* agree = r.Member(g, "agree", gp, "how many demonstrations read the step");
      const Json* of = r.Member(g, "of", gp, "how many demonstrations there were");
      if (!agree || !of || !r.Int(*of, gp + ".of", &rec.agreement_of, 1) ||
          !r.Int(*agree, gp + ".agree", &rec.agreement, 0)) {
        return {r.status(), {}};
      }
      if (rec.agreement > rec.agreement_of) {
        return Fail(source, gp + ".agree",
                    "expected at most " + std::to_string(rec.agreement_of) + " (of), got " +
                        std::to_string(rec.agreement));
      }
    }
    result.task.steps.push_back(action);
    result.task.records.push_back(rec);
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
    if (!IsUtf8(line)) return Fail(source, where, "not UTF-8 text (save the script as UTF-8)");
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
      } else if (body.rfind("approved:", 0) == 0) {
        // "<who> <when>": the time is the last word, the name may have spaces.
        const std::string rest = trim(body.substr(9));
        const size_t space = rest.find_last_of(' ');
        if (space == std::string::npos) {
          result.task.approved_by = rest;
        } else {
          result.task.approved_by = trim(rest.substr(0, space));
          result.task.approved_at = rest.substr(space + 1);
        }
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
  return WriteFileAtomically(path, EndsWith(path, ".json") ? TaskScriptToJson(task) : TaskScriptToText(task));
}

}  // namespace heed
