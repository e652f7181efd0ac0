#include "engine/session/session_source.h"

namespace heed {

SessionFrameSource::SessionFrameSource(const std::string& dir) : dir_(dir) {
  if (Status s = reader_.Open(dir); !s.ok()) status_ = {SourceState::kError, s.message()};
}

bool SessionFrameSource::Next(StereoFrame* frame) {
  if (!status_.streaming()) return false;
  if (next_ >= reader_.frames().size()) {
    status_ = {SourceState::kEndOfStream, reader_.message()};
    return false;
  }
  StereoFrame out;
  if (Status s = reader_.ReadFrame(next_, &out); !s.ok()) {
    status_ = {SourceState::kError, s.message()};
    return false;
  }
  ++next_;
  *frame = std::move(out);
  return true;
}

}  // namespace heed
