// `heed recognize`: the whole pipeline (perception, saliency, relevance,
// HAMMER) from a frame source to the recognised task as JSON.

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/command_list.h"
#include "app/option_values.h"
#include "app/source_spec.h"
#include "engine/perception/world_state_json.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/pipeline/session_trace.h"

namespace heed::app {
namespace {

void PrintRecognizeHelp() {
  std::printf(
      "usage: heed recognize SOURCE --json OUT [options]\n\n"
      "Recognises the demonstration in SOURCE from its pixels: blocks tracked from\n"
      "their AprilTags, motion saliency and Task Relevance Values (eq. 1),\n"
      "registration by shaking, HAMMER's inverse/forward models (eq. 2-3). Writes\n"
      "  {\"script\": [\"moveUp(1)\", ...], \"actions\": [{\"name\": \"moveUp\", \"args\": [1],\n"
      "   \"begin\": 12, \"end\": 40, \"lead\": 20, \"confidence\": 57, \"conf_ratio\": 1.6,\n"
      "   \"runner_up\": \"moveLeft(1)\", \"margin\": 41, \"implied\": false}],\n"
      "  \"registered\": [4]}\n"
      "(begin, end, lead: the action's own frames; runner_up: the best other model\n"
      "of the block at the action's peak, margin: how far ahead it was, negative\n"
      "when the place tie-break chose a lower reading; implied: a lift or lowering\n"
      "no model led, added because the block was carried in the air after or\n"
      "before it; its confidence is 0), and \"tracked\" and \"warnings\": what it could\n"
      "not see (no table pose for 2 s, a calibration that does not fit the frames,\n"
      "a camera dropped from fusion, a video file without timestamps or shorter\n"
      "than the other), also printed on stderr as it happens; a source that fails\n"
      "mid-way (a file cut short, a camera gone) leaves what was recognised up to\n"
      "there, with \"ended_early\": the reason\n\n"
      "%s\n"
      "options:\n"
      "  --json OUT             output file (required)\n"
      "  --trace FILE           also write every frame's stages (tracked blocks,\n"
      "                         relevance, HAMMER confidences) as JSON\n"
      "  --ablate X             run with a mechanism off: trv, registration,\n"
      "                         trv-persist, trv-knock, gate or impulse (heed eval --help)\n"
      "  --quiet                no progress on stderr (warnings still)\n\n"
      "Exit status: 0 recognised, 4 nothing could be tracked (no table pose or no\n"
      "block seen in any frame; OUT is written with \"tracked\": false), 1 error\n"
      "(OUT is written only with \"ended_early\", over the frames read), 2 usage.\n",
      kSourceHelp);
}

}  // namespace

int RunRecognize(const std::vector<std::string>& args) {
  SourceArguments source_args;
  std::string json_path, trace_path, ablation;
  bool quiet = false;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintRecognizeHelp();
      return 0;
    } else if (a == "--json") {
      json_path = in.Value();
    } else if (a == "--trace") {
      trace_path = in.Value();
    } else if (a == "--ablate") {
      ablation = in.Value();
    } else if (std::string* field = SourceOptionField(a, &source_args)) {
      *field = in.Value();
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("recognize", a);
    } else if (source_args.spec.empty()) {
      source_args.spec = a;
    } else {
      std::fprintf(stderr, "heed recognize: more than one SOURCE ('%s' and '%s')\n", source_args.spec.c_str(),
                   a.c_str());
      return 2;
    }
  }
  if (source_args.spec.empty() || json_path.empty()) {
    std::fprintf(stderr, "heed recognize: needs SOURCE and --json OUT (see --help)\n");
    return 2;
  }
  PipelineOptions options;
  options.keep_saliency = false;
  if (!ApplyAblation(ablation, &options)) {
    std::fprintf(stderr, "heed recognize: unknown ablation '%s' (%s)\n", ablation.c_str(), kAblationNames);
    return 2;
  }
  OpenedSource opened;
  bool usage_error = false;
  if (Status s = OpenSource(source_args, &opened, &usage_error); !s.ok()) {
    std::fprintf(stderr, "heed recognize: %s\n", s.message().c_str());
    return usage_error ? 2 : 1;
  }
  std::vector<nlohmann::json> trace;
  const int total = opened.source->frame_count();
  SightMonitor sight(opened.layout);
  size_t warned = 0;
  size_t source_warned = 0;
  const auto print_warnings = [&] {
    const std::vector<std::string> from_source = opened.source->warnings();
    for (; source_warned < from_source.size(); ++source_warned) {
      std::fprintf(stderr, "heed recognize: warning: %s\n", from_source[source_warned].c_str());
    }
    for (; warned < sight.warnings().size(); ++warned) {
      std::fprintf(stderr, "heed recognize: warning: %s\n", sight.warnings()[warned].c_str());
    }
  };
  print_warnings();
  const SourceRecognition recognition = RecognizeSource(
      opened.source.get(), opened.layout, options,
      [&](const FrameResult& r) {
        print_warnings();
        if (!trace_path.empty()) trace.push_back(FrameResultToTraceJson(r));
        if (!quiet) {
          // Labelled with the action's own frames: the lagged recogniser
          // records it about gap_bridge.lag_frames after it happened.
          for (const auto& a : r.hammer.recorded) {
            std::fprintf(stderr, "heed recognize: %s  %s\n", a.ToString().c_str(), DescribeAction(a).c_str());
          }
          if (r.frame % 100 == 0) std::fprintf(stderr, "heed recognize: frame %d of %d\n", r.frame, total);
        }
        return true;
      },
      &sight);
  print_warnings();
  const RecognitionSummary& summary = recognition.summary;
  nlohmann::json document = RecognitionSummaryToJson(summary);
  AddSightToJson(sight, &document);
  for (const std::string& w : opened.source->warnings()) document["warnings"].push_back(w);
  // A source that failed mid-way (a file cut short, a camera gone) keeps
  // what was recognised up to there, marked so that nobody takes it for the
  // whole demonstration; the run still fails.
  const bool ended_early = !recognition.status.ok();
  if (ended_early && summary.frames == 0) {
    std::fprintf(stderr, "heed recognize: %s (no frame read; nothing written)\n",
                 recognition.status.message().c_str());
    return 1;
  }
  if (ended_early) document["ended_early"] = recognition.status.message();
  if (Status s = WriteJsonFileAtomically(document, json_path); !s.ok()) {
    std::fprintf(stderr, "heed recognize: %s\n", s.message().c_str());
    return 1;
  }
  if (!trace_path.empty()) {
    if (Status s = WriteSessionTrace(trace, trace_path); !s.ok()) {
      std::fprintf(stderr, "heed recognize: %s\n", s.message().c_str());
      return 1;
    }
  }
  if (!quiet) {
    std::fprintf(stderr, "heed recognize: %d frames:", summary.frames);
    for (const auto& s : summary.script) std::fprintf(stderr, " %s", s.c_str());
    std::fprintf(stderr, "\n");
    // The script keeps each question's best reading; the teacher answers
    // them in the review panel (heed gui).
    for (const Question& q : summary.questions) {
      std::fprintf(stderr, "heed recognize: asks: %s\n", DescribeQuestion(q).c_str());
    }
  }
  if (ended_early) {
    std::fprintf(stderr,
                 "heed recognize: %s; what was recognised in the %d frames before it is in %s, marked "
                 "\"ended_early\"\n",
                 recognition.status.message().c_str(), summary.frames, json_path.c_str());
    return 1;
  }
  return sight.nothing_tracked() ? 4 : 0;
}

}  // namespace heed::app
