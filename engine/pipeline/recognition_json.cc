#include "engine/pipeline/recognition_json.h"

#include <cstdio>

#include "engine/hammer/recognized_action_json.h"

namespace heed {

std::string DescribeAction(const RecognizedAction& a) {
  char frames[64];
  std::snprintf(frames, sizeof frames, "frames %d-%d (lead %d)", a.begin_frame, a.end_frame, a.lead_frame);
  if (a.implied) return std::string(frames) + "  implied (no model led it; the motion around it needs it)";
  char reading[160];
  if (a.runner_up.empty()) {
    std::snprintf(reading, sizeof reading, "  confidence %.0f, no other reading", a.peak_confidence);
  } else if (a.margin >= 0) {
    std::snprintf(reading, sizeof reading, "  confidence %.0f, %.0f ahead of %s", a.peak_confidence, a.margin,
                  a.runner_up.c_str());
  } else {
    // A place tie-break (Fig. 5(d)) chose this reference over a higher one.
    std::snprintf(reading, sizeof reading, "  confidence %.0f, %.0f behind %s (tie-break)", a.peak_confidence,
                  -a.margin, a.runner_up.c_str());
  }
  return frames + std::string(reading);
}

nlohmann::json RecognitionSummaryToJson(const RecognitionSummary& s) {
  nlohmann::json j;
  j["script"] = s.script;
  j["actions"] = nlohmann::json::array();
  for (const auto& a : s.actions) {
    j["actions"].push_back(RecognizedActionToJson(a));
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
