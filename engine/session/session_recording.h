#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/recorded_replay.h"
#include "engine/session/session.h"

namespace heed {

// The pipeline options a session is recorded and replayed with: the
// defaults, with the session's ablation, keeping the views (tag
// detections) and saliency maps so their summaries are stored. Both
// recording and replay use this, so a replay runs the very same stages.
// The session's parameters (SessionMetadata::parameters) are applied too.
// False when the session names an unknown ablation or invalid parameters.
bool SessionPipelineOptions(const SessionMetadata& metadata, PipelineOptions* options);

// Called after each recorded frame; return false to stop early.
using RecordCallback = std::function<bool(const FrameResult& result, const SessionWriter& writer)>;
// Called with one line when a camera stops delivering or delivers again
// (CameraGapMonitor's lines), for the caller's log.
using CameraEventCallback = std::function<void(const std::string& line)>;

// Runs the pipeline over `source` and records every frame into `writer`
// (already Create()d). A source error or a write error (disk full) stops
// the recording cleanly: what was committed stays readable, and the status
// says what failed. `summary` gets the recognition when it finishes. A live
// camera that stops (a gap, StereoFrame::missing) does not stop the
// recording: the gap is stored and reported through `on_camera`.
Status RecordSession(FrameSource* source, const SessionMetadata& metadata, SessionWriter* writer,
                     RecognitionSummary* summary, const RecordCallback& on_frame = {},
                     const CameraEventCallback& on_camera = {});

// The per-frame stages recorded in the session in `dir` (frames.trace), as
// `heed eval --replay-dir` takes a trace's frames: what RecognizeRecorded
// recognises again without the pixels. Parsed by the trace reader itself
// (ReadSessionTrace), so a session and a *.trace.json are read one way.
// Errors name the session.
Status ReadSessionRecordedFrames(const std::string& dir, std::vector<RecordedFrame>* frames);

// What a replay found.
struct ReplayReport {
  int frames = 0;            // frames replayed
  int differing_frames = 0;  // frames whose stage outputs differ
  int gap_frames = 0;        // frames recorded with a camera missing
  int unsynced_frames = 0;   // frames whose cameras' times were too far apart
  // Per differing frame (at most 20): the frame and the first JSON paths
  // that differ, e.g. "/relevance/trv/3".
  struct Difference {
    int frame = 0;
    std::vector<std::string> paths;
  };
  std::vector<Difference> differences;
  bool task_compared = false;  // the session was finished, so had a task
  bool task_equal = true;
  nlohmann::json recorded_task;  // RecognitionSummaryToJson of the recording
  nlohmann::json replayed_task;  // and of the replay
  bool identical() const { return differing_frames == 0 && task_equal; }
  nlohmann::json ToJson() const;
};

// Runs the pipeline again over the session's stored frames and compares
// every frame's stage outputs (and, for a finished session, the task)
// with what was recorded. The same build reproduces a recording exactly.
Status ReplaySession(SessionReader* reader, ReplayReport* report,
                     const std::function<void(int frame)>& progress = {});

}  // namespace heed
