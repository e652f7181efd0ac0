#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/sim/scenario.h"
#include "engine/task/task_script.h"

namespace heed {

// Tunables of Simon's stand-in: how it carries out the primitives.
struct SimonWorldOptions {
  // Height a moveUp raises the held block's bottom above the table (m,
  // default 0.10, the lift of the shared examples): clear of every block on
  // the desk, so a carry in the air passes over them.
  double lift_height_m = 0.10;
  // How far a moveLeft/moveRight carries the block when no place of the same
  // block follows in the same carry, i.e. the step says only a direction
  // (m, default 0.10). Absolute moves do not generalise: the task script
  // records no distance, so this is a nominal one.
  double carry_step_m = 0.10;
  // Two blocks' footprints may overlap by up to this much along x and along
  // y before a spot counts as occupied (m, default 0.012): a gripper setting
  // a block down a centimetre into a neighbour's footprint nudges it, as the
  // teacher's hand did in the first shared example (block 4 set down 1 cm
  // into block 2).
  double overlap_tolerance_m = 0.012;

  bool Check(std::string* error) const;
};

// One block of Simon's desk model (centre in the table frame, metres).
struct SimonBlock {
  int id = -1;
  double size_m = 0;
  double x_m = 0, y_m = 0, z_m = 0;  // z of the centre; size/2 when resting on the table
};

// Simon's model of the desk and of its gripper, and the primitives (paper,
// section III-B.1) carried out with the physical meaning the forward models
// (engine/hammer/forward_models.h) give them:
//   moveUp(b)        grasp b (releasing a block the hand set down) and raise it
//                    lift_height_m off the table;
//   moveLeft/Right(b) carry the raised b along -x/+x: to the spot of the place
//                    that ends this carry when one follows, else carry_step_m;
//   moveDown(b)      lower the held b onto the table where it is (the hand
//                    keeps it until the next grasp or place);
//   placeLeftOf/RightOf(a, r) set the held a down beside r, one half-width of
//                    each plus the desk's gap along x, at r's y, and release it.
// A step that cannot be done is refused with a reason and changes nothing:
// an unknown block, a block not held, a spot occupied or off the table.
class SimonWorld {
 public:
  // Throws std::invalid_argument when the options do not Check or the desk
  // has a block without a position.
  SimonWorld(const TaskDesk& desk, SimonWorldOptions options = {});

  // Carries out step `index` (0-based) of `steps`; the steps after it are
  // read only to find where a carry ends (the place that follows it).
  Status Step(const std::vector<TaskAction>& steps, size_t index);
  // Ends a task: the hand lets go of a block it set down. Refused while a
  // block is still in the air.
  Status Finish();

  // The desk now, in the task script's desk format (positions updated).
  TaskDesk Desk() const;
  const std::vector<SimonBlock>& blocks() const { return blocks_; }
  const SimonBlock* FindBlock(int id) const;
  int held_block() const { return held_; }
  bool raised() const { return raised_; }

 private:
  SimonBlock* Find(int id);
  // The first block other than `self` whose footprint at (x, y) overlaps by
  // more than the tolerance, or nullptr.
  const SimonBlock* Occupant(int self, double x_m, double y_m, double size_m) const;
  Status OnTable(const SimonBlock& b, double x_m, double y_m) const;
  Status Spot(const TaskAction& place, double* x_m, double* y_m) const;

  TaskDesk desk_;
  SimonWorldOptions options_;
  std::vector<SimonBlock> blocks_;
  int held_ = -1;
  bool raised_ = false;
};

// Whether Simon can start from `desk`: every block has a position and a
// finite positive size, ids are unique, every block stands wholly on the
// table, and no two footprints overlap by more than the options' tolerance
// (the rule a moveDown or place is refused by). A desk that breaks one is
// not a desk a robot can stand in front of; the reason names the block(s).
Status CheckSimonDesk(const TaskDesk& desk, const SimonWorldOptions& options);

// A dry run: carries the whole task out on a copy of the world. `status`
// says why the task cannot be done; `failed_step` is the 1-based step that
// failed (0 when the task can be done).
struct DryRunResult {
  Status status;
  int failed_step = 0;
};
DryRunResult DryRun(const SimonWorld& world, const std::vector<TaskAction>& steps);

// A scenario's desk for Simon to start from: the initial layout (block
// positions as the file gives them), or the final one (where the
// demonstrator's motion leaves the blocks at the end of the script).
TaskDesk SimonDeskFromScenario(const Scenario& scenario, bool final_layout);

}  // namespace heed
