#pragma once

#include <string>

namespace heed::app {

// The whole number given to a command-line option. Throws
// std::invalid_argument naming the option and what it got when the text is
// not a whole number in [min_value, max_value] ("--jobs: expected a whole
// number from 1, got 'x'"), so a typo never reads as "stoi".
long long WholeNumberOption(const std::string& option, const std::string& text, long long min_value,
                            long long max_value);

}  // namespace heed::app
