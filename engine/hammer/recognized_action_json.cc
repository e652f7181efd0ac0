#include "engine/hammer/recognized_action_json.h"

namespace heed {

nlohmann::json RecognizedActionToJson(const RecognizedAction& a) {
  nlohmann::json j = {{"name", a.name},
                      {"args", a.args},
                      {"begin", a.begin_frame},
                      {"end", a.end_frame},
                      {"lead", a.lead_frame},
                      {"confidence", a.peak_confidence},
                      {"conf_ratio", a.conf_ratio},
                      {"runner_up", a.runner_up},
                      {"margin", a.margin},
                      {"implied", a.implied}};
  if (a.place_choice != PlaceRule::kNone) {
    j["place_choice"] = PlaceRuleName(a.place_choice);
    j["place_gap_m"] = a.place_gap_m;
  }
  return j;
}

}  // namespace heed
