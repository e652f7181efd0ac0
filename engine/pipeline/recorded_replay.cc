#include "engine/pipeline/recorded_replay.h"

#include "engine/core/options_check.h"

namespace heed {

RelevanceFrame ReapplyRelevanceOptions(const RelevanceFrame& recorded, const RelevanceOptions& options) {
  RelevanceFrame out = recorded;
  if (!options.use_registration) {
    out.registered.clear();
    out.new_registrations.clear();
  }
  out.relevant = RelevantBlocks(out.trv, out.registered, options);
  return out;
}

RecognitionSummary RecognizeRecorded(const std::vector<RecordedFrame>& frames,
                                     const PipelineOptions& options) {
  CheckOptionsOrThrow(options, "PipelineOptions");
  LaggedRecognizer recognizer(options.gap_bridge, options.hammer);
  std::vector<RegistrationEvent> registrations;
  DeskWatch desk_watch;
  for (const RecordedFrame& f : frames) {
    desk_watch.Observe(f.world);
    const RelevanceFrame relevance = ReapplyRelevanceOptions(f.relevance, options.relevance);
    for (const RegistrationEvent& e : relevance.new_registrations) registrations.push_back(e);
    recognizer.Push(f.world, relevance);
  }
  recognizer.Finish();
  RecognitionSummary summary =
      SummarizeRecognition(recognizer.actions(), registrations, static_cast<int>(frames.size()));
  AskRecognitionQuestions(recognizer, options, &summary);
  summary.start_desk = desk_watch.start();
  summary.end_desk = desk_watch.end();
  return summary;
}

}  // namespace heed
