// `heed export-csv`: a session's per-frame traces as CSV for PlotJuggler.

#include <cstdio>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/core/atomic_file.h"
#include "engine/session/session.h"
#include "engine/session/session_csv.h"

namespace heed::app {

int RunExportCsv(const std::vector<std::string>& args) {
  std::string dir, out_path;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: heed export-csv DIR --out FILE\n\n"
          "Writes the session DIR's per-frame traces as CSV that PlotJuggler opens\n"
          "as it is: \"time\" (seconds) first, then one column per series:\n"
          "trv/<block>, stimulus/<block>, relevant/<block>, block/<id>/x|y|z (m),\n"
          "confidence/<model> (a model's comma written ';'). Empty cell: no value.\n");
      return 0;
    } else if (a == "--out") {
      out_path = in.Value();
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("export-csv", a);
    } else if (dir.empty()) {
      dir = a;
    } else {
      std::fprintf(stderr, "heed export-csv: more than one DIR ('%s' and '%s')\n", dir.c_str(), a.c_str());
      return 2;
    }
  }
  if (dir.empty() || out_path.empty()) {
    std::fprintf(stderr, "heed export-csv: needs DIR and --out FILE (see --help)\n");
    return 2;
  }
  SessionReader reader;
  if (Status s = reader.Open(dir); !s.ok()) {
    std::fprintf(stderr, "heed export-csv: %s\n", s.message().c_str());
    return 1;
  }
  std::string csv;
  if (Status s = SessionToCsv(reader, &csv); !s.ok()) {
    std::fprintf(stderr, "heed export-csv: %s\n", s.message().c_str());
    return 1;
  }
  if (Status s = WriteFileAtomically(out_path, csv); !s.ok()) {
    std::fprintf(stderr, "heed export-csv: %s\n", s.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace heed::app
