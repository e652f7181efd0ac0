#include "engine/session/session_recording.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>

#include "engine/core/nesting_depth.h"
#include "engine/io/camera_gap_monitor.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/session_trace.h"
#include "engine/pipeline/sight_monitor.h"

namespace heed {

bool SessionPipelineOptions(const SessionMetadata& metadata, PipelineOptions* options) {
  PipelineOptions o;
  o.keep_view = true;
  o.keep_saliency = true;
  if (!ApplyAblation(metadata.ablation, &o)) return false;
  // The teaching station's parameters (ParametersPanel::Apply's four).
  const nlohmann::json& p = metadata.parameters;
  try {
    if (p.contains("alpha")) o.relevance.alpha = p.at("alpha").get<double>();
    if (p.contains("gamma")) o.relevance.gamma = p.at("gamma").get<double>();
    if (p.contains("threshold")) o.relevance.threshold = p.at("threshold").get<double>();
    if (p.contains("epsilon")) o.hammer.epsilon = p.at("epsilon").get<double>();
  } catch (const std::exception&) {
    return false;
  }
  std::string why;
  if (!o.Check(&why)) return false;
  *options = o;
  return true;
}

Status RecordSession(FrameSource* source, const SessionMetadata& metadata, SessionWriter* writer,
                     RecognitionSummary* summary, const RecordCallback& on_frame,
                     const CameraEventCallback& on_camera) {
  PipelineOptions options;
  if (!SessionPipelineOptions(metadata, &options)) {
    return Status::Error("unknown ablation '" + metadata.ablation + "' or invalid parameters " +
                         metadata.parameters.dump());
  }
  Pipeline pipeline(metadata.layout, options);
  CameraGapMonitor gaps;
  SightMonitor sight(metadata.layout);
  StereoFrame frame;
  int frames = 0;
  while (source->Next(&frame)) {
    for (const std::string& line : gaps.Update(frame)) {
      if (on_camera) on_camera(line);
    }
    const FrameResult result = pipeline.Process(frame);
    ++frames;
    for (const std::string& line : sight.Update(frame, result.world)) {
      if (on_camera) on_camera("warning: " + line);
    }
    if (Status s = writer->Add(frame, result); !s.ok())
      return Status::Error("recording stopped: " + s.message());
    if (on_frame && !on_frame(result, *writer)) break;
  }
  if (source->status().failed()) {
    // What arrived is kept: commit it as a finished-with-error session would
    // be misleading, so commit the frames and say the source failed.
    const RecognitionSummary partial = pipeline.Finish();
    if (Status s = writer->Finish(partial, pipeline.final_frames()); !s.ok()) return s;
    if (summary != nullptr) *summary = partial;
    return Status::Error("source failed: " + source->status().message);
  }
  // A session of no frames is not a recording: left unfinished, so that
  // nothing reads it as a finished demonstration (replay refuses it).
  if (frames == 0) return Status::Error("the source gave no frames: nothing was recorded");
  for (const std::string& line : sight.Finish()) {
    if (on_camera) on_camera("warning: " + line);
  }
  const RecognitionSummary result = pipeline.Finish();
  if (Status s = writer->Finish(result, pipeline.final_frames()); !s.ok()) return s;
  if (summary != nullptr) *summary = result;
  return Status::Ok();
}

Status ReadSessionRecordedFrames(const std::string& dir, std::vector<RecordedFrame>* frames) {
  SessionReader reader;
  if (Status s = reader.Open(dir); !s.ok()) return s;
  if (reader.frames().empty()) return Status::Error(dir + ": the session holds no frames");
  std::vector<nlohmann::json> traces;
  traces.reserve(reader.frames().size());
  for (const SessionFrame& f : reader.frames()) {
    nlohmann::json j = JsonNestingProblem(f.trace).empty()
                           ? nlohmann::json::parse(f.trace, nullptr, false)
                           : nlohmann::json(nlohmann::json::value_t::discarded);
    if (j.is_discarded()) {
      return Status::Error(dir + "/" + kSessionDatabaseName + ": frame " + std::to_string(f.frame) +
                           ": the recorded stages are not JSON");
    }
    traces.push_back(std::move(j));
  }
  // One reader of trace frames: through a temporary trace file, removed
  // at once (eval runs scenarios on threads: a name per call).
  static std::atomic<int> counter{0};
  const std::string tmp =
      (std::filesystem::temp_directory_path() /
       ("heed_session_trace_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".json"))
          .string();
  Status s = WriteSessionTrace(traces, tmp);
  if (s.ok()) s = ReadSessionTrace(tmp, frames);
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  if (!s.ok()) return Status::Error(dir + ": " + s.message());
  return Status::Ok();
}

nlohmann::json ReplayReport::ToJson() const {
  nlohmann::json diffs = nlohmann::json::array();
  for (const Difference& d : differences) diffs.push_back({{"frame", d.frame}, {"paths", d.paths}});
  nlohmann::json j = {{"frames", frames},         {"differing_frames", differing_frames},
                      {"gap_frames", gap_frames}, {"unsynced_frames", unsynced_frames},
                      {"differences", diffs},     {"task_compared", task_compared},
                      {"task_equal", task_equal}, {"identical", identical()}};
  if (task_compared) {
    j["recorded_task"] = recorded_task;
    j["replayed_task"] = replayed_task;
  }
  return j;
}

Status ReplaySession(SessionReader* reader, ReplayReport* report,
                     const std::function<void(int frame)>& progress) {
  PipelineOptions options;
  if (!SessionPipelineOptions(reader->metadata(), &options)) {
    return Status::Error(reader->dir() + ": unknown ablation '" + reader->metadata().ablation +
                         "' or invalid parameters " + reader->metadata().parameters.dump());
  }
  // Nothing to compare is not "identical": a session of no frames (a
  // source that gave none) has nothing a replay could confirm.
  if (reader->frames().empty()) {
    return Status::Error(reader->dir() + ": the session holds no frames; there is nothing to replay");
  }
  ReplayReport out;
  out.gap_frames = reader->gap_frames();
  out.unsynced_frames = reader->unsynced_frames();
  Pipeline pipeline(reader->metadata().layout, options);
  for (size_t i = 0; i < reader->frames().size(); ++i) {
    StereoFrame frame;
    if (Status s = reader->ReadFrame(i, &frame); !s.ok()) return s;
    const FrameResult result = pipeline.Process(frame);
    const nlohmann::json replayed = FrameResultToTraceJson(result);
    // Compared as written (round-trip precision), so "equal" means bit for
    // bit what the recording stored.
    const std::string& recorded_text = reader->frames()[i].trace;
    if (replayed.dump() != recorded_text) {
      ++out.differing_frames;
      if (out.differences.size() < 20) {
        ReplayReport::Difference d;
        d.frame = reader->frames()[i].frame;
        nlohmann::json recorded;
        try {
          // json::diff recurses per level: a trace nested past any real one
          // is not read (the frames differ; the diff says why).
          if (!JsonNestingProblem(recorded_text).empty()) throw std::runtime_error("nested too deep");
          recorded = nlohmann::json::parse(recorded_text);
        } catch (const std::exception&) {
          d.paths.push_back("(recorded trace is not JSON)");
        }
        if (d.paths.empty()) {
          for (const nlohmann::json& op : nlohmann::json::diff(recorded, replayed)) {
            if (d.paths.size() >= 5) break;
            d.paths.push_back(op.value("path", std::string()));
          }
        }
        out.differences.push_back(d);
      }
    }
    ++out.frames;
    if (progress) progress(reader->frames()[i].frame);
  }
  const RecognitionSummary summary = pipeline.Finish();
  out.replayed_task = RecognitionSummaryToJson(summary);
  if (reader->finished() && !reader->summary().is_null()) {
    out.task_compared = true;
    out.recorded_task = reader->summary();
    // A session recorded before the summary carried the perceived desks
    // ("desks") is compared on the rest.
    nlohmann::json replayed = out.replayed_task;
    if (out.recorded_task.is_object() && !out.recorded_task.contains("desks")) replayed.erase("desks");
    out.task_equal = out.recorded_task == replayed;
  }
  *report = out;
  return Status::Ok();
}

}  // namespace heed
