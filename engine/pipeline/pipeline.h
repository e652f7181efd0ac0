#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/worker_thread.h"
#include "engine/hammer/hammer.h"
#include "engine/hammer/questions.h"
#include "engine/io/stereo_frame.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/perceived_desk.h"
#include "engine/perception/perception.h"
#include "engine/perception/stale_gap_bridge.h"
#include "engine/perception/world_state.h"
#include "engine/pipeline/lagged_recognizer.h"
#include "engine/pipeline/live_recognition.h"
#include "engine/pipeline/live_reconciler.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/relevance/relevance_tracker.h"
#include "engine/saliency/motion_saliency.h"

namespace heed {

// Options of every stage, in data-flow order (architecture.md).
struct PipelineOptions {
  PerceptionOptions perception;
  MotionSaliencyOptions saliency;
  RelevanceOptions relevance;
  // Recognition runs this many frames behind perception, so that a block
  // hidden while it moved (under the hand, or its tags blurred) has the
  // hidden part of its track filled in before HAMMER judges it.
  StaleGapBridgeOptions gap_bridge;
  HammerOptions hammer;
  // When to ask the teacher (RecognitionSummary::questions). Its
  // relevance_threshold is taken from relevance.threshold.
  QuestionOptions questions;
  // Live recognition (FrameResult::live): a second HAMMER, with no lag,
  // fed each frame as perception produces it, whose actions are shown
  // provisional until the lagged one confirms them. It never changes the
  // lagged (final) recognition. Default true; false leaves
  // FrameResult::live with the confirmed actions only and no confidences.
  bool live_recognition = true;
  LiveReconcilerOptions live;
  // Compute each camera's saliency on its own thread, beside perception
  // (architecture.md, Threads). Default true; false runs everything on the
  // calling thread.
  bool parallel = true;
  // Keep the saliency maps in FrameResult (the GUI shows them; batch
  // evaluation does not need them). Default true.
  bool keep_saliency = true;
  // Keep the camera images, the tag detections and the camera poses in
  // FrameResult, for views that draw what perception saw (the teaching
  // station, `heed render`). Default false.
  bool keep_view = false;
  bool Check(std::string* error) const;
};

// Turns an ablation name of `heed eval --ablate` into the option change:
// "trv" (every block relevant), "registration" (shaking registers
// nothing), "trv-persist" (Heed's TRV form off: eq. 1 credited frame
// by frame, persist_s 0 and no confirm_by_displacement), "trv-knock"
// (any displacement confirms a run, not only a lift or one beyond a
// knock's reach: confirm_deliberate off), "gate" (HAMMER makes models for every manipulated
// block), "impulse" (no impulse rule: a bump's slide is a move), or
// several comma-separated; false for an unknown name.
bool ApplyAblation(const std::string& name, PipelineOptions* options);
// The names ApplyAblation knows, for messages: "trv, registration, ...".
// (EvaluatorOptions::Check keeps its own set: engine/eval does not link the
// pipeline.)
extern const char kAblationNames[];

// Everything the stages produced for one frame pair.
struct FrameResult {
  int frame = 0;
  double t_s = 0;
  WorldState world;
  // Perception's per-block estimates of this frame, before tracking.
  std::vector<BlockMeasurement> measurements;
  std::array<cv::Mat, 2> saliency;  // CV_32F [0, 1]; empty unless kept
  // Only with PipelineOptions::keep_view: both camera images (8-bit BGR,
  // copies of the source's pair), every tag found in each, and each
  // camera's pose from the table markers (nullopt before the first).
  std::array<cv::Mat, 2> image;
  std::array<std::vector<TagDetection>, 2> detections;
  std::array<std::optional<Rigid3d>, 2> camera_from_world;
  RelevanceFrame relevance;
  // HAMMER's view runs options.gap_bridge.lag_frames behind: this is its
  // frame hammer.frame (hammer.frame is -1 while the lag fills).
  HammerFrame hammer;
  // What is known at this frame, without the lag: a zero-lag HAMMER's
  // confidences at `frame` and the actions so far, provisional until the
  // lagged recogniser confirms them (live_recognition.h).
  LiveRecognitionFrame live;
};

// CPU seconds each stage took on the last frame pair, both cameras
// together, each measured on the thread that ran it (`heed bench`).
struct PipelineStageTimes {
  double tag_detection_s = 0;
  double pose_fusion_s = 0;  // camera poses, block estimates, ray fusion
  double tracking_s = 0;
  double flow_s = 0;
  double saliency_s = 0;  // the Itti-Koch channel around the flow
  double trv_s = 0;       // relevance: TRV eq. (1) and shake registration
  double bridge_s = 0;    // the stale-gap bridge
  double hammer_s = 0;    // HAMMER eq. (2)-(3)
};

// The recognised demonstration.
struct RecognitionSummary {
  std::vector<RecognizedAction> actions;
  std::vector<std::string> script;  // actions as "moveUp(1)", in order
  std::vector<int> registered;      // sorted
  std::vector<RegistrationEvent> registrations;
  int frames = 0;
  // Where the recogniser is unsure (engine/hammer/questions.h): the script
  // keeps its best reading, the teacher is asked.
  std::vector<Question> questions;
  // The desk as perception saw it when the demonstration started and when
  // it ended (DeskWatch): an exported task's desk and the "end of
  // demonstration" drawing are these, for every frame source.
  PerceivedDesk start_desk;
  PerceivedDesk end_desk;
};

// The summary of a run: the actions' scripts and the registered set.
RecognitionSummary SummarizeRecognition(const std::vector<RecognizedAction>& actions,
                                        const std::vector<RegistrationEvent>& registrations, int frames);

// Fills summary->questions from the finished recogniser (its actions,
// impulses and the blocks' peak TRVs) with `options`' thresholds.
void AskRecognitionQuestions(const LaggedRecognizer& recognizer, const PipelineOptions& options,
                             RecognitionSummary* summary);

// One frame pair through every stage: perception, motion saliency,
// relevance (eq. 1, registration), HAMMER (eq. 2-3). The one place that
// knows the order. The GUI, the recorder and the evaluator all drive this
// same object, so they see the same task for the same frames.
class Pipeline {
 public:
  Pipeline(const DeskLayout& layout, PipelineOptions options = {});

