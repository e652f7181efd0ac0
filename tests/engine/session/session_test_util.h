#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"
#include "engine/session/session.h"
#include "engine/sim/scenario.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_desk.h"

namespace heed::testing {

// The first shared example cut to one lift and set-down, rendered only up to
// FramesOf's limit, so a test renders a real demonstration quickly.
inline Scenario ShortScenario() {
  std::ifstream in(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["name"] = "task1-cut";
  j["script"] =
      nlohmann::json::parse(R"([{"grasp": 1}, {"lift": 0.06}, {"lower": true}, {"release": true}])");
  j["expected"] = nlohmann::json::parse(R"j({"actions": ["moveUp(1)", "moveDown(1)"], "registered": []})j");
  ScenarioLoadResult loaded = ParseScenario(j.dump(), "task1-cut");
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  return loaded.scenario;
}

// The first `limit` frames of another source (a scenario cut short).
class FramesOf : public FrameSource {
 public:
  FramesOf(FrameSource* source, int limit) : source_(source), limit_(limit) {}
  bool Next(StereoFrame* frame) override {
    if (delivered_ >= limit_) return false;
    if (!source_->Next(frame)) return false;
    ++delivered_;
    return true;
  }
  SourceStatus status() const override {
    return delivered_ >= limit_ ? SourceStatus{SourceState::kEndOfStream, "cut"} : source_->status();
  }
  std::string description() const override { return source_->description() + " (first frames)"; }
  double fps() const override { return source_->fps(); }
  int frame_count() const override { return limit_; }

 private:
  FrameSource* source_;
  int limit_;
  int delivered_ = 0;
};

// Hand-made frame `i`: noise images (so a lossy store would show) and a
// FrameResult with a TRV and a confidence that depend on i.
inline void MakeFrame(int i, StereoFrame* frame, FrameResult* result) {
  cv::RNG rng(100 + i);
  frame->index = i;
  frame->t_s = {i / 30.0, i / 30.0 + 0.001};
  for (auto& image : frame->image) {
    image.create(48, 64, CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  }
  *result = FrameResult();
  result->frame = i;
  result->t_s = frame->t_s[0];
  result->world.frame = i;
  result->world.t_s = frame->t_s[0];
  TrackedBlock b;
  b.id = 1;
  b.size_m = 0.05;
  b.ever_seen = true;
  b.seen_by = 2;
  b.position_in_world = Eigen::Vector3d(0.01 * i, 0.02, 0.025);
  result->world.blocks.push_back(b);
  result->relevance.frame = i;
  result->relevance.t_s = frame->t_s[0];
  result->relevance.trv[1] = 0.5 * i;
  result->relevance.stimulus[1] = 0.25;
  result->hammer.frame = i;
  result->hammer.t_s = frame->t_s[0];
  result->hammer.confidence["moveUp(1)"] = i;
  result->hammer.confidence["placeRightOf(1,4)"] = 2.0 * i;
}

inline SessionMetadata TinyMetadata() {
  SessionMetadata m;
  m.source = "hand-made frames";
  m.fps = 30;
  m.layout = TinyDeskLayout();
  return m;
}

// Writes a finished session of `n` hand-made frames into `dir`.
inline Status WriteTinySession(const std::string& dir, int n, SessionWriterOptions options = {}) {
  SessionWriter writer(options);
  if (Status s = writer.Create(dir, TinyMetadata()); !s.ok()) return s;
  for (int i = 0; i < n; ++i) {
    StereoFrame f;
    FrameResult r;
    MakeFrame(i, &f, &r);
    if (Status s = writer.Add(f, r); !s.ok()) return s;
  }
  return writer.Finish(RecognitionSummary(), {});
}

}  // namespace heed::testing
