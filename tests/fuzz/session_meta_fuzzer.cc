// libFuzzer target: what reads a session's metadata on open
// (SessionReader::Open in engine/session/session.cc: the meta table's
// schema_version, storage, fps, layout (layout_json.cc) and summary).
//
// The input is the meta table as lines `key=value` (the value runs to the
// end of the line); the target writes them into the meta table of an
// otherwise valid, empty session and opens it. Fuzzing the SQLite file's
// bytes would mostly exercise SQLite's own corruption checks, not ours.

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/session/session.h"
#include "engine/session/sqlite_db.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

// An empty session (PNG storage, no frames) to rewrite the meta table of.
const std::string& SessionDir() {
  static heed::fuzz::ScratchDir scratch;
  static const std::string dir = [] {
    const std::string d = scratch.path() + "/session";
    heed::SessionWriterOptions options;
    options.force_png = true;
    heed::SessionWriter writer(options);
    heed::SessionMetadata metadata;
    metadata.source = "fuzz";
    metadata.fps = 30;
    const heed::Status s = writer.Create(d, metadata);
    if (!s.ok()) {
      std::fprintf(stderr, "cannot create the session to fuzz: %s\n", s.message().c_str());
      std::abort();
    }
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& dir = SessionDir();
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    heed::SqliteDb db;
    if (!db.Open(dir + "/" + heed::kSessionDatabaseName, false, false).ok()) std::abort();
    if (!db.Exec("BEGIN; DELETE FROM meta;").ok()) std::abort();
    size_t begin = 0;
    while (begin < text.size()) {
      size_t end = text.find('\n', begin);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(begin, end - begin);
      begin = end + 1;
      const size_t eq = line.find('=');
      if (eq == std::string::npos) continue;
      heed::SqliteStatement st(db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)");
      st.Bind(1, line.substr(0, eq));
      st.Bind(2, line.substr(eq + 1));
      (void)st.Run();
    }
    if (!db.Exec("COMMIT;").ok()) std::abort();
  }
  heed::SessionReader reader;
  const heed::Status s = reader.Open(dir);
  heed::fuzz::RequireMessageOnError(s, "SessionReader::Open");
  return 0;
}
