#include "engine/consensus/consensus.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace heed {

bool ConsensusOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  std::string costs_error;
  if (!costs.Check(&costs_error)) return fail("costs." + costs_error);
  if (!std::isfinite(full_lead_fraction) || full_lead_fraction <= 0) {
    return fail("full_lead_fraction: expected a positive fraction, got " +
                std::to_string(full_lead_fraction));
  }
  if (!(doubted_weight > 0 && doubted_weight <= 1)) {
    return fail("doubted_weight: expected a weight in (0, 1], got " + std::to_string(doubted_weight));
  }
  if (!(min_shared_blocks > 0 && min_shared_blocks <= 1)) {
    return fail("min_shared_blocks: expected a fraction in (0, 1], got " + std::to_string(min_shared_blocks));
  }
  return true;
}

std::vector<std::string> Consensus::Script() const {
  std::vector<std::string> script;
  for (const ConsensusStep& s : steps) script.push_back(s.action.ToString());
  return script;
}

double ReadingWeight(const DemonstrationStep& step, const ConsensusOptions& options) {
  if (step.vouched) return 1.0;
  if (step.implied) return options.doubted_weight;
  double weight = 1.0;
  if (!step.runner_up.empty() && step.confidence > 0) {
    // Eq. (3)'s lead over the runner-up, as a fraction of the reading's own
    // confidence: at full_lead_fraction or more the model clearly led.
    const double lead = std::clamp(step.margin / step.confidence / options.full_lead_fraction, 0.0, 1.0);
    weight = options.doubted_weight + (1 - options.doubted_weight) * lead;
  }
  if (step.doubted) weight = std::min(weight, options.doubted_weight);
  return weight;
}

