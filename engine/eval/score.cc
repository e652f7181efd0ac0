#include "engine/eval/score.h"

#include <algorithm>
#include <iterator>

namespace heed {

ScriptErrors CompareScripts(const std::vector<std::string>& expected,
                            const std::vector<std::string>& recognized) {
  const size_t n = expected.size(), m = recognized.size();
  // cost[i][j]: fewest edits turning expected[0, i) into recognized[0, j).
  std::vector<std::vector<int>> cost(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) cost[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) cost[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int same = expected[i - 1] == recognized[j - 1] ? 0 : 1;
      cost[i][j] = std::min({cost[i - 1][j - 1] + same, cost[i - 1][j] + 1, cost[i][j - 1] + 1});
    }
  }
  // Walk back one optimal alignment, preferring a match or a confusion over
  // a missing-plus-additional pair of the same cost.
  ScriptErrors errors;
  size_t i = n, j = m;
  while (i > 0 || j > 0) {
    if (i > 0 && j > 0) {
      const int same = expected[i - 1] == recognized[j - 1] ? 0 : 1;
      if (cost[i][j] == cost[i - 1][j - 1] + same) {
        errors.confusing += same;
        --i;
        --j;
        continue;
      }
    }
    if (i > 0 && cost[i][j] == cost[i - 1][j] + 1) {
      ++errors.missing;
      --i;
    } else {
      ++errors.additional;
      --j;
    }
  }
  return errors;
}

int RegistrationErrors(std::vector<int> expected, std::vector<int> recognized) {
  std::sort(expected.begin(), expected.end());
  std::sort(recognized.begin(), recognized.end());
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  recognized.erase(std::unique(recognized.begin(), recognized.end()), recognized.end());
  std::vector<int> difference;
  std::set_symmetric_difference(expected.begin(), expected.end(), recognized.begin(), recognized.end(),
                                std::back_inserter(difference));
  return static_cast<int>(difference.size());
}

}  // namespace heed
