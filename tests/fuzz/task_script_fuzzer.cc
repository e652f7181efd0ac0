// libFuzzer target: the task-script reader (engine/task/task_script.cc),
// both its forms (heed-task/1 JSON and the text form). A script the reader
// accepts must also survive being written and read again.

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/task/task_script.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const heed::TaskScriptResult j = heed::ParseTaskScriptJson(text, "fuzz.json");
  heed::fuzz::RequireMessageOnError(j.status, "ParseTaskScriptJson");
  const heed::TaskScriptResult t = heed::ParseTaskScriptText(text, "fuzz.txt");
  heed::fuzz::RequireMessageOnError(t.status, "ParseTaskScriptText");
  // Round trip: what was accepted, written out, must be read back (a task the
  // station approved must load on the robot side).
  if (j.status.ok()) {
    const heed::TaskScriptResult again =
        heed::ParseTaskScriptJson(heed::TaskScriptToJson(j.task), "again.json");
    if (!again.status.ok()) {
      std::fprintf(stderr, "accepted JSON script does not read back: %s\n", again.status.message().c_str());
      std::abort();
    }
  }
  if (t.status.ok()) {
    const heed::TaskScriptResult again =
        heed::ParseTaskScriptText(heed::TaskScriptToText(t.task), "again.txt");
    if (!again.status.ok()) {
      std::fprintf(stderr, "accepted text script does not read back: %s\n", again.status.message().c_str());
      std::abort();
    }
    // A text script read in can be saved as JSON (heed-task/1) without an
    // exception (nlohmann_json throws on strings that are not UTF-8).
    (void)heed::TaskScriptToJson(t.task);
  }
  heed::TaskDesk desk;
  heed::fuzz::RequireMessageOnError(heed::ParseTaskDeskJson(text, "fuzz.json", &desk), "ParseTaskDeskJson");
  return 0;
}
