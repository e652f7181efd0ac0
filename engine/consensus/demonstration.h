#pragma once

#include <set>
#include <string>
#include <vector>

#include "engine/task/task_action.h"
#include "engine/task/task_script.h"

namespace heed {

// One step of a demonstration as a consensus weighs it: the action and the
// evidence behind it (the recogniser's, engine/hammer/hammer.h, or the
// teacher's when a review vouched for it).
struct DemonstrationStep {
  TaskAction action;
  // The recognition's frames (RecognizedAction::begin/end/lead); -1 for a
  // step the teacher inserted.
  int begin_frame = -1;
  int end_frame = -1;
  int lead_frame = -1;
  double confidence = 0;  // eq. (2) peak; 0 for implied and inserted steps
  // How far the model led its runner-up when the action was recorded
  // (RecognizedAction::margin; negative when a place tie-break chose it).
  double margin = 0;
  std::string runner_up;  // the reading that came second, "" when none
  bool implied = false;   // no model led it (RecognizedAction::implied)
  // The recogniser asked the teacher about this step (an action, place or
  // reversal question, engine/hammer/questions.h) and nobody answered.
  bool doubted = false;
  // The teacher confirmed, relabelled or inserted it in a review.
  bool vouched = false;
};

// A recognised demonstration read for a consensus: `heed recognize --json`
// output, a review folder (the draft as the teacher left it, rejected steps
// left out) or a session (its recognition with the edit log replayed).
struct Demonstration {
  std::string file;  // as named on the command line; every refusal names it
  // "recognition", "review" or "session".
  std::string kind;
  // What to open to see its frames again (a review's source, a session
  // folder); "" for a recognition file, which does not say.
  std::string source;
  std::vector<DemonstrationStep> steps;
  // Registered blocks (section III-C) with the frame of the shake (-1 when
  // the teacher registered the block by hand), undone ones left out.
  std::vector<TaskRegistration> registrations;

  // The blocks its steps and registrations name: what tells a
  // demonstration of this task's blocks from one of another desk's.
  std::set<int> Blocks() const;
  std::vector<TaskAction> Actions() const;
};

}  // namespace heed
