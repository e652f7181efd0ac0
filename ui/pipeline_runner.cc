#include "ui/pipeline_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <utility>

#include <QMetaObject>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/camera_gap_monitor.h"
#include "engine/pipeline/review_recognition.h"
#include "engine/pipeline/sight_monitor.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/session/session.h"
#include "engine/session/session_source.h"
#include "engine/sim/scenario.h"

namespace heed::ui {
namespace {

double NowS() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// How many frames a recorded source is read ahead of the pipeline: enough
// that rendering or decoding the next frame overlaps processing this one.
constexpr size_t kReadAheadFrames = 4;

// A frame's capture time: the later camera's (a missing side holds the
// grab time of the frame it stands in for).
double CaptureTime(const StereoFrame& f) { return std::max(f.t_s[0], f.t_s[1]); }

size_t MatBytes(const cv::Mat& m) { return m.empty() ? 0 : m.total() * m.elemSize(); }

// Rough size of the numbers of a frame: what the plots and lists read.
size_t LightBytes(const FrameResult& r) {
  size_t bytes = sizeof(FrameResult);
  bytes += r.measurements.size() * sizeof(BlockMeasurement);
  for (const auto& d : r.detections) bytes += d.size() * sizeof(TagDetection);
  bytes += r.hammer.confidence.size() * 48 + r.live.confidence.size() * 48;
  bytes += r.live.actions.size() * sizeof(LiveAction);
  return bytes;
}

}  // namespace

bool RunnerOptions::Check(std::string* error) const {
  std::string why;
  if (!pipeline.Check(&why)) {
    if (error) *error = "pipeline: " + why;
    return false;
  }
  if (last_frame < -1) {
    if (error) *error = "last_frame: must be -1 (to the end) or a frame number >= 0";
    return false;
  }
  if (jpeg_quality < 1 || jpeg_quality > 100) {
    if (error) *error = "jpeg_quality: must be in 1..100";
    return false;
  }
  if (!(max_behind_s > 0 && max_behind_s <= 600)) {
    if (error) *error = "max_behind_s: must be in (0, 600] seconds";
    return false;
  }
  return true;
}

SourceOpener ScenarioOpener(const std::string& scenario_path) {
  return [scenario_path](RunnerSource* out) {
    const ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
    if (!loaded.status.ok()) return loaded.status;
    auto source = std::make_unique<SimulatorSource>(loaded.scenario);
    if (source->status().failed()) {
      return Status::Error(source->description() + ": " + source->status().message);
    }
    out->layout = DeskLayoutFromScenario(loaded.scenario);
    out->name = loaded.scenario.name;
    out->source = std::move(source);
    return Status::Ok();
  };
}

SourceOpener SessionOpener(const std::string& session_dir) {
  return [session_dir](RunnerSource* out) {
    auto source = std::make_unique<SessionFrameSource>(session_dir);
    if (source->status().failed()) return Status::Error(source->status().message);
    out->layout = source->reader().metadata().layout;
    // The folder's name ("task1-example-20261215-042400-123").
    std::filesystem::path path = std::filesystem::path(session_dir).lexically_normal();
    if (path.filename().empty()) path = path.parent_path();
    out->name = path.filename().string();
    out->source = std::move(source);
    return Status::Ok();
  };
}

PipelineRunner::PipelineRunner(QObject* parent) : QObject(parent) {}

PipelineRunner::~PipelineRunner() { Stop(); }

void PipelineRunner::Start(SourceOpener open, RunnerOptions options) {
  Stop();
  options.pipeline.keep_view = true;
  options.pipeline.keep_saliency = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.clear();
    recorded_.clear();
    latest_.reset();
    taken_ = 0;
    bytes_ = 0;
    summary_.reset();
    publish_times_s_.clear();
    session_dir_.clear();
    session_frames_ = 0;
    camera_status_.clear();
    live_ = false;
    pipeline_options_ = options.pipeline;
  }
  {
    std::lock_guard<std::mutex> lock(feed_mutex_);
    queue_.clear();
    feed_opened_ = false;
    feed_done_ = false;
    feed_source_ = RunnerSource{};
    feed_description_.clear();
    feed_fps_ = 0;
    feed_live_ = false;
    feed_open_status_ = Status::Ok();
    feed_end_ = SourceStatus{};
    frames_read_ = 0;
    peak_queued_ = 0;
    newest_read_t_s_ = 0;
    taken_t_s_ = 0;
    ended_behind_ = false;
  }
  stop_ = false;
  end_ = false;
  notified_ = false;
  running_ = true;
  worker_ = std::thread(&PipelineRunner::Work, this, std::move(open), std::move(options));
}