  FrameResult Process(const StereoFrame& frame);
  // Ends the stream: flushes the recogniser's open episodes.
  RecognitionSummary Finish();
  // After Finish: the lagged recogniser's HammerFrames of the frames the
  // stream's end flushed (the last lag_frames frames, oldest first), which
  // Process never returned. Empty before Finish.
  const std::vector<HammerFrame>& final_frames() const;
  // After Finish: what FrameResult::live would be after the last frame,
  // every action confirmed (the lagged HAMMER's confidences at the last
  // frame). Empty (frame -1) before Finish.
  const LiveRecognitionFrame& final_live() const { return final_live_; }

  const PipelineOptions& options() const { return options_; }
  const Perception& perception() const { return perception_; }
  const PipelineStageTimes& last_stage_times() const { return stage_times_; }

 private:
  PipelineOptions options_;
  Perception perception_;
  // One instance per camera: each keeps its own previous frame and flow
  // state and is used from one thread at a time.
  std::array<std::unique_ptr<MotionSaliency>, 2> saliency_;
  // With options.parallel: one long-lived thread per camera for its
  // saliency (no thread created per frame).
  std::array<std::unique_ptr<WorkerThread>, 2> saliency_workers_;
  RelevanceTracker relevance_;
  LaggedRecognizer recognizer_;
  DeskWatch desk_watch_;
  // Zero-lag HAMMER for the live view, and what reconciles it with the
  // lagged one.
  Hammer live_hammer_;
  LiveReconciler live_reconciler_;
  LiveRecognitionFrame final_live_;
  int frames_ = 0;
  bool finished_ = false;
  PipelineStageTimes stage_times_;
};

}  // namespace heed
