#include "engine/scenario_bridge/task_desk_from_scenario.h"

#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/task/task_export.h"

namespace heed {

TaskDesk DeskDescriptionFromScenario(const Scenario& scenario) {
  TaskDesk desk = TaskDeskFromLayout(DeskLayoutFromScenario(scenario));
  desk.table_width_m = scenario.table.size_m.x();
  desk.table_depth_m = scenario.table.size_m.y();
  return desk;
}

TaskDesk TaskDeskFromScenario(const Scenario& scenario) {
  TaskDesk desk = DeskDescriptionFromScenario(scenario);
  for (DeskBlock& b : desk.blocks) {
    const BlockSpec* spec = scenario.FindBlock(b.id);
    if (!spec) continue;
    b.has_position = true;
    b.x_m = spec->position.x();
    b.y_m = spec->position.y();
  }
  // The gap a place leaves is the scenario's: the first place target's gap,
  // else the spec's default (0.02 m).
  for (const StepSpec& s : scenario.script) {
    if ((s.kind == StepSpec::Kind::kCarry || s.kind == StepSpec::Kind::kSlide) &&
        s.target.kind != TargetSpec::Kind::kTo) {
      desk.gap_m = s.target.gap_m;
      break;
    }
  }
  return desk;
}

}  // namespace heed