void PipelineRunner::EndDemonstration() {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  end_ = true;
  feed_cv_.notify_all();
}

bool PipelineRunner::live() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return live_;
}

void PipelineRunner::Stop() {
  {
    std::lock_guard<std::mutex> lock(feed_mutex_);
    stop_ = true;
    feed_cv_.notify_all();
  }
  if (worker_.joinable()) worker_.join();
  running_ = false;
}

void PipelineRunner::StopReader() {
  {
    std::lock_guard<std::mutex> lock(feed_mutex_);
    stop_ = true;
    feed_cv_.notify_all();
  }
  if (reader_.joinable()) reader_.join();
}

void PipelineRunner::Read(SourceOpener open, RunnerOptions options) {
  RunnerSource opened;
  const auto done = [this](SourceStatus end) {
    std::lock_guard<std::mutex> lock(feed_mutex_);
    feed_end_ = std::move(end);
    feed_done_ = true;
    feed_cv_.notify_all();
  };
  try {
    const Status status = open(&opened);
    std::lock_guard<std::mutex> lock(feed_mutex_);
    if (!status.ok() || !opened.source) {
      feed_open_status_ = !status.ok() ? status : Status::Error("the source opener gave no source");
      feed_done_ = true;
      feed_cv_.notify_all();
      return;
    }
    feed_source_.layout = opened.layout;
    feed_source_.name = opened.name;
    feed_description_ = opened.source->description();
    feed_fps_ = opened.source->fps();
    feed_live_ = opened.source->frame_count() < 0;
    feed_opened_ = true;
    feed_cv_.notify_all();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(feed_mutex_);
    feed_open_status_ = Status::Error(e.what());
    feed_done_ = true;
    feed_cv_.notify_all();
    return;
  }
  // A live source is read as it delivers, whatever the pipeline does, so
  // no frame waits in a driver that may drop it; the queue's bound is the
  // documented policy (RunnerOptions::max_behind_s). A recorded source
  // waits for the pipeline.
  const bool live = opened.source->frame_count() < 0;
  const double fps = opened.source->fps() > 0 ? opened.source->fps() : 30;
  const size_t bound = static_cast<size_t>(std::max(1.0, std::ceil(options.max_behind_s * fps)));
  SourceStatus end;
  try {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(feed_mutex_);
        if (!live) feed_cv_.wait(lock, [&] { return stop_ || end_ || queue_.size() < kReadAheadFrames; });
        if (stop_ || end_) break;
        if (live && queue_.size() >= bound) {
          ended_behind_ = true;
          end_ = true;
          const int last = frames_read_ - 1;
          const size_t queued = queue_.size();
          lock.unlock();
          char line[256];
          std::snprintf(
              line, sizeof line,
              "processing fell %.1f s (%zu frames) behind the cameras: the demonstration ends at frame %d, "
              "read in full; its queued frames are processed before the review",
              options.max_behind_s, queued, last);
          QMetaObject::invokeMethod(
              this, [this, l = QString::fromUtf8(line)] { emit BehindBound(l); }, Qt::QueuedConnection);
          break;
        }
      }
      StereoFrame frame;
      if (!opened.source->Next(&frame)) break;
      std::lock_guard<std::mutex> lock(feed_mutex_);
      newest_read_t_s_ = CaptureTime(frame);
      queue_.push_back(std::move(frame));
      ++frames_read_;
      peak_queued_ = std::max(peak_queued_, static_cast<int>(queue_.size()));
      feed_cv_.notify_all();
    }
    end = opened.source->status();
  } catch (const std::exception& e) {
    end = SourceStatus{SourceState::kError, e.what()};
  }
  // Closed here, on the thread that opened it.
  opened.source.reset();
  done(std::move(end));
}

