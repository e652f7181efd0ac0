#pragma once

#include "engine/perception/desk_layout.h"
#include "engine/sim/scenario.h"

namespace heed {

// The desk layout a scenario file describes: its table markers, its blocks
// with their tags and its cameras' intrinsics, which is what a person tells
// Heed about a real desk in a desk layout file (docs/desk-layout.md).
// Nothing of the scenario's truth (camera poses, block positions, the
// script) goes into it.
DeskLayout DeskLayoutFromScenario(const Scenario& scenario);

}  // namespace heed