namespace {

std::string Join(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s;
}

std::string Format(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

ConsensusSource SourceOf(const std::vector<Demonstration>& demos, int d, int step,
                         const ConsensusOptions& options) {
  ConsensusSource s;
  s.demonstration = d;
  s.step = step;
  if (step < 0) return s;
  const DemonstrationStep& ds = demos[d].steps[step];
  s.action = ds.action;
  s.begin_frame = ds.begin_frame;
  s.end_frame = ds.end_frame;
  s.lead_frame = ds.lead_frame;
  s.confidence = ds.confidence;
  s.margin = ds.margin;
  s.weight = ReadingWeight(ds, options);
  return s;
}

// One reading of a column and who voted for it.
struct Candidate {
  TaskAction action;
  std::vector<int> voters;  // demonstrations, in order
  double weight = 0;
};

Status CheckInputs(const std::vector<Demonstration>& demos, const ConsensusOptions& options) {
  if (demos.size() < 2) {
    return Status::Error("a consensus needs two or more demonstrations of the task, got " +
                         std::to_string(demos.size()) + (demos.empty() ? "" : " (" + demos[0].file + ")"));
  }
  for (const Demonstration& d : demos) {
    if (d.steps.empty()) {
      return Status::Error(d.file + ": no recognised step (an empty demonstration): nothing to vote with");
    }
  }
  // A recognition of another desk's blocks: most of its blocks are named
  // by no other demonstration.
  std::vector<std::string> refused;
  for (size_t i = 0; i < demos.size(); ++i) {
    std::set<int> others;
    for (size_t j = 0; j < demos.size(); ++j) {
      if (j == i) continue;
      const std::set<int> b = demos[j].Blocks();
      others.insert(b.begin(), b.end());
    }
    const std::set<int> own = demos[i].Blocks();
    int shared = 0;
    for (int b : own) shared += others.count(b) ? 1 : 0;
    if (shared < options.min_shared_blocks * static_cast<double>(own.size())) {
      const std::vector<int> own_list(own.begin(), own.end());
      const std::vector<int> other_list(others.begin(), others.end());
      refused.push_back(demos[i].file + ": names blocks " + Join(own_list) + ", of which " +
                        std::to_string(shared) + " appear in the other demonstrations (blocks " +
                        Join(other_list) + "): a recognition of another task's blocks");
    }
  }
  if (!refused.empty()) {
    std::string message = refused[0];
    for (size_t i = 1; i < refused.size(); ++i) message += "; " + refused[i];
    return Status::Error(message);
  }
  return Status::Ok();
}

}  // namespace

Status BuildConsensus(const std::vector<Demonstration>& demos, const ConsensusOptions& options,
                      Consensus* out) {
  std::string error;
  if (!options.Check(&error)) return Status::Error("ConsensusOptions: " + error);
  if (Status s = CheckInputs(demos, options); !s.ok()) return s;
  const int n = static_cast<int>(demos.size());
  Consensus c;
  for (const Demonstration& d : demos) {
    c.demonstrations.push_back({d.file, d.kind, d.source, static_cast<int>(d.steps.size())});
  }
  std::vector<std::vector<TaskAction>> sequences;
  for (const Demonstration& d : demos) sequences.push_back(d.Actions());
  const MultipleAlignment alignment = AlignSequences(sequences, options.costs);

  for (const std::vector<int>& column : alignment.columns) {
    // The readings of this column, in order of first demonstration.
    std::vector<Candidate> candidates;
    std::vector<int> absent;
    for (int d = 0; d < n; ++d) {
      if (column[d] < 0) {
        absent.push_back(d);
        continue;
      }
      const DemonstrationStep& step = demos[d].steps[column[d]];
      auto it = std::find_if(candidates.begin(), candidates.end(),
                             [&](const Candidate& k) { return k.action == step.action; });
      if (it == candidates.end()) {
        candidates.push_back({step.action, {}, 0});
        it = candidates.end() - 1;
      }
      it->voters.push_back(d);
      it->weight += ReadingWeight(step, options);
    }
    const int present = n - static_cast<int>(absent.size());
    if (2 * present < n) {
      // Most demonstrations have nothing here: outvoted.
      OutvotedColumn o;
      o.before_step = static_cast<int>(c.steps.size());
      for (int d = 0; d < n; ++d) {
        if (column[d] >= 0) o.sources.push_back(SourceOf(demos, d, column[d], options));
      }
      c.outvoted.push_back(o);
      continue;
    }
    // Most votes, then the heavier weight, then the earlier demonstration
    // (stable: candidates are in order of first voter).
    std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      if (a.voters.size() != b.voters.size()) return a.voters.size() > b.voters.size();
      return a.weight > b.weight + 1e-9;
    });
    const Candidate& winner = candidates[0];
    ConsensusStep step;
    step.action = winner.action;
    step.agreement = static_cast<int>(winner.voters.size());
    step.of = n;
    for (int d = 0; d < n; ++d) {
      ConsensusSource s = SourceOf(demos, d, column[d], options);
      if (column[d] >= 0 && demos[d].steps[column[d]].action == winner.action) {
        step.sources.push_back(s);
      } else {
        step.others.push_back(s);
      }
    }
    const int index = static_cast<int>(c.steps.size());
    ConsensusQuestion q;
    q.step = index;
    for (const Candidate& k : candidates) {
      q.readings.push_back(k.action.ToString());
      q.votes.push_back(static_cast<int>(k.voters.size()));
    }
    const std::string of = " of " + std::to_string(n) + " demonstrations";
    if (2 * present == n) {
      q.kind = "presence";
      q.readings.push_back(kNoStep);
      q.votes.push_back(static_cast<int>(absent.size()));
      q.why = std::to_string(present) + of + " have a step here and " + std::to_string(absent.size()) +
              " have none: is " + winner.action.ToString() + " part of the task?";
    } else if (2 * step.agreement <= n) {
      q.kind = "split";
      q.why = "no reading has a majority: " + winner.action.ToString() + " in " +
              std::to_string(step.agreement) + of;
      for (size_t k = 1; k < candidates.size(); ++k) {
        q.why +=
            ", " + candidates[k].action.ToString() + " in " + std::to_string(candidates[k].voters.size());
      }
      if (!absent.empty()) q.why += ", none in " + std::to_string(absent.size());
    } else if (candidates.size() > 1 && winner.weight <= candidates[1].weight + 1e-9) {
      q.kind = "close";
      q.why = winner.action.ToString() + " in " + std::to_string(step.agreement) + of +
              ", but their readings weigh " + Format(winner.weight) + " against " +
              Format(candidates[1].weight) + " for " + candidates[1].action.ToString() +
              " (their recognisers doubted them)";
    }
    if (!q.kind.empty()) {
      step.question = static_cast<int>(c.questions.size());
      c.questions.push_back(q);
    }
    c.steps.push_back(step);
  }

  // Registrations by the same vote.
  std::map<int, ConsensusRegistration> by_block;
  for (int d = 0; d < n; ++d) {
    for (const TaskRegistration& r : demos[d].registrations) {
      ConsensusRegistration& reg = by_block[r.block];
      reg.block = r.block;
      reg.of = n;
      if (std::any_of(reg.sources.begin(), reg.sources.end(),
                      [&](const ConsensusRegistration::Source& s) { return s.demonstration == d; })) {
        continue;  // registered twice in one demonstration: one vote
      }
      reg.sources.push_back({d, r.frame});
      reg.agreement = static_cast<int>(reg.sources.size());
    }
  }
  for (auto& [block, reg] : by_block) {
    reg.registered = 2 * reg.agreement >= n;
    if (2 * reg.agreement == n) {
      ConsensusQuestion q;
      q.kind = "registration";
      q.block = block;
      q.readings = {"registered", "not registered"};
      q.votes = {reg.agreement, n - reg.agreement};
      q.why = std::to_string(reg.agreement) + " of " + std::to_string(n) +
              " demonstrations registered block " + std::to_string(block) +
              " (shook it), the others did not: is it always relevant?";
      reg.question = static_cast<int>(c.questions.size());
      c.questions.push_back(q);
    }
    if (reg.registered) c.registered.push_back(block);
    c.registrations.push_back(reg);
  }
  *out = std::move(c);
  return Status::Ok();
}

}  // namespace heed
