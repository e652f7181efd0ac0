#include "engine/consensus/demonstration_reader.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/hammer/questions.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recorded_replay.h"
#include "engine/session/session.h"
#include "engine/session/session_recording.h"
#include "engine/task/review_folder.h"
#include "engine/task/task_export.h"

namespace heed {

namespace {

bool IsDirectory(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

// A draft of a recognition's text, read by the readers `heed export` and
// the review folder use, with the evidence ParseRecognitionJson leaves out
// (runner-up and margin) from RecognizedActionFromJson.
Status DraftOfRecognition(const std::string& text, const std::string& file, TaskDraft* draft,
                          nlohmann::json* json) {
  RecognitionRead read = ParseRecognitionJson(text, file);
  if (!read.status.ok()) return read.status;
  *json = nlohmann::json::parse(text, nullptr, false);
  const nlohmann::json& actions = (*json)["actions"];
  for (size_t i = 0; i < read.actions.size() && i < actions.size(); ++i) {
    RecognizedAction full;
    if (Status s = RecognizedActionFromJson(actions[i], file + ": actions[" + std::to_string(i) + "]", &full);
        !s.ok()) {
      return s;
    }
    read.actions[i].runner_up = full.runner_up;
    read.actions[i].margin = full.margin;
  }
  *draft = TaskDraft::FromRecognition("demonstration", read.actions, read.registrations);
  return Status::Ok();
}

Status ReadSession(const std::string& dir, Demonstration* out) {
  SessionReader reader;
  if (Status s = reader.Open(dir); !s.ok()) return s;
  nlohmann::json summary = reader.summary();
  if (!reader.finished() || summary.is_null()) {
    // Cut off before its recognition was written: the recorded stages give
    // it again (what the teaching station does reopening such a session).
    std::vector<RecordedFrame> frames;
    if (Status s = ReadSessionRecordedFrames(dir, &frames); !s.ok()) return s;
    PipelineOptions options;
    if (!SessionPipelineOptions(reader.metadata(), &options)) {
      return Status::Error(dir + ": unknown ablation or invalid parameters " +
                           reader.metadata().parameters.dump());
    }
    summary = RecognitionSummaryToJson(RecognizeRecorded(frames, options));
  }
  const std::string where = dir + "/" + kSessionDatabaseName;
  TaskDraft draft;
  nlohmann::json json;
  if (Status s = DraftOfRecognition(summary.dump(), where, &draft, &json); !s.ok()) return s;
  std::vector<SessionEdit> edits;
  if (Status s = reader.ReadEdits(&edits); !s.ok()) return s;
  for (const SessionEdit& e : edits) {
    const std::string at = where + ": edit " + std::to_string(e.seq);
    const nlohmann::json detail = nlohmann::json::parse(e.detail, nullptr, false);
    if (detail.is_discarded()) return Status::Error(at + ": not JSON");
    TaskEdit edit;
    Status s = TaskEditFromJson(detail, at, &edit);
    if (s.ok()) s = draft.Apply(edit);
    if (!s.ok()) return Status::Error(at + ": does not replay: " + s.message());
  }
  if (Status s = DemonstrationFromDraft(draft, json, dir, out); !s.ok()) return s;
  out->kind = "session";
  out->source = dir;
  return Status::Ok();
}

}  // namespace

Status DemonstrationFromDraft(const TaskDraft& draft, const nlohmann::json& recognition,
                              const std::string& file, Demonstration* out) {
  // What the recogniser asked about: origin steps (ids from 1, in order,
  // as TaskDraft::FromRecognition numbers them) and blocks.
  std::set<int> doubted_ids;
  std::set<int> doubted_blocks;
  if (recognition.is_object() && recognition.contains("questions") && recognition["questions"].is_array()) {
    const nlohmann::json& questions = recognition["questions"];
    for (size_t i = 0; i < questions.size(); ++i) {
      Question q;
      std::string error;
      if (!QuestionFromJson(questions[i], &q, &error)) {
        return Status::Error(file + ": questions[" + std::to_string(i) + "]: " + error);
      }
      if (q.step >= 0 && (q.kind == "action" || q.kind == "place" || q.kind == "reversal")) {
        doubted_ids.insert(q.step + 1);
      }
      if (q.kind == "relevance" && q.block >= 0) doubted_blocks.insert(q.block);
    }
  }
  Demonstration d;
  d.file = file;
  d.kind = "recognition";
  for (const TaskStep& step : draft.steps()) {
    if (step.review == ReviewState::kRejected) continue;
    DemonstrationStep s;
    s.action = step.action;
    const StepProvenance& p = step.provenance;
    if (p.recognized) {
      s.begin_frame = p.begin_frame;
      s.end_frame = p.end_frame;
      s.lead_frame = p.lead_frame;
      s.confidence = p.peak_confidence;
      s.margin = p.margin;
      s.runner_up = p.runner_up;
      s.implied = p.implied;
    }
    s.vouched = step.review == ReviewState::kConfirmed || step.review == ReviewState::kEdited;
    if (!s.vouched) {
      bool names_doubted_block = false;
      for (int b : step.action.args) names_doubted_block = names_doubted_block || doubted_blocks.count(b) > 0;
      s.doubted =
          names_doubted_block || (doubted_ids.count(step.id) > 0 && step.action == step.recognized_action);
    }
    d.steps.push_back(s);
  }
  for (const Registration& r : draft.registrations()) {
    if (!r.undone) d.registrations.push_back({r.block, r.frame});
  }
  *out = std::move(d);
  return Status::Ok();
}

Status DemonstrationFromRecognitionJson(const std::string& text, const std::string& file,
                                        Demonstration* out) {
  TaskDraft draft;
  nlohmann::json json;
  if (Status s = DraftOfRecognition(text, file, &draft, &json); !s.ok()) return s;
  return DemonstrationFromDraft(draft, json, file, out);
}

Status ReadDemonstration(const std::string& path, Demonstration* out) {
  if (IsDirectory(path)) {
    if (ReviewFolder::IsReviewFolder(path)) {
      ReviewFolder folder;
      TaskDraft draft;
      if (Status s = ReviewFolder::Open(path, &folder, &draft); !s.ok()) return s;
      if (Status s = DemonstrationFromDraft(draft, folder.recognition(), path, out); !s.ok()) return s;
      out->kind = "review";
      out->source = folder.info().source_spec;
      return Status::Ok();
    }
    if (IsSessionFolder(path)) return ReadSession(path, out);
    return Status::Error(path + ": a folder that is neither a review (review.json) nor a session (" +
                         kSessionDatabaseName + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open: " + std::strerror(errno));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return DemonstrationFromRecognitionJson(buffer.str(), path, out);
}

}  // namespace heed
