#pragma once

#include <string>
#include <vector>

namespace heed {

// How a recognized script differs from the one the teacher meant, in the
// terms of the paper's Table I: additional actions (recorded but not meant),
// confusing actions (meant, but recorded with a wrong block or relation) and
// missing actions (meant, not recorded). Counted on the alignment of least
// edits between the two sequences, with a substitution as one confusion.
struct ScriptErrors {
  int additional = 0;
  int confusing = 0;
  int missing = 0;
  int Total() const { return additional + confusing + missing; }
};

ScriptErrors CompareScripts(const std::vector<std::string>& expected,
                            const std::vector<std::string>& recognized);

// Blocks registered by mistake plus blocks whose registration was missed.
int RegistrationErrors(std::vector<int> expected, std::vector<int> recognized);

}  // namespace heed
