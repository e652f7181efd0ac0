#include "engine/pipeline/pipeline.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <stdexcept>

#include "engine/core/cpu_clock.h"
#include "engine/core/options_check.h"

namespace heed {

bool PipelineOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  std::string inner;
  if (!perception.Check(&inner)) {
    *error = "perception." + inner;
    return false;
  }
  if (!saliency.Check(&inner)) {
    *error = "saliency." + inner;
    return false;
  }
  if (!relevance.Check(&inner)) {
    *error = "relevance." + inner;
    return false;
  }
  if (!gap_bridge.Check(&inner)) {
    *error = "gap_bridge." + inner;
    return false;
  }
  if (!hammer.Check(&inner)) {
    *error = "hammer." + inner;
    return false;
  }
  if (!questions.Check(&inner)) {
    *error = "questions." + inner;
    return false;
  }
  if (!live.Check(&inner)) {
    *error = "live." + inner;
    return false;
  }
  return true;
}

const char kAblationNames[] = "trv, registration, trv-persist, trv-knock, gate, impulse";

bool ApplyAblation(const std::string& name, PipelineOptions* options) {
  if (name.empty()) return true;
  // Several at once, comma-separated ("trv,impulse").
  const size_t comma = name.find(',');
  if (comma != std::string::npos) {
    return ApplyAblation(name.substr(0, comma), options) && ApplyAblation(name.substr(comma + 1), options);
  }
  if (name == "trv") {
    options->relevance.use_trv = false;
    return true;
  }
  if (name == "registration") {
    options->relevance.use_registration = false;
    return true;
  }
  if (name == "trv-persist") {
    // Heed's TRV form off (TrvIntegrator): eq. (1) credited frame by
    // frame, as the paper reads literally.
    options->relevance.persist_s = 0.0;
    options->relevance.confirm_by_displacement = false;
    return true;
  }
  if (name == "trv-knock") {
    // Confirmation by any displacement: a knock's slide counts as one a
    // grasp gives (RelevanceOptions::confirm_deliberate off).
    options->relevance.confirm_deliberate = false;
    return true;
  }
  if (name == "gate") {
    options->hammer.gate_models = false;
    return true;
  }
  if (name == "impulse") {
    options->hammer.impulse_max_s = 0;
    return true;
  }
  return false;
}

namespace {
const PipelineOptions& Checked(const PipelineOptions& options) {
  CheckOptionsOrThrow(options, "PipelineOptions");
  return options;
}
// The live view's HAMMER runs with no lag, so it knows no relevance ahead
// of the frame it decides: gating its models would lose every lift that
// precedes the TRV's rise. Its actions are provisional; the lagged
// recogniser, which gates, decides.
HammerOptions LiveHammerOptions(HammerOptions options) {
  options.gate_models = false;
  return options;
}
}  // namespace

Pipeline::Pipeline(const DeskLayout& layout, PipelineOptions options)
    : options_(Checked(options)),
      perception_(layout, options_.perception),
      saliency_{std::make_unique<MotionSaliency>(options_.saliency),
                std::make_unique<MotionSaliency>(options_.saliency)},
      relevance_(options_.relevance),
      recognizer_(options_.gap_bridge, options_.hammer),
      live_hammer_(LiveHammerOptions(options_.hammer)),
      live_reconciler_(options_.live) {
  if (options_.parallel) {
    for (auto& worker : saliency_workers_) worker = std::make_unique<WorkerThread>();
  }
}

