#include "engine/hammer/recognized_action_json.h"

namespace heed {

nlohmann::json RecognizedActionToJson(const RecognizedAction& a) {
  return {{"name", a.name},
          {"args", a.args},
          {"begin", a.begin_frame},
          {"end", a.end_frame},
          {"lead", a.lead_frame},
          {"confidence", a.peak_confidence},
          {"conf_ratio", a.conf_ratio},
          {"runner_up", a.runner_up},
          {"margin", a.margin},
          {"implied", a.implied}};
}

}  // namespace heed
