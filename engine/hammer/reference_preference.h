#pragma once

#include <map>
#include <set>
#include <vector>

#include "engine/hammer/place_rule.h"
#include "engine/hammer/primitive.h"

namespace heed {

// The Fig. 5(d) tie-break between two references a set-down may have
// meant: a registered reference first (the paper's rule: block 1 set down
// between registered block 4 and block 3, whose TRV is still high from its
// own move, is placed beside 4), then the closer spot, then the more
// task-relevant (higher TRV, eq. 1) reference, then the lower id. Judged
// with the registrations and TRVs of the current frame.
class ReferencePreference {
 public:
  // Spot distances closer than `distance_tie_m` are equal
  // (HammerOptions::place_distance_tie_m).
  explicit ReferencePreference(double distance_tie_m) : distance_tie_m_(distance_tie_m) {}

  // This frame's registered blocks and TRVs (RelevanceFrame::registered, trv).
  void Observe(const std::vector<int>& registered, const std::map<int, double>& trv);

  // True when place model `a`, whose spot is `a_distance_m` from its actor,
  // is preferred to `b`. `rule`, when given, gets the rule that decided.
  bool Prefers(const ModelKey& a, double a_distance_m, const ModelKey& b, double b_distance_m,
               PlaceRule* rule = nullptr) const;

  // The block's TRV this frame (0 when it has none).
  double Trv(int block) const;

 private:
  double distance_tie_m_;
  std::set<int> registered_;
  std::map<int, double> trv_;
};

}  // namespace heed
