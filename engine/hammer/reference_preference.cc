#include "engine/hammer/reference_preference.h"

#include <cmath>

namespace heed {

void ReferencePreference::Observe(const std::vector<int>& registered, const std::map<int, double>& trv) {
  registered_ = std::set<int>(registered.begin(), registered.end());
  trv_ = trv;
}

double ReferencePreference::Trv(int block) const {
  auto it = trv_.find(block);
  return it == trv_.end() ? 0.0 : it->second;
}

bool ReferencePreference::Prefers(const ModelKey& a, double a_distance_m, const ModelKey& b,
                                  double b_distance_m, PlaceRule* rule) const {
  auto decided = [rule](PlaceRule which, bool a_first) {
    if (rule) *rule = which;
    return a_first;
  };
  const bool ra = registered_.count(a.reference) > 0;
  const bool rb = registered_.count(b.reference) > 0;
  if (ra != rb) return decided(PlaceRule::kRegistered, ra);
  if (std::abs(a_distance_m - b_distance_m) > distance_tie_m_) {
    return decided(PlaceRule::kCloser, a_distance_m < b_distance_m);
  }
  const double ta = Trv(a.reference), tb = Trv(b.reference);
  if (ta != tb) return decided(PlaceRule::kTrv, ta > tb);
  return decided(PlaceRule::kId, a < b);
}

}  // namespace heed
