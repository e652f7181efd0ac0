#pragma once

#include <string>

#include "engine/consensus/consensus.h"
#include "engine/core/status.h"

namespace heed {

// The format tag of `heed consensus --json` output (docs/consensus.md).
inline constexpr char kConsensusFormat[] = "heed-consensus/1";

// {"format":"heed-consensus/1","demonstrations":[{"file","kind","source","steps"}],
//  "script":["moveUp(1)",...],"registered":[4],
//  "steps":[{"action":"moveUp(1)","agreement":2,"of":3,"question":-1,
//            "sources":[{"demonstration":0,"step":0,"action":"moveUp(1)","confidence":57,
//                        "margin":41,"weight":1,"frames":{"begin":..,"end":..,"lead":..}}],
//            "others":[{"demonstration":2,"step":-1,"action":null}]}],
//  "outvoted":[{"before_step":3,"sources":[...]}],
//  "registrations":[{"block":4,"registered":true,"agreement":3,"of":3,"question":-1,
//                    "sources":[{"demonstration":0,"frame":30}]}],
//  "questions":[{"kind":"split","step":4,"readings":[...],"votes":[1,1],"why":"..."}]}
std::string ConsensusToJson(const Consensus& consensus);

// For a person: each step with its agreement and the question beside it,
// the registrations, the outvoted actions and the demonstrations:
//   "  5  placeRightOf(1,4)   2 of 3   (demonstration 3: placeLeftOf(1,3))"
std::string ConsensusToText(const Consensus& consensus);

// Reads what ConsensusToJson wrote. Refusals read "<source>: <JSON path>:
// <reason>", e.g. "c.json: steps[2].agreement: expected 0..3, got 5".
Status ParseConsensusJson(const std::string& text, const std::string& source, Consensus* consensus);

}  // namespace heed
