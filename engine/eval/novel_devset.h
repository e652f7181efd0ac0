#pragma once

#include <string>
#include <vector>

#include "engine/eval/devset.h"

namespace heed {

// The novel development set: tasks nobody wrote by hand, drawn at random
// from the six primitives on random desks, so that a rule checked on it is
// checked on every kind of motion the scenario format allows, not on the
// paper's two tasks. Each demonstration has 2-5 manipulations of blocks of
// a desk of 4-6: carries that place a block on either side of another,
// carries to free spots, slides along the table (to a spot or beside a
// block), nudges after a set-down, a block moved again after it was
// placed, and references registered by shaking that the task never moves.
// Every persona, mirrored desks, 720p cameras, and bumps and bystanders on
// a third of them. The expected actions are written from the script by the
// rule of shared/spec/scenario.md, never from a run.
//
// The set is split once, by position: odd demonstrations are named
// "noveltune-..." (the part a change may be tuned on) and even ones
// "novelcheck-..." (the part that checks it); `heed eval` reports the two
// as separate rows of Table I.
struct NovelDevsetOptions {
  // Base seed; every demonstration's own seed derives from it.
  long long seed = 2026;
  // Demonstrations in all (both parts).
  int count = 40;
  bool Check(std::string* error) const;
};

// Throws std::runtime_error if a desk cannot be drawn (a generator bug, the
// retries make it practically impossible).
std::vector<DevsetScenario> GenerateNovelDevset(const NovelDevsetOptions& options);

}  // namespace heed