FrameResult Pipeline::Process(const StereoFrame& frame) {
  if (finished_) throw std::logic_error("Pipeline::Process after Finish");
  FrameResult result;
  result.frame = frame.index;
  result.t_s = frame.t_s[0];
  // Saliency needs only the images, so both cameras' flow runs beside
  // perception; relevance then needs both.
  std::array<SaliencyResult, 2> saliency;
  if (options_.parallel) {
    for (int c = 0; c < 2; ++c) {
      saliency_workers_[c]->Post([&, c] { saliency[c] = saliency_[c]->Process(frame.image[c]); });
    }
    // Both workers are waited for even when perception throws: their jobs
    // refer to this frame.
    std::exception_ptr failure;
    try {
      result.world = perception_.Process(frame);
    } catch (...) {
      failure = std::current_exception();
    }
    for (auto& worker : saliency_workers_) {
      try {
        worker->Wait();
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
  } else {
    saliency[0] = saliency_[0]->Process(frame.image[0]);
    saliency[1] = saliency_[1]->Process(frame.image[1]);
    result.world = perception_.Process(frame);
  }
  result.measurements = perception_.diagnostics().measurements;
  desk_watch_.Observe(result.world);
  std::array<cv::Mat, 2> maps;
  for (int c = 0; c < 2; ++c) {
    if (!saliency[c].status.ok()) {
      throw std::runtime_error("saliency of camera " + std::to_string(c) + ", frame " +
                               std::to_string(frame.index) + ": " + saliency[c].status.message());
    }
    maps[c] = saliency[c].saliency;
  }
  // The flow goes along: a block shaken in the hand is often hidden from
  // the tag detector, and its shake shows in the flow inside its outline.
  // MotionSaliency makes the input-resolution flow only when asked: asked
  // here, before the TRV's clock, and counted in the saliency stage below.
  const std::array<cv::Mat, 2> flows = {saliency_[0]->flow(), saliency_[1]->flow()};
  const double trv_start_s = ThreadCpuSeconds();
  result.relevance = relevance_.Update(result.world, maps, flows);
  stage_times_.trv_s = ThreadCpuSeconds() - trv_start_s;
  result.hammer = recognizer_.Push(result.world, result.relevance);
  double live_hammer_s = 0;
  if (options_.live_recognition) {
    const double live_start_s = ThreadCpuSeconds();
    const HammerFrame now = live_hammer_.Update(result.world, result.relevance);
    live_hammer_s = ThreadCpuSeconds() - live_start_s;
    result.live =
        live_reconciler_.Update(now, live_hammer_.actions(), result.hammer.frame, recognizer_.actions());
  } else {
    result.live.frame = result.frame;
    for (const RecognizedAction& a : recognizer_.actions()) {
      result.live.actions.push_back({a, LiveActionStatus::kConfirmed, false});
    }
  }
  const PerceptionDiagnostics& seen = perception_.diagnostics();
  stage_times_.tag_detection_s = seen.detection_cpu_s[0] + seen.detection_cpu_s[1];
  stage_times_.pose_fusion_s = seen.pose_fusion_cpu_s;
  stage_times_.tracking_s = seen.tracking_cpu_s;
  stage_times_.flow_s = saliency_[0]->last_flow_cpu_s() + saliency_[1]->last_flow_cpu_s();
  stage_times_.saliency_s = saliency_[0]->last_cpu_s() + saliency_[1]->last_cpu_s() - stage_times_.flow_s +
                            saliency_[0]->last_flow_upsample_cpu_s() +
                            saliency_[1]->last_flow_upsample_cpu_s();
  stage_times_.bridge_s = recognizer_.last_bridge_cpu_s();
  // Both HAMMERs: the lagged one and the zero-lag one of the live view.
  stage_times_.hammer_s = recognizer_.last_hammer_cpu_s() + live_hammer_s;
  if (options_.keep_saliency) result.saliency = maps;
  if (options_.keep_view) {
    // Cloned: a source may reuse its buffers for the next pair.
    for (int c = 0; c < 2; ++c) result.image[c] = frame.image[c].clone();
    result.detections = perception_.diagnostics().detections;
    for (int c = 0; c < 2; ++c) result.camera_from_world[c] = perception_.camera_from_world(c);
  }
  ++frames_;
  return result;
}

RecognitionSummary SummarizeRecognition(const std::vector<RecognizedAction>& actions,
                                        const std::vector<RegistrationEvent>& registrations, int frames) {
  RecognitionSummary summary;
  summary.actions = actions;
  for (const auto& a : summary.actions) summary.script.push_back(a.ToString());
  summary.registrations = registrations;
  for (const auto& r : summary.registrations) summary.registered.push_back(r.block);
  std::sort(summary.registered.begin(), summary.registered.end());
  summary.registered.erase(std::unique(summary.registered.begin(), summary.registered.end()),
                           summary.registered.end());
  summary.frames = frames;
  return summary;
}

const std::vector<HammerFrame>& Pipeline::final_frames() const { return recognizer_.flushed_frames(); }

RecognitionSummary Pipeline::Finish() {
  recognizer_.Finish();
  finished_ = true;
  const std::vector<HammerFrame>& tail = recognizer_.flushed_frames();
  final_live_.frame = tail.empty() ? -1 : tail.back().frame;
  if (!tail.empty()) final_live_.confidence = tail.back().confidence;
  for (const RecognizedAction& a : recognizer_.actions()) {
    final_live_.actions.push_back({a, LiveActionStatus::kConfirmed, false});
  }
  RecognitionSummary summary =
      SummarizeRecognition(recognizer_.actions(), relevance_.registrations(), frames_);
  AskRecognitionQuestions(recognizer_, options_, &summary);
  summary.start_desk = desk_watch_.start();
  summary.end_desk = desk_watch_.end();
  return summary;
}

void AskRecognitionQuestions(const LaggedRecognizer& recognizer, const PipelineOptions& options,
                             RecognitionSummary* summary) {
  QuestionOptions asking = options.questions;
  asking.relevance_threshold = options.relevance.threshold;
  asking.epsilon = options.hammer.epsilon;
  asking.place_gap_m = options.hammer.forward.place_gap_m;
  summary->questions = AskQuestions(recognizer.actions(), recognizer.impulses(), recognizer.peak_trv(),
                                    summary->registered, asking, &recognizer.evidence());
}

}  // namespace heed
