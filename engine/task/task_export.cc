#include "engine/task/task_export.h"

#include <ctime>
#include <set>

#include "engine/core/nesting_depth.h"
#include "engine/perception/perceived_desk_json.h"

namespace heed {

namespace {

using Json = nlohmann::json;

std::string At(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

RecognitionRead Refuse(const std::string& source, const std::string& where, const std::string& why) {
  RecognitionRead r;
  r.status = Status::Error(source + ": " + (where.empty() ? "" : where + ": ") + why);
  return r;
}

bool IsInt(const Json& j) {
  return j.is_number_integer() && j.get<long long>() >= -1 && j.get<long long>() < 1000000000;
}

}  // namespace

std::string NowUtcIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

TaskDesk TaskDeskFromLayout(const DeskLayout& layout) {
  TaskDesk desk;
  for (const TableMarker& m : layout.markers) {
    desk.markers.push_back({m.tag, m.center_on_table.x(), m.center_on_table.y(), m.size_m});
  }
  for (const BlockLayout& b : layout.blocks) {
    DeskBlock block;
    block.id = b.id;
    block.size_m = b.size_m;
    for (const BlockTag& t : b.tags) block.tags[BlockFaceName(t.face)] = t.tag;
    desk.blocks.push_back(block);
  }
  return desk;
}

TaskDesk PerceivedTaskDesk(const TaskDesk& description, const PerceivedDesk& perceived) {
  TaskDesk desk = description;
  for (DeskBlock& b : desk.blocks) {
    const PerceivedBlock* seen = perceived.Find(b.id);
    b.has_position = seen != nullptr;
    b.x_m = seen ? seen->position_in_world.x() : 0;
    b.y_m = seen ? seen->position_in_world.y() : 0;
  }
  return desk;
}

Status ExportDraft(const TaskDraft& draft, const TaskDesk& desk, const Approval& approval,
                   ApprovedTask* task) {
  if (approval.by.empty()) return Status::Error("approval: who approved the task is not given");
  ApprovedTask approved;
  // Approve() names the first pending step; everything after builds on it.
  if (Status s = draft.Approve(&approved); !s.ok()) return s;
  approved.records.clear();
  for (size_t i = 0; i < draft.steps().size(); ++i) {
    const TaskStep& step = draft.steps()[i];
    if (step.review == ReviewState::kRejected) continue;
    StepRecord rec;
    const StepProvenance& p = step.provenance;
    if (!p.recognized) {
      rec.origin = StepOrigin::kInserted;
    } else if (step.review == ReviewState::kEdited && step.action != step.recognized_action) {
      rec.origin = StepOrigin::kCorrected;
      rec.recognized = step.recognized_action;
    } else if (p.implied) {
      rec.origin = StepOrigin::kImplied;
    }
    if (p.recognized) {
      rec.begin_frame = p.begin_frame;
      rec.end_frame = p.end_frame;
      rec.lead_frame = p.lead_frame;
      rec.confidence = p.peak_confidence;
      rec.conf_ratio = p.conf_ratio;
    }
    approved.records.push_back(rec);
  }
  for (const Registration& r : draft.registrations()) {
    if (!r.undone) approved.registrations.push_back({r.block, r.frame});
  }
  if (!desk.empty()) {
    for (size_t i = 0; i < approved.steps.size(); ++i) {
      for (int b : approved.steps[i].args) {
        if (!desk.FindBlock(b)) {
          return Status::Error("step " + std::to_string(i + 1) + " (" + approved.steps[i].ToString() +
                               "): block " + std::to_string(b) + " is not on the desk");
        }
      }
    }
    // A registration names a block the robot must find on its desk, as a
    // step does ("registered: [99]" was exported for a desk without 99).
    for (int b : approved.registered) {
      if (!desk.FindBlock(b))
        return Status::Error("registered: block " + std::to_string(b) + " is not on the desk");
    }
    for (size_t i = 0; i < approved.registrations.size(); ++i) {
      const int b = approved.registrations[i].block;
      if (!desk.FindBlock(b)) {
        return Status::Error("registration " + std::to_string(i + 1) + ": block " + std::to_string(b) +
                             " is not on the desk");
      }
    }
  }
  approved.desk = desk;
  approved.approved_by = approval.by;
  approved.approved_at = approval.at.empty() ? NowUtcIso8601() : approval.at;
  *task = std::move(approved);
  return Status::Ok();
}

RecognitionRead ParseRecognitionJson(const std::string& text, const std::string& source) {
  Json j;
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    return Refuse(source, "", "not a recognition: " + deep);
  }
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Refuse(source, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return Refuse(source, "(top level)", "expected the object `heed recognize --json` writes");
  if (!j.contains("actions") || !j["actions"].is_array()) {
    return Refuse(source, "actions",
                  "expected an array of recognised actions (the output of `heed recognize --json`)");
  }
  RecognitionRead out;
  if (j.contains("ended_early")) {
    if (!j["ended_early"].is_string())
      return Refuse(source, "ended_early", "expected the reason the source failed (a string)");
    out.ended_early = j["ended_early"].get<std::string>();
  }
  const Json& actions = j["actions"];
  for (size_t i = 0; i < actions.size(); ++i) {
    const std::string at = At("actions", i);
    const Json& a = actions[i];
    if (!a.is_object()) return Refuse(source, at, std::string("expected an object, got ") + a.type_name());
    if (!a.contains("name") || !a["name"].is_string())
      return Refuse(source, at + ".name", "expected an action name (string)");
    if (!a.contains("args") || !a["args"].is_array())
      return Refuse(source, at + ".args", "expected an array of block ids");
    RecognizedAction ra;
    ra.name = a["name"].get<std::string>();
    for (size_t k = 0; k < a["args"].size(); ++k) {
      const Json& id = a["args"][k];
      if (!id.is_number_integer() || id.get<long long>() < 0 || id.get<long long>() > 1000000000) {
        return Refuse(source, At(at + ".args", k), "expected a block id (integer >= 0), got " + id.dump());
      }
      ra.args.push_back(id.get<int>());
    }
    if (Status v = ValidateAction(TaskAction{ra.name, ra.args}); !v.ok()) {
      return Refuse(source, at, v.message());
    }
    for (const char* key : {"begin", "end", "lead"}) {
      if (!a.contains(key)) continue;
      if (!IsInt(a[key]))
        return Refuse(source, at + "." + key, "expected a frame number, got " + a[key].dump());
    }
    ra.begin_frame = a.value("begin", 0);
    ra.end_frame = a.value("end", 0);
    ra.lead_frame = a.value("lead", 0);
    for (const char* key : {"confidence", "conf_ratio"}) {
      if (a.contains(key) && !a[key].is_number()) {
        return Refuse(source, at + "." + key, "expected a number, got " + a[key].dump());
      }
    }
    ra.peak_confidence = a.value("confidence", 0.0);
    ra.conf_ratio = a.value("conf_ratio", 0.0);
    if (a.contains("implied")) {
      if (!a["implied"].is_boolean())
        return Refuse(source, at + ".implied", "expected true or false, got " + a["implied"].dump());
      ra.implied = a["implied"].get<bool>();
    }
    out.actions.push_back(ra);
  }
  if (j.contains("registrations")) {
    const Json& regs = j["registrations"];
    if (!regs.is_array()) return Refuse(source, "registrations", "expected an array of {block, frame, t}");
    for (size_t i = 0; i < regs.size(); ++i) {
      const std::string at = At("registrations", i);
      const Json& r = regs[i];
      if (!r.is_object()) return Refuse(source, at, std::string("expected an object, got ") + r.type_name());
      if (!r.contains("block") || !r["block"].is_number_integer() || r["block"].get<long long>() < 0 ||
          r["block"].get<long long>() > 1000000000) {
        return Refuse(source, at + ".block", "expected a block id (integer >= 0)");
      }
      RegistrationEvent e;
      e.block = r["block"].get<int>();
      if (r.contains("frame")) {
        if (!IsInt(r["frame"]))
          return Refuse(source, at + ".frame", "expected a frame number, got " + r["frame"].dump());
        e.frame = r["frame"].get<int>();
      }
      if (r.contains("t")) {
        if (!r["t"].is_number()) return Refuse(source, at + ".t", "expected seconds, got " + r["t"].dump());
        e.t_s = r["t"].get<double>();
      }
      out.registrations.push_back(e);
    }
  } else if (j.contains("registered")) {
    // Older output without registration events: the registered set alone.
    const Json& reg = j["registered"];
    if (!reg.is_array()) return Refuse(source, "registered", "expected an array of block ids");
    for (size_t i = 0; i < reg.size(); ++i) {
      if (!reg[i].is_number_integer() || reg[i].get<long long>() < 0 ||
          reg[i].get<long long>() > 1000000000) {
        return Refuse(source, At("registered", i),
                      "expected a block id (integer >= 0), got " + reg[i].dump());
      }
      RegistrationEvent e;
      e.block = reg[i].get<int>();
      e.frame = -1;
      out.registrations.push_back(e);
    }
  }
  if (j.contains("desks")) {
    const Json& desks = j["desks"];
    if (!desks.is_object()) return Refuse(source, "desks", "expected {\"start\": [...], \"end\": [...]}");
    std::string error;
    for (auto [key, desk] : {std::pair{"start", &out.start_desk}, std::pair{"end", &out.end_desk}}) {
      if (desks.contains(key) &&
          !PerceivedDeskFromJson(desks[key], std::string("desks.") + key, desk, &error)) {
        return Refuse(source, "", error);
      }
    }
  }
  return out;
}

TaskDraft DraftApprovedAsRecognized(const std::string& name, const RecognitionRead& recognition) {
  TaskDraft draft = TaskDraft::FromRecognition(name, recognition.actions, recognition.registrations);
  std::vector<int> ids;
  for (const TaskStep& s : draft.steps()) ids.push_back(s.id);
  for (int id : ids) draft.Confirm(id);
  return draft;
}

}  // namespace heed
