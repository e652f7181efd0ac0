#include "engine/pipeline/recognize_source.h"

#include <stdexcept>

namespace heed {

RecognitionSummary RecognizeSource(FrameSource* source, const DeskLayout& layout,
                                   const PipelineOptions& options, const FrameCallback& on_frame,
                                   SightMonitor* sight) {
  if (source->status().failed()) {
    throw std::runtime_error(source->description() + ": " + source->status().message);
  }
  Pipeline pipeline(layout, options);
  StereoFrame frame;
  while (source->Next(&frame)) {
    const FrameResult result = pipeline.Process(frame);
    if (sight != nullptr) sight->Update(frame, result.world);
    if (on_frame && !on_frame(result)) break;
  }
  if (source->status().failed()) {
    throw std::runtime_error(source->description() + ": " + source->status().message);
  }
  if (sight != nullptr) sight->Finish();
  return pipeline.Finish();
}

}  // namespace heed