bool PipelineRunner::TakeQueued(StereoFrame* frame) {
  std::unique_lock<std::mutex> lock(feed_mutex_);
  feed_cv_.wait(lock, [&] { return stop_ || feed_done_ || !queue_.empty(); });
  if (stop_ || queue_.empty()) return false;
  *frame = std::move(queue_.front());
  queue_.pop_front();
  taken_t_s_ = CaptureTime(*frame);
  feed_cv_.notify_all();
  return true;
}

void PipelineRunner::Work(SourceOpener open, RunnerOptions options) {
  // Everything the worker calls may throw (a renderer without a GL context,
  // a pipeline option refused, a file that stops decoding): each becomes
  // Failed(message) queued to the UI thread, never an exception there.
  const auto fail = [this](const std::string& message) {
    running_ = false;
    QMetaObject::invokeMethod(
        this, [this, m = QString::fromStdString(message)] { emit Failed(m); }, Qt::QueuedConnection);
  };
  try {
    std::string why;
    if (!options.Check(&why)) return fail("runner options: " + why);
    // The source is opened, read and closed by the reader; the worker
    // takes its frames in order from the queue.
    reader_ = std::thread(&PipelineRunner::Read, this, std::move(open), options);
    struct JoinReader {
      PipelineRunner* runner;
      ~JoinReader() { runner->StopReader(); }
    } join_reader{this};
    RunnerSource opened;
    std::string description;
    {
      std::unique_lock<std::mutex> lock(feed_mutex_);
      feed_cv_.wait(lock, [&] { return feed_opened_ || feed_done_; });
      if (!feed_opened_) {
        const Status status = feed_open_status_;
        lock.unlock();
        return fail(status.message());
      }
      opened.layout = feed_source_.layout;
      opened.name = feed_source_.name;
      description = feed_description_;
      std::lock_guard<std::mutex> guard(mutex_);
      layout_ = opened.layout;
      name_ = opened.name.empty() ? description : opened.name;
      fps_ = feed_fps_ > 0 ? feed_fps_ : 30;
      live_ = feed_live_;
    }
    QMetaObject::invokeMethod(
        this, [this] { emit Opened(); }, Qt::QueuedConnection);

    const auto queue = [this](auto signal, QString a, QString b = {}) {
      QMetaObject::invokeMethod(
          this, [this, signal, a, b] { signal(this, a, b); }, Qt::QueuedConnection);
    };
    const auto recording_failed = [&](const std::string& message) {
      queue([](PipelineRunner* r, QString m, QString) { emit r->RecordingFailed(m); },
            QString::fromStdString(message));
    };
    // The session: made here, on the worker, which alone writes frames to
    // it; it is finished (or left with its committed batches) when the run
    // ends and closed before the worker returns.
    std::unique_ptr<SessionWriter> writer;
    if (!options.session_dir.empty()) {
      SessionMetadata metadata;
      metadata.source = description;
      {
        std::lock_guard<std::mutex> lock(feed_mutex_);
        metadata.fps = feed_fps_;
      }
      metadata.layout = opened.layout;
      metadata.parameters = {{"alpha", options.pipeline.relevance.alpha},
                             {"gamma", options.pipeline.relevance.gamma},
                             {"threshold", options.pipeline.relevance.threshold},
                             {"epsilon", options.pipeline.hammer.epsilon}};
      writer = std::make_unique<SessionWriter>();
      const Status created = writer->Create(options.session_dir, metadata);
      if (created.ok()) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          session_dir_ = options.session_dir;
        }
        queue([](PipelineRunner* r, QString d, QString st) { emit r->Recording(d, st); },
              QString::fromStdString(options.session_dir), FrameStorageName(writer->storage()));
      } else {
        writer.reset();
        recording_failed("no session recorded: " + created.message());
      }
    }
    // Ends the session with what the pipeline recognised (a stopped or
    // failed run: the frames so far), so it opens as a finished session.
    const auto end_session = [&](Pipeline* pipeline, const RecognitionSummary& summary) {
      if (!writer) return;
      const Status s = writer->Finish(summary, pipeline->final_frames());
      if (!s.ok()) recording_failed("the session is not finished: " + s.message());
      std::lock_guard<std::mutex> lock(mutex_);
      session_frames_ = writer->frames_committed();
      writer.reset();
    };

    Pipeline pipeline(opened.layout, options.pipeline);
    CameraGapMonitor gaps;
    // What perception cannot see (no table pose, a calibration that does
    // not fit, a camera dropped from fusion): in the status bar and the log.
    SightMonitor sight(opened.layout);
    StereoFrame frame;
    const auto stopped = [&] {
      if (writer) end_session(&pipeline, pipeline.Finish());
      running_ = false;
      QMetaObject::invokeMethod(
          this, [this] { emit Stopped(); }, Qt::QueuedConnection);
    };
    while (!stop_ && TakeQueued(&frame)) {
      for (const std::string& line : gaps.Update(frame)) {
        queue([](PipelineRunner* r, QString l, QString) { emit r->CameraEvent(l); },
              QString::fromStdString(line));
      }
      FrameResult result = pipeline.Process(frame);
      for (const std::string& line : sight.Update(frame, result.world)) {
        queue([](PipelineRunner* r, QString l, QString) { emit r->CameraEvent(l); },
              QString::fromStdString(line));
      }
      if (writer) {
        const Status added = writer->Add(frame, result);
        if (!added.ok()) {
          // Disk full, folder gone: the committed batches stay readable;
          // the demonstration goes on unrecorded.
          recording_failed("recording stopped: " + added.message() + "; " +
                           std::to_string(writer->frames_committed()) + " frames committed stay readable");
          writer.reset();
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        camera_status_ = gaps.Summary();
        if (writer) session_frames_ = writer->frames_committed();
      }
      const int index = result.frame;
      Publish(std::move(result), options.jpeg_quality);
      if (options.last_frame >= 0 && index >= options.last_frame) return stopped();
    }
    if (stop_) return stopped();
    SourceStatus end;
    {
      std::lock_guard<std::mutex> lock(feed_mutex_);
      end = feed_end_;
    }
    if (!end_ && end.failed()) {
      if (writer) end_session(&pipeline, pipeline.Finish());
      return fail(description + ": " + end.message);
    }
    for (const std::string& line : sight.Finish()) {
      queue([](PipelineRunner* r, QString l, QString) { emit r->CameraEvent(l); },
            QString::fromStdString(line));
    }
    RecognitionSummary summary = pipeline.Finish();
    end_session(&pipeline, summary);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      summary_ = std::move(summary);
    }
    running_ = false;
    QMetaObject::invokeMethod(
        this, [this] { emit Finished(); }, Qt::QueuedConnection);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void PipelineRunner::Publish(FrameResult result, int jpeg_quality) {
  // The newest frame keeps its full images (what the views draw now); the
  // kept copy holds them encoded so a whole demonstration fits in memory.
  KeptFrame kept;
  const std::vector<int> jpeg_params = {cv::IMWRITE_JPEG_QUALITY, jpeg_quality};
  for (int c = 0; c < 2; ++c) {
    if (!result.image[c].empty()) cv::imencode(".jpg", result.image[c], kept.image_jpeg[c], jpeg_params);
    if (!result.saliency[c].empty()) {
      cv::Mat s8;
      result.saliency[c].convertTo(s8, CV_8U, 255.0);
      cv::imencode(".png", s8, kept.saliency_png[c]);
    }
  }
  auto full = std::make_shared<const FrameResult>(std::move(result));
  auto light = std::make_shared<FrameResult>(*full);
  for (int c = 0; c < 2; ++c) {
    light->image[c].release();
    light->saliency[c].release();
  }
  RecordedFrame recorded = ToRecordedFrame(*full);
  size_t bytes = LightBytes(*light);
  for (int c = 0; c < 2; ++c) bytes += kept.image_jpeg[c].size() + kept.saliency_png[c].size();
  kept.light = std::move(light);
  const double now = NowS();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.push_back(std::move(kept));
    recorded_.push_back(std::move(recorded));
    latest_ = std::move(full);
    bytes_ += bytes;
    publish_times_s_.push_back(now);
    if (publish_times_s_.size() > 64) publish_times_s_.erase(publish_times_s_.begin());
  }
  if (!notified_.exchange(true)) {
    QMetaObject::invokeMethod(
        this, [this] { emit FramesAvailable(); }, Qt::QueuedConnection);
  }
}

