#pragma once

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

// Reads a trace written by WriteSessionTrace. A malformed file is refused
// with the path, the frame index and the key at fault.
Status ReadSessionTrace(const std::string& path, std::vector<RecordedFrame>* frames);

}  // namespace heed
