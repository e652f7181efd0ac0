#pragma once

#include "engine/sim/scenario.h"
#include "engine/task/task_script.h"

namespace heed {

// What a scenario says of its desk before anything moves, as a task
// script's desk: the table's size, its markers, its blocks and their tags,
// no block positions. This is what a person could tell Heed about a real
// desk; where the blocks stand is what Heed perceives
// (PerceivedTaskDesk, engine/task/task_export.h).
TaskDesk DeskDescriptionFromScenario(const Scenario& scenario);

// The simulated desk at the scenario's initial layout: the description
// with every block at its position in the file and the gap of the
// scenario's first place target (else the spec's default, 0.02 m). This is
// scenario truth: Simon's stand-in starts from it (a simulated robot on a
// simulated desk) and tests check against it; a recognised task never
// takes its desk from here.
TaskDesk TaskDeskFromScenario(const Scenario& scenario);

}  // namespace heed