bool PipelineRunner::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return summary_.has_value();
}

std::optional<RecognitionSummary> PipelineRunner::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return summary_;
}

DeskLayout PipelineRunner::layout() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return layout_;
}

std::string PipelineRunner::name() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return name_;
}

double PipelineRunner::source_fps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fps_;
}

int PipelineRunner::frame_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(frames_.size());
}

std::shared_ptr<const FrameResult> PipelineRunner::Latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::shared_ptr<const FrameResult> PipelineRunner::At(int frame) const {
  KeptFrame kept;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (frames_.empty()) return nullptr;
    if (latest_ && latest_->frame == frame) return latest_;
    // Sources number their frames from their first one on, one by one.
    const int index = frame - frames_.front().light->frame;
    if (index < 0 || index >= static_cast<int>(frames_.size())) return nullptr;
    kept = frames_[index];
  }
  // Decoding outside the lock: the worker never waits for a seek.
  auto full = std::make_shared<FrameResult>(*kept.light);
  for (int c = 0; c < 2; ++c) {
    if (!kept.image_jpeg[c].empty()) full->image[c] = cv::imdecode(kept.image_jpeg[c], cv::IMREAD_COLOR);
    if (!kept.saliency_png[c].empty()) {
      const cv::Mat s8 = cv::imdecode(kept.saliency_png[c], cv::IMREAD_GRAYSCALE);
      s8.convertTo(full->saliency[c], CV_32F, 1.0 / 255.0);
    }
  }
  return full;
}

