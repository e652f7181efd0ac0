#include "engine/consensus/action_alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/core/options_check.h"
#include "engine/hammer/primitive.h"

namespace heed {

bool AlignmentCosts::Check(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const std::pair<const char*, double> fields[] = {
      {"gap", gap},
      {"other_block", other_block},
      {"other_reference", other_reference},
      {"other_side", other_side},
      {"opposite_direction", opposite_direction},
      {"other_direction", other_direction},
      {"unrelated", unrelated},
  };
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value <= 0) {
      return fail(std::string(name) + ": expected a positive cost, got " + std::to_string(value));
    }
    if (value > unrelated && std::string(name) != "gap") {
      return fail(std::string(name) + ": expected at most unrelated (" + std::to_string(unrelated) +
                  "), got " + std::to_string(value));
    }
  }
  return true;
}

namespace {

enum class Axis { kVertical, kLateral };

struct Parsed {
  bool valid = false;
  Primitive primitive = Primitive::kMoveUp;
};

Parsed Parse(const TaskAction& a) {
  Parsed p;
  p.valid = PrimitiveFromName(a.name, &p.primitive) &&
            static_cast<int>(a.args.size()) == PrimitiveArity(p.primitive);
  return p;
}

Axis AxisOf(Primitive p) {
  return p == Primitive::kMoveUp || p == Primitive::kMoveDown ? Axis::kVertical : Axis::kLateral;
}

}  // namespace

double SubstitutionCost(const TaskAction& a, const TaskAction& b, const AlignmentCosts& c) {
  if (a == b) return 0;
  const Parsed pa = Parse(a);
  const Parsed pb = Parse(b);
  if (!pa.valid || !pb.valid) return c.unrelated;
  const bool place_a = IsPlace(pa.primitive);
  const bool place_b = IsPlace(pb.primitive);
  if (place_a != place_b) return c.unrelated;
  if (!place_a) {
    const bool same_block = a.args[0] == b.args[0];
    if (pa.primitive == pb.primitive) return c.other_block;  // same direction, another block
    if (!same_block) return c.unrelated;
    return AxisOf(pa.primitive) == AxisOf(pb.primitive) ? c.opposite_direction : c.other_direction;
  }
  const bool same_actor = a.args[0] == b.args[0];
  const bool same_reference = a.args[1] == b.args[1];
  if (same_actor) return same_reference ? c.other_side : c.other_reference;
  // Another block placed: the same relation with the same reference reads
  // the same set-down with the wrong actor.
  if (pa.primitive == pb.primitive && same_reference) return c.other_block;
  return c.unrelated;
}

namespace {

using Sequences = std::vector<std::vector<TaskAction>>;
using Column = std::vector<int>;
constexpr double kTie = 1e-9;

// The cost of entry `i` of sequence `s` against entry `j` of sequence `t`
// (-1 = a gap).
double PairCost(const Sequences& seqs, int s, int i, int t, int j, const AlignmentCosts& costs) {
  if (i < 0 && j < 0) return 0;
  if (i < 0 || j < 0) return costs.gap;
  return SubstitutionCost(seqs[s][i], seqs[t][j], costs);
}

// Aligns sequence `t` to the profile `columns` over `members` and returns
// the new columns (with t's entries filled in).
std::vector<Column> AlignToProfile(const Sequences& seqs, const std::vector<Column>& columns,
                                   const std::vector<int>& members, int t, const AlignmentCosts& costs) {
  const size_t n = seqs.size();
  const size_t m = columns.size();
  const size_t len = seqs[t].size();
  const double members_n = static_cast<double>(std::max<size_t>(members.size(), 1));
  // match[k][j]: t's action j read in column k; skip[k]: t has nothing there.
  std::vector<std::vector<double>> match(m, std::vector<double>(len, 0));
  std::vector<double> skip(m, 0);
  for (size_t k = 0; k < m; ++k) {
    double gaps = 0;
    for (int s : members) gaps += PairCost(seqs, s, columns[k][s], t, -1, costs);
    skip[k] = gaps / members_n;
    for (size_t j = 0; j < len; ++j) {
      double sum = 0;
      for (int s : members) sum += PairCost(seqs, s, columns[k][s], t, static_cast<int>(j), costs);
      match[k][j] = sum / members_n;
    }
  }
  const double insert = costs.gap;  // a new column: every member has nothing there
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(m + 1, std::vector<double>(len + 1, inf));
  d[0][0] = 0;
  for (size_t k = 0; k <= m; ++k) {
    for (size_t j = 0; j <= len; ++j) {
      if (k == 0 && j == 0) continue;
      double best = inf;
      if (k > 0 && j > 0) best = std::min(best, d[k - 1][j - 1] + match[k - 1][j - 1]);
      if (k > 0) best = std::min(best, d[k - 1][j] + skip[k - 1]);
      if (j > 0) best = std::min(best, d[k][j - 1] + insert);
      d[k][j] = best;
    }
  }
  // Traceback from the end: a substitution first, then a gap in t, then a
  // new column, among equally cheap moves.
  std::vector<Column> out;
  size_t k = m, j = len;
  while (k > 0 || j > 0) {
    if (k > 0 && j > 0 && std::abs(d[k][j] - (d[k - 1][j - 1] + match[k - 1][j - 1])) < kTie) {
      Column c = columns[k - 1];
      c[t] = static_cast<int>(j - 1);
      out.push_back(c);
      --k;
      --j;
    } else if (k > 0 && std::abs(d[k][j] - (d[k - 1][j] + skip[k - 1])) < kTie) {
      Column c = columns[k - 1];
      c[t] = -1;
      out.push_back(c);
      --k;
    } else {
      Column c(n, -1);
      c[t] = static_cast<int>(j - 1);
      out.push_back(c);
      --j;
    }
  }
  std::reverse(out.begin(), out.end());
  return out;
}

double SumOfPairs(const Sequences& seqs, const std::vector<Column>& columns, const AlignmentCosts& costs) {
  double total = 0;
  for (const Column& c : columns) {
    for (size_t s = 0; s < seqs.size(); ++s) {
      for (size_t t = s + 1; t < seqs.size(); ++t) {
        total += PairCost(seqs, static_cast<int>(s), c[s], static_cast<int>(t), c[t], costs);
      }
    }
  }
  return total;
}

// The columns with sequence `t` taken out (columns left empty dropped).
std::vector<Column> Without(const std::vector<Column>& columns, int t) {
  std::vector<Column> out;
  for (Column c : columns) {
    c[t] = -1;
    if (std::any_of(c.begin(), c.end(), [](int i) { return i >= 0; })) out.push_back(c);
  }
  return out;
}

}  // namespace

