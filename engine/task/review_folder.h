#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/task/review_sink.h"
#include "engine/task/task_draft.h"

namespace heed {

// The format tag of DIR/review.json.
inline constexpr char kReviewFormat[] = "heed-review/1";

// What a review folder says about itself (DIR/review.json).
struct ReviewInfo {
  // What was reviewed, as `heed gui` / `heed recognize` take it (a
  // scenario, a `heed simulate` folder, "video:L,R", ...), so the frames
  // can be opened again.
  std::string source_spec;
  // The draft's (and the exported task's) name.
  std::string name = "task";
  // The parameters the recognition ran with (alpha, gamma, threshold,
  // epsilon, ...) as the caller writes them; an object, may be empty.
  nlohmann::json options = nlohmann::json::object();
  // When the folder was created, UTC, "2026-12-15T01:20:07Z"; set by Create.
  std::string created_utc;
};

// A review kept on disk as it is made, so nothing the teacher did is lost
// (issue 10):
//   DIR/review.json       {"format":"heed-review/1","source":...,"name":...,
//                          "created":...,"options":{...}}
//   DIR/recognition.json  the recogniser's output as RecognitionSummaryToJson
//                         writes it: the draft's origin
//   DIR/edits.jsonl       one TaskEditToJson object a line, appended and
//                         fsync'd as each edit is made (undo and redo too)
// Reopening replays the journal on the origin, so the draft is exactly the
// state the teacher left, redo stack included. Move-only; the journal stays
// open for appending while the object lives. As a ReviewSink it is what a
// ReviewSession journals into (engine/task/review_session.h).
class ReviewFolder : public ReviewSink {
 public:
  ReviewFolder() = default;
  ~ReviewFolder() override;
  ReviewFolder(ReviewFolder&& other) noexcept;
  ReviewFolder& operator=(ReviewFolder&& other) noexcept;
  ReviewFolder(const ReviewFolder&) = delete;
  ReviewFolder& operator=(const ReviewFolder&) = delete;

  // Makes DIR (and its parents) if needed and writes the three files, each
  // flushed, and the directory flushed after them. `recognition` needs an
  // "actions" array (RecognizedActionToJson objects) and may have a
  // "registrations" array ({"block","frame","t"}). Refuses a DIR that
  // already holds a review. `draft` gets the origin, all steps pending.
  static Status Create(const std::string& dir, const ReviewInfo& info, const nlohmann::json& recognition,
                       ReviewFolder* out, TaskDraft* draft);

  // Reads the folder and replays every journalled edit into `draft`. A
  // torn last line (no newline: the process was killed mid-write, so its
  // Append never returned) is dropped, cut from the file, and reported in
  // warnings(); any other bad line refuses the folder, naming file and
  // line ("DIR/edits.jsonl:7: step: missing").
  static Status Open(const std::string& dir, ReviewFolder* out, TaskDraft* draft);

  // True when DIR holds a review.json (what `heed gui` checks to tell a
  // review from a demonstration folder).
  static bool IsReviewFolder(const std::string& dir);

  // Writes one edit as a line and fsyncs it; when this returns Ok the edit
  // survives a SIGKILL or a power cut. A failed write leaves the journal as
  // it was.
  Status Append(const TaskEdit& edit);

  // Applies `edit` to *draft and journals it, both or neither: the draft
  // does not change when the edit fails or cannot be written.
  Status Apply(const TaskEdit& edit, TaskDraft* draft);

  // ReviewSink: Prepare writes the edits' lines in one write and fsyncs
  // them; Commit counts them; Abort cuts them off the journal again.
  Status Prepare(const std::vector<TaskEdit>& edits) override;
  Status Commit() override;
  void Abort() override;
  std::string where() const override;

  bool is_open() const { return fd_ >= 0; }
  const std::string& dir() const { return dir_; }
  const ReviewInfo& info() const { return info_; }
  // recognition.json as read (the caller may want "frames" or "script").
  const nlohmann::json& recognition() const { return recognition_; }
  // What Open had to say (a torn last line dropped).
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Lines in the journal, torn ones not counted.
  int journal_lines() const { return lines_; }

 private:
  void Close();

  std::string dir_;
  ReviewInfo info_;
  nlohmann::json recognition_;
  std::vector<std::string> warnings_;
  int fd_ = -1;
  long long size_ = 0;  // bytes of whole lines in the journal
  int lines_ = 0;
  // What Prepare wrote and Commit has not counted yet: bytes and lines.
  long long prepared_bytes_ = 0;
  int prepared_lines_ = 0;
};

}  // namespace heed