std::vector<std::shared_ptr<const FrameResult>> PipelineRunner::TakeNewFrames() {
  std::vector<std::shared_ptr<const FrameResult>> out;
  std::lock_guard<std::mutex> lock(mutex_);
  notified_ = false;
  for (; taken_ < frames_.size(); ++taken_) out.push_back(frames_[taken_].light);
  return out;
}

std::vector<RecordedFrame> PipelineRunner::Recorded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorded_;
}

PipelineOptions PipelineRunner::pipeline_options() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pipeline_options_;
}

double PipelineRunner::processing_rate() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (publish_times_s_.size() < 2) return 0;
  // Over the recent frames, or since the last one if the source stalled.
  const double span = std::max(publish_times_s_.back() - publish_times_s_.front(),
                               running_ ? NowS() - publish_times_s_.back() : 0.0);
  return span > 0 ? (publish_times_s_.size() - 1) / span : 0;
}

std::string PipelineRunner::session_dir() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return session_dir_;
}

int PipelineRunner::session_frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return session_frames_;
}

int PipelineRunner::frames_queued() const {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  return static_cast<int>(queue_.size());
}

double PipelineRunner::behind_s() const {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  return queue_.empty() ? 0.0 : std::max(0.0, newest_read_t_s_ - taken_t_s_);
}

int PipelineRunner::frames_read() const {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  return frames_read_;
}

int PipelineRunner::peak_frames_queued() const {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  return peak_queued_;
}

bool PipelineRunner::ended_behind() const {
  std::lock_guard<std::mutex> lock(feed_mutex_);
  return ended_behind_;
}

std::string PipelineRunner::camera_status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return camera_status_;
}

size_t PipelineRunner::memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_ + MatBytes(latest_ ? latest_->image[0] : cv::Mat()) * 2;
}

}  // namespace heed::ui
