#include "ui/pipeline_runner.h"

#include <chrono>
#include <exception>
#include <utility>

#include <QMetaObject>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/simulator_source.h"
#include "engine/pipeline/review_recognition.h"
#include "engine/sim/scenario.h"

namespace heed::ui {
namespace {

double NowS() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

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
    pipeline_options_ = options.pipeline;
  }
  stop_ = false;
  notified_ = false;
  running_ = true;
  worker_ = std::thread(&PipelineRunner::Work, this, std::move(open), std::move(options));
}

void PipelineRunner::Stop() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
  running_ = false;
}

void PipelineRunner::Work(SourceOpener open, RunnerOptions options) {
  // Everything the worker calls may throw (a renderer without a GL context,
  // a pipeline option refused, a file that stops decoding): each becomes
  // Failed(message) queued to the UI thread, never an exception there.
  const auto fail = [this](const std::string& message) {
    running_ = false;
    QMetaObject::invokeMethod(this, [this, m = QString::fromStdString(message)] { emit Failed(m); },
                              Qt::QueuedConnection);
  };
  try {
    std::string why;
    if (!options.Check(&why)) return fail("runner options: " + why);
    RunnerSource opened;
    const Status status = open(&opened);
    if (!status.ok()) return fail(status.message());
    if (!opened.source) return fail("the source opener gave no source");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      layout_ = opened.layout;
      name_ = opened.name.empty() ? opened.source->description() : opened.name;
      fps_ = opened.source->fps() > 0 ? opened.source->fps() : 30;
    }
    QMetaObject::invokeMethod(this, [this] { emit Opened(); }, Qt::QueuedConnection);

    Pipeline pipeline(opened.layout, options.pipeline);
    StereoFrame frame;
    while (!stop_ && opened.source->Next(&frame)) {
      FrameResult result = pipeline.Process(frame);
      const int index = result.frame;
      Publish(std::move(result), options.jpeg_quality);
      if (options.last_frame >= 0 && index >= options.last_frame) {
        running_ = false;
        QMetaObject::invokeMethod(this, [this] { emit Stopped(); }, Qt::QueuedConnection);
        return;
      }
    }
    if (stop_) {
      running_ = false;
      QMetaObject::invokeMethod(this, [this] { emit Stopped(); }, Qt::QueuedConnection);
      return;
    }
    if (opened.source->status().failed()) {
      return fail(opened.source->description() + ": " + opened.source->status().message);
    }
    RecognitionSummary summary = pipeline.Finish();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      summary_ = std::move(summary);
    }
    running_ = false;
    QMetaObject::invokeMethod(this, [this] { emit Finished(); }, Qt::QueuedConnection);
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
    QMetaObject::invokeMethod(this, [this] { emit FramesAvailable(); }, Qt::QueuedConnection);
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

size_t PipelineRunner::memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_ + MatBytes(latest_ ? latest_->image[0] : cv::Mat()) * 2;
}

}  // namespace heed::ui
