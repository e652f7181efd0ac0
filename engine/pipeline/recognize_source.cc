#include "engine/pipeline/recognize_source.h"

namespace heed {

namespace {

Status SourceFailure(const FrameSource& source) {
  return Status::Error(source.description() + ": " + source.status().message);
}

}  // namespace

SourceRecognition RecognizeSource(FrameSource* source, const DeskLayout& layout,
                                  const PipelineOptions& options, const FrameCallback& on_frame,
                                  SightMonitor* sight) {
  SourceRecognition out;
  if (source->status().failed()) {
    out.status = SourceFailure(*source);
    return out;
  }
  Pipeline pipeline(layout, options);
  StereoFrame frame;
  while (source->Next(&frame)) {
    const FrameResult result = pipeline.Process(frame);
    if (sight != nullptr) sight->Update(frame, result.world);
    if (on_frame && !on_frame(result)) break;
  }
  if (source->status().failed()) out.status = SourceFailure(*source);
  if (sight != nullptr) sight->Finish();
  out.summary = pipeline.Finish();
  return out;
}

}  // namespace heed
