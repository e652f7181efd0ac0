#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sight_monitor.h"

namespace heed {

// The result of `heed recognize --json`:
// {"script": ["moveUp(1)", ...], "actions": [{"name": "moveUp", "args": [1],
//  "begin": 12, "end": 40, "lead": 20, "confidence": 57, "conf_ratio": 1.6,
//  "runner_up": "moveLeft(1)", "margin": 41, "implied": false}, ...],
//  "registered": [4], "registrations": [{"block": 4, "frame": 30, "t": 1.0}],
//  "frames": 787, "questions": [{"kind": "place", "frames": [400, 460],
//  "step": 6, "readings": ["placeRightOf(1,4)", "placeLeftOf(1,3)"],
//  "why": "..."}], "desks": {"start": [{"block": 1, "frame": 0,
//  "position": [x, y, z]}, ...], "end": [...]}} (questions:
//  engine/hammer/questions.h; desks: RecognitionSummary::start_desk and
//  end_desk, engine/perception/perceived_desk_json.h)
nlohmann::json RecognitionSummaryToJson(const RecognitionSummary& summary);

// What the recognition could not see (engine/pipeline/sight_monitor.h),
// added to that object: "tracked": false when nothing could be tracked, and
// "warnings": ["no table pose since frame 0 (2.0 s): ...", ...].
void AddSightToJson(const SightMonitor& sight, nlohmann::json* json);

// One action as `heed run` and `heed recognize` print it, with its own
// frames (not the frame the lagged recogniser recorded it at) and what a
// teacher can judge the reading by:
//   "frames 120-180 (lead 150)  confidence 57, 41 ahead of moveLeft(1)"
//   "frames 300-320 (lead 330)  implied (no model led it; ...)"
std::string DescribeAction(const RecognizedAction& action);

// One question as `heed recognize` prints it:
//   "place question, frames 400-460, step 7: ...; readings: placeRightOf(1,4) placeLeftOf(1,3)"
// (steps counted from 1, as the script is printed).
std::string DescribeQuestion(const Question& question);

}  // namespace heed
