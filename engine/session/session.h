#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/io/stereo_frame.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"
#include "engine/session/frame_store.h"
#include "engine/session/sqlite_db.h"

namespace heed {

// A session folder (docs/session-format.md):
//   DIR/session.sqlite   every stage's per-frame output, actions, edits
//   DIR/left/, DIR/right/ the camera streams, lossless (frame_store.h)
// The database's schema version; a session written by a newer build (a
// larger number) is refused on open rather than misread. Version 2 added
// camera gaps (frames.gap), version 3 each stored image's digest
// (frames.digest_left, digest_right), which the reader checks every decoded
// image against; version 1 and 2 sessions are still read (unchecked).
inline constexpr int kSessionSchemaVersion = 3;

// The digest of an image's pixels stored with each frame (64-bit FNV-1a
// over the rows' bytes, 8 at a time): lossless storage decodes to exactly
// these bytes, so any other value means the video file is damaged.
int64_t ImageDigest(const cv::Mat& image);
inline constexpr const char* kSessionDatabaseName = "session.sqlite";

// What a session says about itself (the database's meta table).
struct SessionMetadata {
  std::string source;    // the frame source's description()
  double fps = 0;        // nominal, 0 when unknown
  DeskLayout layout;     // everything a replay needs besides the frames
  std::string ablation;  // `heed eval --ablate` name the pipeline ran with, or ""
  // The teaching station's parameters the pipeline ran with, as
  // {"alpha", "gamma", "threshold", "epsilon"} (any subset); empty: the
  // defaults. SessionPipelineOptions applies them, so a replay runs the
  // same stages.
  nlohmann::json parameters = nlohmann::json::object();
};

// True when DIR holds a session database (what `heed gui` checks to tell a
// session from a demonstration folder).
bool IsSessionFolder(const std::string& dir);

// Appends one teacher edit to the edit log of the session in `dir` (open
// or finished, recorded by this process or another), committed at once with
// the wall-clock time. What the teaching station calls for each review edit
// of a reopened session, and of a session it is recording (its own
// connection; SQLite serialises it with the recorder's batches).
Status AppendSessionEdit(const std::string& dir, const std::string& kind, const nlohmann::json& detail);

// Inserts one teacher edit into the edit log of the open session database
// `db`, with the wall-clock time: the one place an edit row is written
// (AppendSessionEdit, SessionWriter::AppendEdit and the review's
// SessionEditSink, engine/session/session_review.h, all come here). Inside
// the caller's transaction when it has one.
Status InsertSessionEdit(const SqliteDb& db, const std::string& kind, const nlohmann::json& detail);

struct SessionWriterOptions {
  // A batch (one SQLite transaction, one video chunk per camera) holds the
  // frames of at most this many seconds of capture time, so a crash loses
  // at most that much. Default 1 s (issue 13).
  double batch_s = 1.0;
  // And at most this many frames (a source whose times do not advance
  // still commits). Default 30; 0 means no limit.
  int max_batch_frames = 30;
  // Store PNG frames even where FFV1 works (tests of the fallback).
  // Default false.
  bool force_png = false;
  // Two cameras' capture times further apart than this are flagged in the
  // frame's row (`unsynced`). Default 0.02 s (under a frame at 30 fps).
  double max_pair_skew_s = 0.02;
  bool Check(std::string* error) const;
};

// Records a session while the pipeline runs. Frames are buffered and
// committed in batches: each batch's video chunks are closed and synced
// first, then its rows go in one transaction, so every committed frame has
// its pixels on disk. Not thread-safe.
class SessionWriter {
 public:
  explicit SessionWriter(SessionWriterOptions options = {});
  ~SessionWriter();

  // Creates the session in `dir` (made if missing; must not hold a session
  // already). A read-only or unwritable folder is refused with its path.
  Status Create(const std::string& dir, const SessionMetadata& metadata);
  // Adds one frame pair and what the pipeline made of it (ideally run with
  // keep_view and keep_saliency, so detections and saliency summaries are
  // stored). Commits the pending batch first when this frame would make it
  // longer than the options allow. After an error the writer refuses more
  // frames; what was committed stays readable.
  Status Add(const StereoFrame& frame, const FrameResult& result);
  // Commits the last batch, the flushed HAMMER frames and the final
  // recognition; marks the session finished.
  Status Finish(const RecognitionSummary& summary, const std::vector<HammerFrame>& final_frames);
  // Appends one teacher edit to the append-only log, committed at once,
  // with the wall-clock time (UTC, ISO 8601). `detail` is the edit as JSON.
  Status AppendEdit(const std::string& kind, const nlohmann::json& detail);

