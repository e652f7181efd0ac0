#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/eval/devset.h"

namespace heed::app {

int RunDevset(const std::vector<std::string>& args) {
  std::string out;
  DevsetOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: heed devset --out DIR [--seed N] [--repetitions N] [--distraction]\n\n"
          "Writes the development set: both tasks of the paper, five demonstrator\n"
          "personas (%s), N repetitions each (default 5), on varied desks with\n"
          "mirrored layouts and untouched extra blocks. Deterministic from --seed\n"
          "(default 2009); resources/devset holds the default set.\n\n"
          "--distraction writes the distraction part instead: the same desks and\n"
          "scripts with bumps of untouched and of task blocks between steps and a\n"
          "bystander's arm crossing the row of blocks (names end in -distract);\n"
          "resources/devset-distraction holds the default one.\n",
          "fast, slow, hesitant, sloppy, careful");
      return 0;
    }
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--out") {
      out = value();
    } else if (a == "--seed") {
      options.seed = WholeNumberOption(a, value(), 0, std::numeric_limits<long long>::max());
    } else if (a == "--distraction") {
      options.distraction = true;
    } else if (a == "--repetitions") {
      options.repetitions = static_cast<int>(WholeNumberOption(a, value(), 1, 1000));
    } else {
      std::fprintf(stderr, "heed devset: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "heed devset: --out DIR is required\n");
    return 2;
  }
  const auto set = GenerateDevset(options);
  const Status st = WriteDevset(set, out);
  if (!st.ok()) {
    std::fprintf(stderr, "heed devset: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %zu scenarios to %s\n", set.size(), out.c_str());
  return 0;
}

}  // namespace heed::app
