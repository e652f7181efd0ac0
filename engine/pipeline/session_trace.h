#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/hammer/hammer.h"
#include "engine/perception/block_tracker.h"
#include "engine/perception/world_state.h"
#include "engine/pipeline/pipeline.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {

// A session trace records, per frame, what perception and relevance
// produced (and what HAMMER made of it), so a demonstration can be looked
// into afterwards and recognised again from its recorded perception, with
// other recognition options, without the cameras or the renderer:
//   {"format": "heed-trace-1", "frames": [{"frame", "t", "blocks": [...],
//    "camera_pose_valid": [true, true], "measurements": [...],
//    "relevance": {...}, "hammer": {...}}, ...]}
// Numbers are written with round-trip precision, so a replay sees exactly
// what the live run saw.
inline constexpr const char* kSessionTraceFormat = "heed-trace-1";

// What a trace holds of one frame: the stages before recognition.
struct RecordedFrame {
  WorldState world;
  RelevanceFrame relevance;
  std::vector<BlockMeasurement> measurements;
};

nlohmann::json HammerFrameToJson(const HammerFrame& frame);

// One frame of the trace.
nlohmann::json FrameResultToTraceJson(const FrameResult& result);

// Writes a whole trace atomically.
Status WriteSessionTrace(const std::vector<nlohmann::json>& frames, const std::string& path);

// Writes a trace frame by frame, so a long demonstration is never held whole
// in memory (issue 11): the frames go to a temporary file beside `path`
// as they come, and Close() flushes it to disk and renames it over `path`.
// A writer destroyed without a successful Close() removes its temporary
// file, so a failed run leaves no half-written trace. The file is the same
// document WriteSessionTrace writes (ReadSessionTrace reads either).
class SessionTraceWriter {
 public:
  SessionTraceWriter() = default;
  ~SessionTraceWriter();
  SessionTraceWriter(const SessionTraceWriter&) = delete;
  SessionTraceWriter& operator=(const SessionTraceWriter&) = delete;

  // Creates the temporary file; the error names it and the reason.
  Status Open(const std::string& path);
  // Appends one frame (FrameResultToTraceJson). Errors are sticky: after
  // one, Append does nothing and Close returns it.
  Status Append(const nlohmann::json& frame);
  // Ends the document, flushes and renames. A trace with no frames is
  // refused (ReadSessionTrace would refuse it too).
  Status Close();

 private:
  void Discard();

  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  int frames_ = 0;
  Status error_;
};

// Reads a trace written by WriteSessionTrace. A malformed file is refused
// with the path, the frame index and the key at fault.
Status ReadSessionTrace(const std::string& path, std::vector<RecordedFrame>* frames);

}  // namespace heed