  int frames_committed() const { return frames_committed_; }
  // Frames added so far with a camera missing (a gap) / with both cameras'
  // times further apart than max_pair_skew_s.
  int gap_frames() const { return gap_frames_; }
  int unsynced_frames() const { return unsynced_frames_; }
  FrameStorage storage() const { return storage_; }
  // Why FFV1 was not used ("" when it was).
  const std::string& storage_note() const { return storage_note_; }

 private:
  Status CommitBatch();
  Status Fail(Status s);

  SessionWriterOptions options_;
  std::string dir_;
  SqliteDb db_;
  FrameStorage storage_ = FrameStorage::kPng;
  std::string storage_note_;
  std::array<std::unique_ptr<ChunkWriter>, 2> chunks_;
  struct Pending;
  std::unique_ptr<Pending> pending_;
  int chunk_ = 0;
  int frames_committed_ = 0;
  int gap_frames_ = 0;
  int unsynced_frames_ = 0;
  bool failed_ = false;
  Status failure_;
};

// One stored frame's row.
struct SessionFrame {
  int frame = 0;
  double t_s = 0;
  std::array<double, 2> t_camera_s{0, 0};
  bool unsynced = false;
  // Cameras that delivered no image for this frame (StereoFrame::missing):
  // nothing of theirs is stored; ReadFrame holds their last image.
  std::array<bool, 2> missing{false, false};
  int chunk = 0;
  int chunk_index = 0;  // place of the frame in its batch
  // Place of each camera's image in its chunk file (chunk_index less the
  // camera's gap frames before it in the batch).
  std::array<int, 2> camera_index{0, 0};
  // The frame's stages as FrameResultToTraceJson writes them.
  std::string trace;
  // Each camera's ImageDigest as recorded (schema 3); nullopt when not
  // stored (a gap, or an older session).
  std::array<std::optional<int64_t>, 2> digest;
};

// One teacher edit of the log.
struct SessionEdit {
  int seq = 0;
  std::string time_utc;
  std::string kind;
  std::string detail;
};

// Opens a session for reading: checks the schema version and both streams,
// and recovers a session cut off by a crash (everything up to the last
// committed batch; recovered() and message() say so and how many frames).
class SessionReader {
 public:
  Status Open(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const SessionMetadata& metadata() const { return metadata_; }
  FrameStorage storage() const { return storage_; }
  bool finished() const { return finished_; }
  // True when the session was not finished (a crash or power loss).
  bool recovered() const { return !finished_; }
  // One line for a person: how many frames, finished or recovered.
  const std::string& message() const { return message_; }
  const std::vector<SessionFrame>& frames() const { return frames_; }
  // The database's schema version (1 or kSessionSchemaVersion).
  int schema_version() const { return schema_version_; }
  // Frames with a camera missing, and frames flagged unsynced.
  int gap_frames() const;
  int unsynced_frames() const;
  // The final recognition as RecognitionSummaryToJson wrote it (null when
  // the session was not finished).
  const nlohmann::json& summary() const { return summary_; }
  // Both images of frames()[i], with both capture times and the missing
  // flags; a missing camera's image is its last one before the gap.
  Status ReadFrame(size_t i, StereoFrame* frame);
  // The teacher's edit log, oldest first.
  Status ReadEdits(std::vector<SessionEdit>* edits) const;
  const SqliteDb& db() const { return db_; }

 private:
  std::string dir_;
  SqliteDb db_;
  SessionMetadata metadata_;
  FrameStorage storage_ = FrameStorage::kPng;
  bool finished_ = false;
  std::string message_;
  std::vector<SessionFrame> frames_;
  nlohmann::json summary_;
  std::array<std::unique_ptr<ChunkReader>, 2> readers_;
  int schema_version_ = 0;
  // The last image read of each camera, and the frames() position it is of.
  std::array<cv::Mat, 2> held_;
  std::array<long, 2> held_at_{-1, -1};
};

}  // namespace heed
