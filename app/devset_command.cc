#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/eval/devset.h"
#include "engine/eval/novel_devset.h"

namespace heed::app {

int RunDevset(const std::vector<std::string>& args) {
  std::string out;
  DevsetOptions options;
  NovelDevsetOptions novel_options;
  bool novel = false;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: heed devset --out DIR [--seed N] [--repetitions N] [--distraction]\n"
          "       heed devset --novel --out DIR [--seed N] [--count N]\n\n"
          "Writes the development set: both tasks of the paper, five demonstrator\n"
          "personas (%s), N repetitions each (default 5), on varied desks with\n"
          "mirrored layouts and untouched extra blocks. Deterministic from --seed\n"
          "(default 2009); resources/devset holds the default set.\n\n"
          "--distraction writes the distraction part instead: the same desks and\n"
          "scripts with bumps of untouched and of task blocks between steps and a\n"
          "bystander's arm crossing the row of blocks (names end in -distract);\n"
          "resources/devset-distraction holds the default one.\n\n"
          "--novel writes random tasks from the six primitives instead: 2-5\n"
          "manipulations on desks of 4-6 blocks (places on either side, carries to\n"
          "free spots, slides, nudges, blocks moved again, references registered\n"
          "by shaking), every persona, mirrored desks, 720p cameras, bumps and\n"
          "bystanders on a third; --count N demonstrations (default 40), split\n"
          "into noveltune-* (odd) and novelcheck-* (even); seed default 2026;\n"
          "resources/devset-novel holds the default one.\n",
          "fast, slow, hesitant, sloppy, careful");
      return 0;
    }
    if (a == "--out") {
      out = in.Value();
    } else if (a == "--seed") {
      options.seed = WholeNumberOption(a, in.Value(), 0, std::numeric_limits<long long>::max() / 100000 - 1);
      novel_options.seed = options.seed;
    } else if (a == "--novel") {
      novel = true;
    } else if (a == "--count") {
      novel_options.count = static_cast<int>(WholeNumberOption(a, in.Value(), 2, 1000));
    } else if (a == "--distraction") {
      options.distraction = true;
    } else if (a == "--repetitions") {
      options.repetitions = static_cast<int>(WholeNumberOption(a, in.Value(), 1, 1000));
    } else {
      std::fprintf(stderr, "heed devset: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "heed devset: --out DIR is required\n");
    return 2;
  }
  if (novel && (options.distraction || options.repetitions != DevsetOptions().repetitions)) {
    std::fprintf(stderr,
                 "heed devset: --novel takes --count and --seed, not --distraction or --repetitions\n");
    return 2;
  }
  const auto set = novel ? GenerateNovelDevset(novel_options) : GenerateDevset(options);
  const Status st = WriteDevset(set, out);
  if (!st.ok()) {
    std::fprintf(stderr, "heed devset: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %zu scenarios to %s\n", set.size(), out.c_str());
  return 0;
}

}  // namespace heed::app
