#include "app/option_values.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace heed::app {

long long WholeNumberOption(const std::string& option, const std::string& text, long long min_value,
                            long long max_value) {
  std::string range = "from " + std::to_string(min_value);
  if (max_value != std::numeric_limits<long long>::max()) range += " to " + std::to_string(max_value);
  const std::string what = option + ": expected a whole number " + range + ", got '" + text + "'";
  if (text.empty()) throw std::invalid_argument(what);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  // The whole text must be the number: "3x" is not 3.
  if (errno != 0 || end != text.c_str() + text.size() || v < min_value || v > max_value) {
    throw std::invalid_argument(what);
  }
  return v;
}

std::string ArgumentCursor::Value() {
  if (at_ + 1 >= args_.size()) throw std::invalid_argument(args_[at_] + " needs a value");
  return args_[++at_];
}

int UnknownOption(const char* command, const std::string& option) {
  std::fprintf(stderr, "heed %s: unknown option '%s' (see --help)\n", command, option.c_str());
  return 2;
}

}  // namespace heed::app
