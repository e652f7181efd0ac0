#include "engine/io/frame_source.h"

namespace heed {

const char* SourceStateName(SourceState state) {
  switch (state) {
    case SourceState::kStreaming:
      return "streaming";
    case SourceState::kEndOfStream:
      return "end of stream";
    case SourceState::kError:
      return "error";
  }
  return "?";
}

}  // namespace heed
