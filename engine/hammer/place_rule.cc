#include "engine/hammer/place_rule.h"

namespace heed {

const char* PlaceRuleName(PlaceRule rule) {
  switch (rule) {
    case PlaceRule::kNone:
      return "";
    case PlaceRule::kRegistered:
      return "registered";
    case PlaceRule::kCloser:
      return "closer";
    case PlaceRule::kTrv:
      return "trv";
    case PlaceRule::kId:
      return "id";
    case PlaceRule::kRelevance:
      return "relevance";
    case PlaceRule::kSetDown:
      return "set-down";
  }
  return "";
}

}  // namespace heed
