#include "engine/pipeline/recognition_json.h"

namespace heed {

nlohmann::json RecognitionSummaryToJson(const RecognitionSummary& s) {
  nlohmann::json j;
  j["script"] = s.script;
  j["actions"] = nlohmann::json::array();
  for (const auto& a : s.actions) {
    j["actions"].push_back({{"name", a.name},
                            {"args", a.args},
                            {"begin", a.begin_frame},
                            {"end", a.end_frame},
                            {"lead", a.lead_frame},
                            {"confidence", a.peak_confidence},
                            {"conf_ratio", a.conf_ratio},
                            {"runner_up", a.runner_up},
                            {"margin", a.margin},
                            {"implied", a.implied}});
  }
  j["registered"] = s.registered;
  j["registrations"] = nlohmann::json::array();
  for (const auto& r : s.registrations) {
    j["registrations"].push_back({{"block", r.block}, {"frame", r.frame}, {"t", r.t_s}});
  }
  j["frames"] = s.frames;
  return j;
}

}  // namespace heed