double AlignmentDistance(const std::vector<TaskAction>& a, const std::vector<TaskAction>& b,
                         const AlignmentCosts& costs) {
  const Sequences seqs = {a, b};
  std::vector<Column> profile;
  for (size_t i = 0; i < a.size(); ++i) profile.push_back({static_cast<int>(i), -1});
  return SumOfPairs(seqs, AlignToProfile(seqs, profile, {0}, 1, costs), costs);
}

MultipleAlignment AlignSequences(const Sequences& seqs, const AlignmentCosts& costs) {
  CheckOptionsOrThrow(costs, "AlignmentCosts");
  MultipleAlignment result;
  const int n = static_cast<int>(seqs.size());
  if (n == 0) return result;
  std::vector<std::vector<double>> distance(n, std::vector<double>(n, 0));
  for (int s = 0; s < n; ++s) {
    for (int t = s + 1; t < n; ++t)
      distance[s][t] = distance[t][s] = AlignmentDistance(seqs[s], seqs[t], costs);
  }
  int center = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < n; ++s) {
    const double total = std::accumulate(distance[s].begin(), distance[s].end(), 0.0);
    if (total < best - kTie) {
      best = total;
      center = s;
    }
  }
  std::vector<int> order;
  for (int s = 0; s < n; ++s) {
    if (s != center) order.push_back(s);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return distance[center][a] < distance[center][b] - kTie; });
  std::vector<Column> columns;
  for (size_t i = 0; i < seqs[center].size(); ++i) {
    Column c(n, -1);
    c[center] = static_cast<int>(i);
    columns.push_back(c);
  }
  std::vector<int> members = {center};
  for (int t : order) {
    columns = AlignToProfile(seqs, columns, members, t, costs);
    members.push_back(t);
  }
  // Refinement: each sequence aligned again to the others while that lowers
  // the sum of pairs (a few rounds at most: each accepted change lowers it).
  double score = SumOfPairs(seqs, columns, costs);
  for (int round = 0; round < 8 && n > 2; ++round) {
    bool improved = false;
    for (int t = 0; t < n; ++t) {
      std::vector<int> rest;
      for (int s = 0; s < n; ++s) {
        if (s != t) rest.push_back(s);
      }
      std::vector<Column> again = AlignToProfile(seqs, Without(columns, t), rest, t, costs);
      const double again_score = SumOfPairs(seqs, again, costs);
      if (again_score < score - kTie) {
        columns = std::move(again);
        score = again_score;
        improved = true;
      }
    }
    if (!improved) break;
  }
  result.columns = std::move(columns);
  result.center = center;
  result.sum_of_pairs = score;
  return result;
}

}  // namespace heed
