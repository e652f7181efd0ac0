#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <QObject>
#include <QString>

#include "engine/core/status.h"
#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/session_trace.h"

namespace heed::ui {

// What a runner processes: an opened frame source and its desk layout.
struct RunnerSource {
  std::unique_ptr<FrameSource> source;
  DeskLayout layout;
  // Names the demonstration (the scenario's name, or the source's spec);
  // the review folder and the exported task take it.
  std::string name;
};

// Opens the source. Called on the runner's worker thread, because a
// simulated source's EGL context belongs to the thread that made it
// (architecture.md, Rendering). A failure says what and where.
using SourceOpener = std::function<Status(RunnerSource* out)>;

// An opener for a scenario file, rendered in memory by the simulator: the
// one kind of source ui/ opens by itself (app/ hands in openers for the
// others, app/source_spec.cc).
SourceOpener ScenarioOpener(const std::string& scenario_path);

// An opener for a recorded session folder (docs/session-format.md): its
// stored frames in order, as recorded (engine/session/session_source.h).
SourceOpener SessionOpener(const std::string& session_dir);

// Options of a run.
struct RunnerOptions {
  // The pipeline's options; keep_view and keep_saliency are forced on (the
  // views draw what perception saw).
  PipelineOptions pipeline;
  // Stop after this frame (inclusive) without finishing the stream; -1 =
  // run to the end of the source. `heed render --frame N` uses it.
  int last_frame = -1;
  // JPEG quality (1..100) of the camera images kept for frames other than
  // the newest. Default 90: the views look the same, a frame pair takes
  // about 60 KB instead of 1.8 MB.
  int jpeg_quality = 90;
  // When not empty, every frame processed is recorded into a new session
  // folder here (engine/session, docs/session-format.md): the stored pixels,
  // every stage's output, and at the end the recognised task. The pipeline's
  // parameters go into the session, so it replays exactly. A session that
  // cannot be made or written is reported (RecordingFailed) and the run goes
  // on without it. Default "": no recording.
  std::string session_dir;
  // How far processing may fall behind a live source (one that does not
  // know its length: camera:L,R), in seconds of its frames. The source is
  // read on a thread of its own into a queue, every frame kept and
  // processed in order; when the queue holds this many seconds of frames,
  // the cameras are read no further and the demonstration ends there
  // (BehindBound says so), its queued frames still processed and recorded.
  // The queue holds raw pairs: 10 s at 30 frames/s of two 640x480 cameras
  // is about 550 MB. A recorded source (scenario, files, session) is read at
  // most a few frames ahead, waiting for the pipeline. In (0, 600],
  // default 10.
  double max_behind_s = 10;
  bool Check(std::string* error) const;
};

// Runs the pipeline over a frame source on a worker thread and keeps every
// frame it produced, so any frame of the demonstration can be shown again
// and the demonstration re-decided (RecognizeAgain) from its RecordedFrames.
// The UI thread never waits for the pipeline: the worker publishes each
// FrameResult as an immutable std::shared_ptr<const FrameResult> under a
// mutex held only to swap pointers, and signals FramesAvailable at most once
// until the UI has taken them (TakeNewFrames), so a slow UI never queues up
// a backlog of events. Errors of the source come back as Failed(message),
// never as an exception into the event loop.
class PipelineRunner : public QObject {
  Q_OBJECT

 public:
  explicit PipelineRunner(QObject* parent = nullptr);
  // Stops the worker and waits for it (at most one frame's processing).
  ~PipelineRunner() override;

  // Starts a run (stopping a previous one). Every frame kept so far is
  // dropped.
  void Start(SourceOpener open, RunnerOptions options);
  // Asks the worker to stop after the frame it is processing and joins it
  // (a live source's queued frames are dropped with the run).
  // The frames processed stay; the stream is not finished (no summary).
  void Stop();
  // Ends the demonstration: the source is read no further, the frames read
  // and not processed yet are processed (in order, recorded as the others),
  // and the stream is finished as if the source had ended (the summary, the
  // session finished, Finished()). What a live source, which never ends by
  // itself, needs. Does not wait.
  void EndDemonstration();

