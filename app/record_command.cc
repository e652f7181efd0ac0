// `heed record`: runs the pipeline over any source (as `heed recognize`
// takes them, live cameras included) and records everything into a
// session folder (docs/session-format.md).

#include <cstdio>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "app/source_spec.h"
#include "engine/pipeline/pipeline.h"
#include "engine/session/session.h"
#include "engine/session/session_recording.h"

namespace heed::app {
namespace {

void PrintRecordHelp() {
  std::printf(
      "usage: heed record SOURCE --session DIR [options]\n\n"
      "Records a demonstration into the session folder DIR while the pipeline\n"
      "runs: both camera streams losslessly (FFV1/Matroska, or PNG frames where\n"
      "this build cannot write FFV1 exactly) and an SQLite database with every\n"
      "frame's stages (tags, blocks, saliency, TRV, relevant set, HAMMER's\n"
      "confidences), the recognised actions and registrations. Committed in\n"
      "batches of at most one second: a crash loses at most the last second.\n"
      "A live camera that stops delivering is said on stderr and stored as a\n"
      "gap while recording goes on with the other; pairs whose two capture\n"
      "times are more than 20 ms apart are flagged (both counted at the end).\n\n"
      "%s\n"
      "options:\n"
      "  --session DIR          the new session folder (required; must not hold one)\n"
      "  --ablate X             run with a mechanism off: trv or registration\n"
      "  --png                  store PNG frames even where FFV1 works\n"
      "  --quiet                no progress on stderr\n",
      kSourceHelp);
}

}  // namespace

int RunRecord(const std::vector<std::string>& args) {
  SourceArguments source_args;
  std::string session_dir, ablation;
  bool quiet = false;
  SessionWriterOptions writer_options;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintRecordHelp();
      return 0;
    } else if (a == "--session") {
      session_dir = in.Value();
    } else if (a == "--ablate") {
      ablation = in.Value();
    } else if (std::string* field = SourceOptionField(a, &source_args)) {
      *field = in.Value();
    } else if (a == "--png") {
      writer_options.force_png = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("record", a);
    } else if (source_args.spec.empty()) {
      source_args.spec = a;
    } else {
      std::fprintf(stderr, "heed record: more than one SOURCE ('%s' and '%s')\n", source_args.spec.c_str(),
                   a.c_str());
      return 2;
    }
  }
  if (source_args.spec.empty() || session_dir.empty()) {
    std::fprintf(stderr, "heed record: needs SOURCE and --session DIR (see --help)\n");
    return 2;
  }
  PipelineOptions check;
  if (!ApplyAblation(ablation, &check)) {
    std::fprintf(stderr, "heed record: unknown ablation '%s' (%s)\n", ablation.c_str(), kAblationNames);
    return 2;
  }
  OpenedSource opened;
  bool usage_error = false;
  if (Status s = OpenSource(source_args, &opened, &usage_error); !s.ok()) {
    std::fprintf(stderr, "heed record: %s\n", s.message().c_str());
    return usage_error ? 2 : 1;
  }
  SessionMetadata metadata;
  metadata.source = opened.source->description();
  metadata.fps = opened.source->fps();
  metadata.layout = opened.layout;
  metadata.ablation = ablation;
  SessionWriter writer(writer_options);
  if (Status s = writer.Create(session_dir, metadata); !s.ok()) {
    std::fprintf(stderr, "heed record: %s\n", s.message().c_str());
    return 1;
  }
  if (!quiet) {
    std::fprintf(stderr, "heed record: %s, frames as %s%s%s\n", session_dir.c_str(),
                 FrameStorageName(writer.storage()), writer.storage_note().empty() ? "" : ": ",
                 writer.storage_note().c_str());
  }
  const int total = opened.source->frame_count();
  RecognitionSummary summary;
  const Status s = RecordSession(
      opened.source.get(), metadata, &writer, &summary,
      [&](const FrameResult& r, const SessionWriter& w) {
        if (!quiet && r.frame % 100 == 0) {
          std::fprintf(stderr, "heed record: frame %d of %d (%d committed)\n", r.frame, total,
                       w.frames_committed());
        }
        return true;
      },
      [&](const std::string& line) {
        // Always said, --quiet or not: a camera
        // gap is the lab's data going missing.
        std::fprintf(stderr, "heed record: %s\n", line.c_str());
      });
  if (!s.ok()) {
    std::fprintf(stderr, "heed record: %s; %d frames committed in %s stay readable\n", s.message().c_str(),
                 writer.frames_committed(), session_dir.c_str());
    return 1;
  }
  if (!quiet) {
    std::fprintf(stderr, "heed record: %d frames into %s (%d with a camera gap, %d unsynced):",
                 writer.frames_committed(), session_dir.c_str(), writer.gap_frames(),
                 writer.unsynced_frames());
    for (const auto& step : summary.script) std::fprintf(stderr, " %s", step.c_str());
    std::fprintf(stderr, "\n");
  }
  return 0;
}

}  // namespace heed::app
