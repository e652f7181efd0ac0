#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/command.h"

namespace {

void PrintUsage() {
  std::printf(
      "heed - a teaching station for robot learning from demonstration\n\n"
      "usage: heed <command> [arguments]\n\ncommands:\n");
  for (const auto& c : heed::app::Commands()) {
    std::printf("  %-10s %s\n", c.name, c.summary);
  }
  std::printf("\n'heed <command> --help' describes one command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    PrintUsage();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : heed::app::Commands()) {
    if (name == c.name) {
      try {
        return c.run(args);
      } catch (const std::invalid_argument& e) {
        // An option without its value or out of its range (ArgumentCursor,
        // WholeNumberOption, an options struct's Check): a usage error.
        std::fprintf(stderr, "heed %s: %s\n", c.name, e.what());
        return 2;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "heed %s: %s\n", c.name, e.what());
        return 1;
      }
    }
  }
  std::fprintf(stderr, "heed: unknown command '%s' (see 'heed --help')\n", name.c_str());
  return 2;
}
