#pragma once

#include <string>

#include "engine/io/frame_source.h"
#include "engine/session/session.h"

namespace heed {

// A recorded session as a frame source: its stored frame pairs in order,
// with both capture times and the camera-gap flags as recorded, so any
// consumer of a FrameSource (the teaching station reopening a session, a
// `heed recognize` of it) runs over exactly the recorded pixels. A frame
// that does not read (a truncated chunk) is an error naming the file.
class SessionFrameSource : public FrameSource {
 public:
  // Opens the session in `dir`; a failure is status() kError with the
  // reader's message.
  explicit SessionFrameSource(const std::string& dir);

  bool Next(StereoFrame* frame) override;
  SourceStatus status() const override { return status_; }
  std::string description() const override { return "session " + dir_; }
  double fps() const override { return reader_.metadata().fps; }
  int frame_count() const override { return static_cast<int>(reader_.frames().size()); }

  const SessionReader& reader() const { return reader_; }

 private:
  std::string dir_;
  SessionReader reader_;
  size_t next_ = 0;
  SourceStatus status_;
};

}  // namespace heed