  // True from Start until the worker ended (end of stream, error, stop).
  bool running() const { return running_.load(); }
  // True once the stream ended cleanly and Finish() gave the summary.
  bool finished() const;
  // The summary of a finished run.
  std::optional<RecognitionSummary> summary() const;
  // True when the source does not know how many frames it has (live
  // cameras; valid after Opened).
  bool live() const;
  // The source's layout and name (valid after Opened).
  DeskLayout layout() const;
  std::string name() const;
  double source_fps() const;
  // Frames processed so far.
  int frame_count() const;
  // The newest frame with its images and saliency (nullptr before the first).
  std::shared_ptr<const FrameResult> Latest() const;
  // Frame `frame` with its images and saliency decoded again (nullptr for a
  // frame not processed yet). The newest frame comes back without decoding.
  std::shared_ptr<const FrameResult> At(int frame) const;
  // Frames published since the last call, without images or saliency
  // (plots and lists need only the numbers); re-arms FramesAvailable.
  std::vector<std::shared_ptr<const FrameResult>> TakeNewFrames();
  // Every frame as the re-decision (RecognizeAgain) takes it.
  std::vector<RecordedFrame> Recorded() const;
  // The options the run used.
  PipelineOptions pipeline_options() const;
  // Frames processed per second of wall time, over the last second or so.
  double processing_rate() const;
  // Bytes held for the kept frames (encoded images, saliency, the rest).
  size_t memory_bytes() const;
  // The session being (or last) recorded; "" when the run records none or
  // its session could not be made.
  std::string session_dir() const;
  // Frames committed to the session so far.
  int session_frames() const;
  // "" while both cameras deliver, else which camera has had no frames
  // since when (CameraGapMonitor::Summary).
  std::string camera_status() const;
  // How far processing is behind the source (RunnerOptions::max_behind_s):
  // frames read and not processed yet, and the seconds of capture time
  // between the newest frame read and the one being processed (0 when none
  // waits).
  int frames_queued() const;
  double behind_s() const;
  // Frames read from the source in this run (processed or queued), and
  // the most that were queued at once.
  int frames_read() const;
  int peak_frames_queued() const;
  // True once the run reached RunnerOptions::max_behind_s and stopped
  // reading its source (BehindBound).
  bool ended_behind() const;
  // True once Stop() was asked (for a source that waits for the runner).
  bool stopping() const { return stop_.load(); }

 signals:
  // The source opened (layout() and name() are valid).
  void Opened();
  // New frames are there to take (TakeNewFrames).
  void FramesAvailable();
  // The stream ended and was finished: summary() is set.
  void Finished();
  // The source could not be opened or failed mid-stream (camera gone).
  void Failed(QString message);
  // Stopped at RunnerOptions::last_frame or by Stop().
  void Stopped();
  // The run's session was made in `dir` (frames stored as `storage`).
  void Recording(QString dir, QString storage);
  // The session could not be made or written; the run goes on unrecorded
  // (what was committed stays readable).
  void RecordingFailed(QString message);
  // A camera stopped delivering or delivers again (one line for a log).
  void CameraEvent(QString line);
  // Processing fell RunnerOptions::max_behind_s behind a live source: the
  // source is read no further and the demonstration ends at the last frame
  // read (one line for a log and the status bar).
  void BehindBound(QString line);

 private:
  // One kept frame: the numbers, and the camera images (JPEG) and the
  // saliency maps (8-bit PNG) encoded.
  struct KeptFrame {
    std::shared_ptr<const FrameResult> light;
    std::array<std::vector<unsigned char>, 2> image_jpeg;
    std::array<std::vector<unsigned char>, 2> saliency_png;
  };
  void Work(SourceOpener open, RunnerOptions options);
  // The reader: opens the source (on its own thread, which alone touches
  // it: a simulated source's EGL context is that thread's), reads it into
  // queue_ and closes it.
  void Read(SourceOpener open, RunnerOptions options);
  // The next frame read, in order; false when the source is over (or the
  // run stops) and nothing is queued.
  bool TakeQueued(StereoFrame* frame);
  void StopReader();
  void Publish(FrameResult result, int jpeg_quality);

  mutable std::mutex mutex_;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> end_{false};
  std::atomic<bool> running_{false};
  std::atomic<bool> notified_{false};
  // Guarded by mutex_.
  std::vector<KeptFrame> frames_;
  std::vector<RecordedFrame> recorded_;
  std::shared_ptr<const FrameResult> latest_;
  size_t taken_ = 0;
  size_t bytes_ = 0;
  std::optional<RecognitionSummary> summary_;
  DeskLayout layout_;
  std::string name_;
  double fps_ = 30;
  bool live_ = false;
  PipelineOptions pipeline_options_;
  std::vector<double> publish_times_s_;
  std::string session_dir_;
  int session_frames_ = 0;
  std::string camera_status_;

  // What the reader hands the worker, guarded by feed_mutex_.
  mutable std::mutex feed_mutex_;
  std::condition_variable feed_cv_;
  std::thread reader_;
  std::deque<StereoFrame> queue_;
  bool feed_opened_ = false;  // the source opened: feed_source_ is set
  bool feed_done_ = false;    // the reader has returned (source closed)
  RunnerSource feed_source_;  // layout and name (the source stays the reader's)
  std::string feed_description_;
  double feed_fps_ = 0;
  bool feed_live_ = false;
  Status feed_open_status_;
  SourceStatus feed_end_;  // the source's status when reading ended
  int frames_read_ = 0;
  int peak_queued_ = 0;
  double newest_read_t_s_ = 0;
  double taken_t_s_ = 0;
  bool ended_behind_ = false;
};

}  // namespace heed::ui
