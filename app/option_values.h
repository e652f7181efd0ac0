#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace heed::app {

// The whole number given to a command-line option. Throws
// std::invalid_argument naming the option and what it got when the text is
// not a whole number in [min_value, max_value] ("--jobs: expected a whole
// number from 1, got 'x'"), so a typo never reads as "stoi".
long long WholeNumberOption(const std::string& option, const std::string& text, long long min_value,
                            long long max_value);

// Walks a command's arguments in order: `for (ArgumentCursor in(args);
// in.Next();)`, the current one in arg(), and Value() takes the next one as
// the current option's value.
class ArgumentCursor {
 public:
  explicit ArgumentCursor(const std::vector<std::string>& args) : args_(args) {}
  bool Next() { return ++at_ < args_.size(); }
  const std::string& arg() const { return args_[at_]; }
  // Throws std::invalid_argument ("--json needs a value") when the current
  // option is the last argument: a usage error (exit status 2).
  std::string Value();

 private:
  const std::vector<std::string>& args_;
  size_t at_ = static_cast<size_t>(-1);  // before the first; Next() moves to 0
};

// Prints "heed COMMAND: unknown option 'OPTION' (see --help)" and returns the
// usage exit status, 2.
int UnknownOption(const char* command, const std::string& option);

}  // namespace heed::app
