#pragma once

#include <string>
#include <vector>

#include "engine/task/task_action.h"

namespace heed {

// What it costs to read one demonstration's action against another's in
// the same place of the task (docs/consensus.md, "Alignment"). 0 is the
// same action; an unrelated pair costs `unrelated`; every field is in
// units of one wholly unrelated pair. A substitution is chosen over a pair
// of gaps when it costs less than 2 * gap, so the costs below decide which
// differences are read as one step read two ways (a question between two
// readings) and which as a step one demonstration has and the other lacks.
struct AlignmentCosts {
  // An action against nothing: a step one demonstration has and another
  // lacks (an extra hesitation move, a lost place). Default 0.45: two gaps
  // (0.9) cost less than an unrelated pair, more than any related one.
  double gap = 0.45;
  // The same primitive with another block (moveUp(1) / moveUp(3),
  // placeRightOf(1,4) / placeRightOf(3,4)): the teacher's hand did the same
  // thing, tracking or relevance took the wrong block. Default 0.5.
  double other_block = 0.5;
  // Two places of the same block beside different references
  // (placeRightOf(1,4) / placeLeftOf(1,3) / placeRightOf(1,3)): the same
  // set-down read against two neighbours, the tie of Fig. 5(d). Default 0.4.
  double other_reference = 0.4;
  // Two places of the same block on the two sides of the same reference
  // (placeRightOf(1,4) / placeLeftOf(1,4)): the same set-down, opposite
  // spots. Default 0.6.
  double other_side = 0.6;
  // Two moves of the same block in opposite directions (moveLeft(1) /
  // moveRight(1), moveUp / moveDown). Default 0.7.
  double opposite_direction = 0.7;
  // Two moves of the same block along different axes (moveUp(1) /
  // moveLeft(1)): a diagonal motion read two ways. Default 0.8.
  double other_direction = 0.8;
  // Anything else (a move against a place, different blocks and
  // primitives). Default 1.
  double unrelated = 1.0;

  bool Check(std::string* error) const;
};

// The cost of reading `a` and `b` in the same place (0 when equal).
double SubstitutionCost(const TaskAction& a, const TaskAction& b, const AlignmentCosts& costs);

// A multiple alignment of several demonstrations' action sequences:
// columns in task order; each column has one entry per sequence, the index
// of that sequence's action read there or -1 (it has none there). Every
// action of every sequence is in exactly one column, in its own order.
struct MultipleAlignment {
  std::vector<std::vector<int>> columns;
  // The sequence the others were aligned to first (least total distance).
  int center = -1;
  // Sum over columns of the costs of every pair of sequences (gap against
  // gap costs 0): what the alignment minimises.
  double sum_of_pairs = 0;
};

// The edit distance of two sequences under `costs` (substitutions and
// gaps, a pairwise global alignment).
double AlignmentDistance(const std::vector<TaskAction>& a, const std::vector<TaskAction>& b,
                         const AlignmentCosts& costs);

// Aligns the sequences progressively (Feng-Doolittle style): the centre
// sequence (least summed distance to the others) first, then each other in
// order of its distance to the centre, each against the profile of those
// aligned so far (the mean cost over the profile's sequences); then each
// sequence in turn is taken out and aligned again to the rest while that
// lowers the sum of pairs. Deterministic: ties go to the earlier sequence
// and, in the dynamic programme, to a substitution, then to a gap in the
// new sequence. Throws std::invalid_argument on invalid costs.
MultipleAlignment AlignSequences(const std::vector<std::vector<TaskAction>>& sequences,
                                 const AlignmentCosts& costs = {});

}  // namespace heed
