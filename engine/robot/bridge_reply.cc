#include "engine/robot/bridge_reply.h"

#include <nlohmann/json.hpp>

#include "engine/robot/rosbridge.h"
#include "engine/robot/rosbridge_json.h"

namespace heed {

namespace {

using Json = nlohmann::json;

// A 32-bit integer field (int32 in heed_interfaces); nlohmann's get<int>()
// would narrow a 64-bit value silently.
bool Int32(const Json& v, const char* key, int* out) {
  const auto it = v.find(key);
  if (it == v.end() || !it->is_number_integer()) return false;
  const long long x = it->get<long long>();
  if (x < -2147483648LL || x > 2147483647LL) return false;
  *out = static_cast<int>(x);
  return true;
}

bool OptionalString(const Json& v, const char* key) {
  const auto it = v.find(key);
  return it == v.end() || it->is_string();
}

// Whether the message answers `id`: rosbridge echoes the request's id.
bool IsFor(const Json& m, const std::string& id) {
  const auto it = m.find("id");
  return it != m.end() && it->is_string() && it->get<std::string>() == id;
}

std::string IdOf(const Json& m) {
  const auto it = m.find("id");
  if (it == m.end()) return "no id";
  return "id " + Excerpt(WriteRosbridgeMessage(*it), 80);
}

}  // namespace

GoalReply ReadGoalReply(const std::string& text, const std::string& goal_id) {
  GoalReply r;
  auto malformed = [&](std::string why) {
    r.kind = GoalReply::Kind::kMalformed;
    r.text = std::move(why);
    return r;
  };
  Json m;
  std::string why;
  if (!ParseRosbridgeMessage(text, &m, &why)) return malformed("malformed reply from the robot: " + why);
  const std::string op = m["op"].get<std::string>();
  if (op == "status") {
    // Protocol-level errors: one for this goal, or one that names no goal.
    if (JsonString(m, "level") == "error" && (!m.contains("id") || IsFor(m, goal_id))) {
      r.kind = GoalReply::Kind::kBridgeError;
      r.text = "the robot's rosbridge server reported an error: " + JsonString(m, "msg");
      return r;
    }
    r.text = "status " + JsonString(m, "level") + ": " + JsonString(m, "msg");
    return r;
  }
  if (op == "action_feedback" || op == "action_result" || op == "service_response") {
    if (!IsFor(m, goal_id)) {
      // A late message of an earlier goal or dry run (one canceled, timed
      // out or not confirmed): not this goal's, and no reason to distrust the
      // stream.
      r.text = op + " of another request (" + IdOf(m) + ")";
      return r;
    }
    if (op == "service_response") return malformed("unexpected reply from the robot to a goal: op \"service_response\"");
  } else {
    return malformed("unexpected reply from the robot to a goal: op \"" + Excerpt(op, 80) + "\"");
  }
  const Json values = m.contains("values") ? m["values"] : Json();
  if (op == "action_feedback") {
    StepProgress& p = r.progress;
    if (!values.is_object() || !Int32(values, rosbridge::kFieldStep, &p.step) ||
        !Int32(values, rosbridge::kFieldTotal, &p.total) || !values.contains(rosbridge::kFieldState) ||
        !values[rosbridge::kFieldState].is_string() || !OptionalString(values, rosbridge::kFieldAction)) {
      return malformed("malformed feedback: expected {step: int32, total: int32, action: string, state: string}, got " +
                       Excerpt(WriteRosbridgeMessage(values), 200));
    }
    p.action = JsonString(values, rosbridge::kFieldAction);
    p.state = values[rosbridge::kFieldState].get<std::string>();
    r.kind = GoalReply::Kind::kFeedback;
    return r;
  }
  // action_result. A failure inside the bridge (send_action_goal.py's
  // _failure: the action server missing, the goal rejected, the interface
  // package not installed) comes as result false with the reason as a string
  // and status absent or 0.
  const bool has_result_flag = m.contains("result") && m["result"].is_boolean();
  if (m.contains("result") && !has_result_flag) return malformed("malformed result: \"result\" is not a boolean");
  if (values.is_string()) {
    if (has_result_flag && !m["result"].get<bool>()) {
      r.kind = GoalReply::Kind::kBridgeFailure;
      r.text = values.get<std::string>();
      return r;
    }
    return malformed("malformed result: a string \"values\" with result true: " +
                     Excerpt(values.get<std::string>(), 200));
  }
  if (!Int32(m, "status", &r.status) || !values.is_object() || !values.contains(rosbridge::kFieldSuccess) ||
      !values[rosbridge::kFieldSuccess].is_boolean() || !OptionalString(values, rosbridge::kFieldMessage) ||
      (values.contains(rosbridge::kFieldFailedStep) && !Int32(values, rosbridge::kFieldFailedStep, &r.failed_step)) ||
      !OptionalString(values, rosbridge::kFieldDeskJson)) {
    return malformed(
        "malformed result: expected status and values {success: bool, message: string, failed_step: int32, "
        "desk_json: string} (or, from the bridge, result false and the reason as a string), got " +
        Excerpt(WriteRosbridgeMessage(m), 200));
  }
  r.success = values[rosbridge::kFieldSuccess].get<bool>();
  r.message = JsonString(values, rosbridge::kFieldMessage);
  const std::string desk_json = JsonString(values, rosbridge::kFieldDeskJson);
  if (!desk_json.empty()) {
    Status parsed = ParseTaskDeskJson(desk_json, "the robot's final desk", &r.desk);
    if (!parsed.ok()) return malformed(parsed.message());
    r.has_desk = true;
  }
  r.kind = GoalReply::Kind::kResult;
  return r;
}

ServiceReply ReadServiceReply(const std::string& text, const std::string& request_id) {
  ServiceReply r;
  auto malformed = [&](std::string why) {
    r.kind = ServiceReply::Kind::kMalformed;
    r.text = std::move(why);
    return r;
  };
  Json m;
  std::string why;
  if (!ParseRosbridgeMessage(text, &m, &why)) return malformed("malformed reply from the robot: " + why);
  const std::string op = m["op"].get<std::string>();
  if (op == "status") {
    if (JsonString(m, "level") == "error" && (!m.contains("id") || IsFor(m, request_id))) {
      r.kind = ServiceReply::Kind::kBridgeError;
      r.text = "the robot's rosbridge server reported an error: " + JsonString(m, "msg");
      return r;
    }
    r.text = "status " + JsonString(m, "level") + ": " + JsonString(m, "msg");
    return r;
  }
  if (op == "action_feedback" || op == "action_result" || op == "service_response") {
    if (!IsFor(m, request_id)) {
      r.text = op + " of another request (" + IdOf(m) + ")";
      return r;
    }
    if (op != "service_response") {
      return malformed("unexpected reply from the robot to a dry run: op \"" + op + "\"");
    }
  } else {
    return malformed("unexpected reply from the robot to a dry run: op \"" + Excerpt(op, 80) + "\"");
  }
  if (!m.contains("result") || !m["result"].is_boolean()) {
    return malformed("malformed service_response: no boolean \"result\"");
  }
  const Json values = m.contains("values") ? m["values"] : Json();
  if (!m["result"].get<bool>()) {
    // call_service.py's _failure: the service missing, the call failing.
    r.kind = ServiceReply::Kind::kBridgeFailure;
    r.text = values.is_string() ? values.get<std::string>() : Excerpt(WriteRosbridgeMessage(values), 200);
    return r;
  }
  if (!values.is_object() || !values.contains(rosbridge::kFieldOk) || !values[rosbridge::kFieldOk].is_boolean() ||
      (values.contains(rosbridge::kFieldStep) && !Int32(values, rosbridge::kFieldStep, &r.step)) ||
      !OptionalString(values, rosbridge::kFieldReason)) {
    return malformed("malformed CheckTask response: expected {ok: bool, step: int32, reason: string}, got " +
                     Excerpt(WriteRosbridgeMessage(values), 200));
  }
  r.ok = values[rosbridge::kFieldOk].get<bool>();
  r.reason = JsonString(values, rosbridge::kFieldReason);
  r.kind = ServiceReply::Kind::kVerdict;
  return r;
}

}  // namespace heed
