#include "engine/robot/bridge_reply.h"

#include <initializer_list>
#include <string>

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

// What every reply to a request of ours shares, before its own fields are
// read: parsed as rosbridge JSON; a `status` message (an error for this
// request, or one that names none, is the bridge's own failure; any other is
// only reported); a reply to another request (a late message of an earlier
// goal or dry run: one canceled, timed out or not confirmed, and no reason to
// distrust the stream); or a reply to this one in one of `ops`.
struct Envelope {
  enum class Kind { kMalformed, kBridgeError, kOther, kThis };
  Kind kind = Kind::kOther;
  std::string text;  // the reason (malformed, bridge error) or what the message was (other)
  Json message;
  std::string op;
};

Envelope ReadEnvelope(const std::string& text, const std::string& id, std::initializer_list<const char*> ops,
                      const char* request) {
  Envelope e;
  std::string why;
  if (!ParseRosbridgeMessage(text, &e.message, &why)) {
    e.kind = Envelope::Kind::kMalformed;
    e.text = "malformed reply from the robot: " + why;
    return e;
  }
  const Json& m = e.message;
  e.op = m["op"].get<std::string>();
  if (e.op == "status") {
    if (JsonString(m, "level") == "error" && (!m.contains("id") || IsFor(m, id))) {
      e.kind = Envelope::Kind::kBridgeError;
      e.text = "the robot's rosbridge server reported an error: " + JsonString(m, "msg");
    } else {
      e.text = "status " + JsonString(m, "level") + ": " + JsonString(m, "msg");
    }
    return e;
  }
  const bool a_reply = e.op == "action_feedback" || e.op == "action_result" || e.op == "service_response";
  if (a_reply && !IsFor(m, id)) {
    e.text = e.op + " of another request (" + IdOf(m) + ")";
    return e;
  }
  for (const char* op : ops) {
    if (e.op == op) {
      e.kind = Envelope::Kind::kThis;
      return e;
    }
  }
  e.kind = Envelope::Kind::kMalformed;
  e.text =
      std::string("unexpected reply from the robot to ") + request + ": op \"" + Excerpt(e.op, 80) + "\"";
  return e;
}

// Takes an envelope that is not a reply to this request into `r` (its kind
// and text); false when the reply's own fields are to be read.
template <typename Reply>
bool TookEnvelope(const Envelope& e, Reply* r) {
  using Kind = typename Reply::Kind;
  switch (e.kind) {
    case Envelope::Kind::kThis:
      return false;
    case Envelope::Kind::kMalformed:
      r->kind = Kind::kMalformed;
      break;
    case Envelope::Kind::kBridgeError:
      r->kind = Kind::kBridgeError;
      break;
    case Envelope::Kind::kOther:
      r->kind = Kind::kOther;
      break;
  }
  r->text = e.text;
  return true;
}

}  // namespace

GoalReply ReadGoalReply(const std::string& text, const std::string& goal_id) {
  GoalReply r;
  auto malformed = [&](std::string why) {
    r.kind = GoalReply::Kind::kMalformed;
    r.text = std::move(why);
    return r;
  };
  const Envelope e = ReadEnvelope(text, goal_id, {"action_feedback", "action_result"}, "a goal");
  if (TookEnvelope(e, &r)) return r;
  const Json& m = e.message;
  const std::string& op = e.op;
  const Json values = m.contains("values") ? m["values"] : Json();
  if (op == "action_feedback") {
    StepProgress& p = r.progress;
    if (!values.is_object() || !Int32(values, rosbridge::kFieldStep, &p.step) ||
        !Int32(values, rosbridge::kFieldTotal, &p.total) || !values.contains(rosbridge::kFieldState) ||
        !values[rosbridge::kFieldState].is_string() || !OptionalString(values, rosbridge::kFieldAction)) {
      return malformed(
          "malformed feedback: expected {step: int32, total: int32, action: string, state: string}, got " +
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
  if (m.contains("result") && !has_result_flag)
    return malformed("malformed result: \"result\" is not a boolean");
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
      (values.contains(rosbridge::kFieldFailedStep) &&
       !Int32(values, rosbridge::kFieldFailedStep, &r.failed_step)) ||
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
  const Envelope e = ReadEnvelope(text, request_id, {"service_response"}, "a dry run");
  if (TookEnvelope(e, &r)) return r;
  const Json& m = e.message;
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
  if (!values.is_object() || !values.contains(rosbridge::kFieldOk) ||
      !values[rosbridge::kFieldOk].is_boolean() ||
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
