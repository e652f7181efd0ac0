#pragma once

#include <string>
#include <vector>

#include "engine/consensus/action_alignment.h"
#include "engine/consensus/demonstration.h"
#include "engine/core/status.h"
#include "engine/task/task_action.h"

namespace heed {

// How several demonstrations of one task are aligned and voted on
// (docs/consensus.md).
struct ConsensusOptions {
  // The alignment's substitution and gap costs.
  AlignmentCosts costs;
  // A reading counts fully in a vote (weight 1) when its model led the
  // runner-up by at least this fraction of its own eq. (2) peak confidence
  // (DemonstrationStep::margin / confidence); a smaller lead weighs
  // linearly less, down to doubted_weight at no lead. Default 0.5.
  double full_lead_fraction = 0.5;
  // The weight of a reading its recogniser doubted: asked about
  // (DemonstrationStep::doubted), implied (no model led it) or with no lead
  // at all. A step the teacher vouched for weighs 1. In (0, 1], default 0.5.
  double doubted_weight = 0.5;
  // Refuse a demonstration fewer than this fraction of whose blocks
  // (actions and registrations) any other demonstration names: a
  // recognition of another desk's blocks (docs/consensus.md, "Refusals").
  // In (0, 1], default 0.5.
  double min_shared_blocks = 0.5;

  bool Check(std::string* error) const;
};

// One demonstration's part in a consensus step.
struct ConsensusSource {
  int demonstration = -1;  // index into Consensus::demonstrations
  // Index into that demonstration's steps; -1 when it has no step here.
  int step = -1;
  TaskAction action;  // its reading here (empty name when step is -1)
  int begin_frame = -1;
  int end_frame = -1;
  int lead_frame = -1;
  double confidence = 0;
  double margin = 0;
  double weight = 0;  // in the vote (ConsensusOptions); 0 for no step
};

// One step of the consensus script.
struct ConsensusStep {
  TaskAction action;
  // Demonstrations that read exactly this action here, of all of them.
  int agreement = 0;
  int of = 0;
  // Those that read it (demonstration order) ...
  std::vector<ConsensusSource> sources;
  // ... and those that read something else here or nothing (step -1).
  std::vector<ConsensusSource> others;
  // The question about this step (index into Consensus::questions), or -1.
  int question = -1;
};

// Actions a minority of the demonstrations had where the others had
// nothing, left out of the script.
struct OutvotedColumn {
  // The consensus step they came before (steps.size(): after the last).
  int before_step = 0;
  std::vector<ConsensusSource> sources;
};

// A block registered (section III-C) by some of the demonstrations.
struct ConsensusRegistration {
  int block = -1;
  bool registered = false;  // the vote's outcome
  int agreement = 0;        // demonstrations that registered it
  int of = 0;
  struct Source {
    int demonstration = -1;
    int frame = -1;  // of the shake, -1 when registered by hand
  };
  std::vector<Source> sources;
  int question = -1;  // index into Consensus::questions, or -1
};

// Where the vote is split or close: the script keeps the first reading
// until the teacher answers.
struct ConsensusQuestion {
  // "split": no reading of the step has a majority of the demonstrations;
  // "presence": as many demonstrations have the step as lack it;
  // "close": a majority reads it, but the others' readings weigh as much
  //   (ConsensusOptions::doubted_weight);
  // "registration": as many registered the block as did not.
  std::string kind;
  int step = -1;   // the consensus step concerned, or -1
  int block = -1;  // the block of a registration question, or -1
  // The answers, the script's reading first: actions ("placeRightOf(1,4)"),
  // kNoStep, or "registered" / "not registered".
  std::vector<std::string> readings;
  std::vector<int> votes;  // demonstrations per reading
  std::string why;
};

// The reading "this step is not part of the task".
inline constexpr char kNoStep[] = "none";

// What a consensus names a demonstration by.
struct DemonstrationInfo {
  std::string file;
  std::string kind;
  std::string source;
  int steps = 0;
};

struct Consensus {
  std::vector<DemonstrationInfo> demonstrations;
  std::vector<ConsensusStep> steps;
  std::vector<OutvotedColumn> outvoted;
  std::vector<int> registered;                       // sorted
  std::vector<ConsensusRegistration> registrations;  // every block any demonstration registered, sorted
  std::vector<ConsensusQuestion> questions;          // steps' in step order, then registrations'

  // The script in the paper's notation ("moveUp(1)", ...).
  std::vector<std::string> Script() const;
};

// The weight a step's reading carries in the vote.
double ReadingWeight(const DemonstrationStep& step, const ConsensusOptions& options);

// Aligns the demonstrations' actions (AlignSequences) and votes on every
// column and every registration (docs/consensus.md, "The vote"):
// - a column is a step when more than half the demonstrations have an
//   action there; as many as lack it: a step and a "presence" question;
//   fewer: left out (Consensus::outvoted);
// - the step is the reading most demonstrations agree on (then the
//   heavier summed weight, then the earlier demonstration); a reading
//   without a majority of all demonstrations gives a "split" question, a
//   majority whose summed weight does not exceed another reading's a
//   "close" one;
// - a block is registered when more than half the demonstrations
//   registered it; exactly half: registered, and a "registration" question.
// Refused, naming the file: fewer than two demonstrations, one without any
// step, and one of another desk's blocks (ConsensusOptions::
// min_shared_blocks).
Status BuildConsensus(const std::vector<Demonstration>& demonstrations, const ConsensusOptions& options,
                      Consensus* consensus);

}  // namespace heed
