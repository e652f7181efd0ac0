#include "engine/pipeline/recognition_json.h"

#include <cstdio>

#include "engine/hammer/recognized_action_json.h"
#include "engine/perception/perceived_desk_json.h"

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

std::string DescribeQuestion(const Question& q) {
  std::string text =
      q.kind + " question, frames " + std::to_string(q.begin_frame) + "-" + std::to_string(q.end_frame);
  if (q.step >= 0) text += ", step " + std::to_string(q.step + 1);
  if (q.block >= 0) text += ", block " + std::to_string(q.block);
  text += ": " + q.why + "; readings:";
  for (const std::string& r : q.readings) text += " " + r;
  return text;
}

void AddSightToJson(const SightMonitor& sight, nlohmann::json* j) {
  (*j)["tracked"] = !sight.nothing_tracked();
  (*j)["warnings"] = sight.warnings();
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
  j["questions"] = nlohmann::json::array();
  for (const Question& q : s.questions) j["questions"].push_back(QuestionToJson(q));
  j["desks"] = {{"start", PerceivedDeskToJson(s.start_desk)}, {"end", PerceivedDeskToJson(s.end_desk)}};
  return j;
}

}  // namespace heed
