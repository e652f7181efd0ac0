#include "engine/relevance/relevance_json.h"

#include <string>

namespace heed {

nlohmann::json RelevanceFrameToJson(const RelevanceFrame& frame) {
  nlohmann::json out;
  out["frame"] = frame.frame;
  out["t_s"] = frame.t_s;
  // JSON object keys are strings: block ids are written in decimal.
  nlohmann::json trv = nlohmann::json::object();
  for (const auto& [id, value] : frame.trv) trv[std::to_string(id)] = value;
  out["trv"] = trv;
  nlohmann::json stimulus = nlohmann::json::object();
  for (const auto& [id, value] : frame.stimulus) stimulus[std::to_string(id)] = value;
  out["stimulus"] = stimulus;
  out["relevant"] = frame.relevant;
  out["registered"] = frame.registered;
  out["shaking"] = frame.shaking;
  nlohmann::json starts = nlohmann::json::object();
  for (const auto& [id, start] : frame.shake_start_frame) starts[std::to_string(id)] = start;
  out["shake_start_frame"] = starts;
  out["shakes_recognised"] = frame.shakes_recognised;
  nlohmann::json events = nlohmann::json::array();
  for (const RegistrationEvent& e : frame.new_registrations) {
    events.push_back({{"block", e.block}, {"frame", e.frame}, {"t_s", e.t_s}});
  }
  out["new_registrations"] = events;
  return out;
}

}  // namespace heed
