#pragma once

#include <string>
#include <vector>

#include "engine/io/stereo_frame.h"

namespace heed {

// Where a frame source is: still delivering frames, ended cleanly (the
// recording or demonstration is over), or failed (a camera that cannot be
// opened, a file that does not decode, one side's recording ending before
// the other's).
enum class SourceState { kStreaming, kEndOfStream, kError };
const char* SourceStateName(SourceState state);

struct SourceStatus {
  SourceState state = SourceState::kStreaming;
  // Empty while streaming; otherwise what ended or failed and where, e.g.
  // "right camera (/dev/video3): no frame after frame 41".
  std::string message;

  bool streaming() const { return state == SourceState::kStreaming; }
  bool ended() const { return state == SourceState::kEndOfStream; }
  bool failed() const { return state == SourceState::kError; }
};

// A stream of synchronised stereo frame pairs: live cameras, two video
// files, an image folder written by `heed simulate`, or the simulator itself
// (architecture.md, data flow). Next() returns false once the stream is over;
// status() then says whether that was a clean end or an error. A source that
// fails to open reports kError before the first Next().
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Fills *frame with the next pair (image[0] = left, image[1] = right,
  // both 8-bit BGR, both capture times). Returns false at the end of the
  // stream or on an error; the frame is then left untouched.
  virtual bool Next(StereoFrame* frame) = 0;
  virtual SourceStatus status() const = 0;
  // One line naming the source, e.g. "video files left.avi, right.avi".
  virtual std::string description() const = 0;
  // Nominal frames per second (0 when unknown).
  virtual double fps() const = 0;
  // Number of frame pairs when known in advance, else -1.
  virtual int frame_count() const { return -1; }
  // What the source noticed that a run should tell the person (a file
  // without timestamps, two recordings of different lengths), each naming
  // the file or camera; grows as frames are read. Empty by default.
  virtual std::vector<std::string> warnings() const { return {}; }
};

}  // namespace heed
