#include "engine/pipeline/session_trace.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/pipeline/lagged_recognizer.h"
#include "engine/pipeline/recorded_replay.h"
#include "tests/engine/hammer/synthetic_demo.h"
#include "tests/support/temp_dir.h"

namespace heed {
namespace {

// Every trace these tests write goes into one fresh folder of this process.
std::string TempPath(const std::string& name) {
  static const std::string dir = testing::FreshTempDir("trace");
  return dir + "/" + name;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// Frames of the paper's task 2 from the recogniser tests' hand-made
// demonstration (a shake registers block 4; block 3 is moved; block 1 goes
// left of 4, then right of it).
std::vector<synthetic::DemoFrame> Task2Frames() {
  synthetic::SyntheticDemo demo = synthetic::Task2Desk();
  synthetic::ScriptTask2(demo);
  return demo.Render(7);
}

FrameResult ToFrameResult(const synthetic::DemoFrame& f) {
  FrameResult r;
  r.frame = f.world.frame;
  r.t_s = f.world.t_s;
  r.world = f.world;
  r.relevance = f.relevance;
  return r;
}

TEST(SessionTrace, RoundTripKeepsEverythingRecognitionReads) {
  FrameResult r;
  r.frame = 12;
  r.t_s = 0.4;
  r.world.frame = 12;
  r.world.t_s = 0.4;
  r.world.camera_pose_valid = {true, false};
  TrackedBlock a;
  a.id = 1;
  a.size_m = 0.054;
  a.position_in_world = {0.1 / 3, 0.2, 0.03};  // not a short decimal: round-trip precision
  a.velocity_mps = {0.01, 0, -0.02};
  a.seen_by = 1;
  a.ever_seen = true;
  TrackedBlock never;
  never.id = 2;
  never.size_m = 0.06;
  never.stale = true;
  r.world.blocks = {a, never};
  const Eigen::Vector3d line = Eigen::Vector3d(0.3, 0.4, -0.8).normalized();
  r.measurements.push_back(BlockMeasurement{1, a.position_in_world, 1, Ray3d{a.position_in_world, line}});
  r.relevance.frame = 12;
  r.relevance.t_s = 0.4;
  r.relevance.trv = {{1, 37.5}, {2, 0.0}};
  r.relevance.stimulus = {{1, 0.1 / 7}};  // eq. (1)'s I_m/S, round-trip precision
  r.relevance.relevant = {1};
  r.relevance.registered = {1};
  r.relevance.new_registrations = {{1, 12, 0.4}};
  r.relevance.shaking = {1};
  r.relevance.shake_start_frame = {{1, 3}};
  r.relevance.shakes_recognised = {1};
  const std::string path = TempPath("round_trip.trace.json");
  ASSERT_TRUE(WriteSessionTrace({FrameResultToTraceJson(r)}, path).ok());

  std::vector<RecordedFrame> frames;
  const Status st = ReadSessionTrace(path, &frames);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(frames.size(), 1u);
  const RecordedFrame& f = frames[0];
  EXPECT_EQ(f.world.frame, 12);
  EXPECT_EQ(f.world.t_s, 0.4);
  EXPECT_TRUE(f.world.camera_pose_valid[0]);
  EXPECT_FALSE(f.world.camera_pose_valid[1]);
  ASSERT_EQ(f.world.blocks.size(), 2u);
  const TrackedBlock& b = f.world.blocks[0];
  EXPECT_EQ(b.position_in_world, a.position_in_world);  // exactly
  EXPECT_EQ(b.velocity_mps, a.velocity_mps);
  EXPECT_EQ(b.size_m, 0.054);
  EXPECT_EQ(b.seen_by, 1);
  EXPECT_TRUE(b.ever_seen);
  EXPECT_TRUE(b.single_camera_line.isApprox(line));  // from the measurement
  EXPECT_FALSE(f.world.blocks[1].ever_seen);
  EXPECT_TRUE(f.world.blocks[1].stale);
  ASSERT_EQ(f.measurements.size(), 1u);
  ASSERT_TRUE(f.measurements[0].ray_in_world.has_value());
  EXPECT_EQ(f.relevance.trv.at(1), 37.5);
  EXPECT_EQ(f.relevance.relevant, std::vector<int>{1});
  EXPECT_EQ(f.relevance.registered, std::vector<int>{1});
  ASSERT_EQ(f.relevance.new_registrations.size(), 1u);
  EXPECT_EQ(f.relevance.new_registrations[0].frame, 12);
  EXPECT_EQ(f.relevance.shaking, std::vector<int>{1});
  EXPECT_EQ(f.relevance.shake_start_frame.at(1), 3);
  EXPECT_EQ(f.relevance.shakes_recognised, std::vector<int>{1});
  EXPECT_EQ(f.relevance.stimulus, r.relevance.stimulus);  // exactly
}

// A knocked camera's state (TableRegistration) goes through the trace, so a
// replay can tell when perception saw it move and re-registered it.
TEST(SessionTrace, AKnockedCamerasStateRoundTrips) {
  FrameResult moving;
  moving.world.frame = 3;
  moving.world.camera_moving = {false, true};
  FrameResult settled;
  settled.world.frame = 4;
  settled.world.camera_reregistered = {false, true};
  settled.world.camera_moved_at_s = {0.0, 0.0667};
  FrameResult still;
  still.world.frame = 5;
  const std::string path = TempPath("knock.trace.json");
  ASSERT_TRUE(WriteSessionTrace({FrameResultToTraceJson(moving), FrameResultToTraceJson(settled),
                                 FrameResultToTraceJson(still)},
                                path)
                  .ok());
  EXPECT_FALSE(FrameResultToTraceJson(still).contains("camera_moving"));  // a still rig's trace as before
  std::vector<RecordedFrame> frames;
  ASSERT_TRUE(ReadSessionTrace(path, &frames).ok());
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[0].world.camera_moving[1]);
  EXPECT_FALSE(frames[0].world.camera_moving[0]);
  EXPECT_FALSE(frames[0].world.camera_reregistered[1]);
  EXPECT_TRUE(frames[1].world.camera_reregistered[1]);
  EXPECT_EQ(frames[1].world.camera_moved_at_s[1], 0.0667);
  EXPECT_FALSE(frames[2].world.camera_moving[1]);
}

// Traces written before the per-block stimulus was recorded stay readable:
// their stimulus is empty (RecognizeAgain then keeps their TRVs).
TEST(SessionTrace, TracesWithoutTheStimulusStayReadable) {
  FrameResult r;
  r.relevance.trv = {{1, 12.0}};
  r.relevance.stimulus = {{1, 0.5}};
  nlohmann::json frame = FrameResultToTraceJson(r);
  ASSERT_TRUE(frame["relevance"].contains("stimulus"));
  frame["relevance"].erase("stimulus");
  const std::string path = TempPath("old.trace.json");
  ASSERT_TRUE(WriteSessionTrace({frame}, path).ok());
  std::vector<RecordedFrame> frames;
  const Status st = ReadSessionTrace(path, &frames);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].relevance.stimulus.empty());
  EXPECT_EQ(frames[0].relevance.trv.at(1), 12.0);
}

TEST(SessionTrace, RefusesFilesThatAreNotTracesNamingWhereTheyAreWrong) {
  std::vector<RecordedFrame> frames;
  const std::string missing = TempPath("no_such.trace.json");
  std::remove(missing.c_str());
  Status st = ReadSessionTrace(missing, &frames);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("no_such.trace.json"), std::string::npos);

  const std::string not_json = TempPath("not_json.trace.json");
  WriteText(not_json, "{\"format\": ");
  st = ReadSessionTrace(not_json, &frames);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not JSON"), std::string::npos) << st.message();

  const std::string other = TempPath("other.trace.json");
  WriteText(other, "{\"frames\": [{}]}");
  st = ReadSessionTrace(other, &frames);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not a session trace"), std::string::npos) << st.message();

  // Issue 13: a "format" that is not a string threw outside the error path.
  const std::string numeric_format = TempPath("numeric_format.trace.json");
  WriteText(numeric_format, "{\"format\": 1, \"frames\": [{}]}");
  EXPECT_NO_THROW(st = ReadSessionTrace(numeric_format, &frames));
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not a session trace"), std::string::npos) << st.message();

  // A number beyond a double is nlohmann's out_of_range, not a parse_error:
  // it escaped the reader's catch and ended the program.
  const std::string huge = TempPath("huge_number.trace.json");
  WriteText(huge, "{\"format\": \"heed-trace/1\", \"frames\": [{\"t\": 1e400}]}");
  EXPECT_NO_THROW(st = ReadSessionTrace(huge, &frames));
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("huge_number.trace.json"), std::string::npos) << st.message();
  std::remove(huge.c_str());

  FrameResult r = ToFrameResult(Task2Frames().front());
  nlohmann::json frame = FrameResultToTraceJson(r);
  frame.erase("t");
  const std::string broken = TempPath("broken.trace.json");
  ASSERT_TRUE(WriteSessionTrace({FrameResultToTraceJson(r), frame}, broken).ok());
  st = ReadSessionTrace(broken, &frames);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("frames[1]"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("\"t\""), std::string::npos) << st.message();
}

TEST(SessionTraceWriter, StreamedTraceReadsBackLikeTheWholeOne) {
  const auto demo = Task2Frames();
  std::vector<nlohmann::json> whole;
  const std::string streamed = TempPath("streamed.trace.json");
  std::remove(streamed.c_str());
  SessionTraceWriter writer;
  ASSERT_TRUE(writer.Open(streamed).ok());
  for (const auto& f : demo) {
    whole.push_back(FrameResultToTraceJson(ToFrameResult(f)));
    ASSERT_TRUE(writer.Append(whole.back()).ok());
    // Nothing at the final path until Close: a reader never sees half a trace.
    ASSERT_FALSE(std::ifstream(streamed).good());
  }
  ASSERT_TRUE(writer.Close().ok());
  const std::string at_once = TempPath("at_once.trace.json");
  ASSERT_TRUE(WriteSessionTrace(whole, at_once).ok());
  std::ifstream a(streamed), b(at_once);
  EXPECT_EQ(nlohmann::json::parse(a), nlohmann::json::parse(b));
  std::vector<RecordedFrame> recorded;
  const Status st = ReadSessionTrace(streamed, &recorded);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(recorded.size(), demo.size());
}

TEST(SessionTraceWriter, AbandonedOrEmptyTraceLeavesNoFile) {
  const std::string path = TempPath("abandoned.trace.json");
  std::remove(path.c_str());
  {
    SessionTraceWriter writer;
    ASSERT_TRUE(writer.Open(path).ok());
    ASSERT_TRUE(writer.Append(FrameResultToTraceJson(ToFrameResult(Task2Frames().front()))).ok());
  }  // destroyed without Close: the run failed
  EXPECT_FALSE(std::ifstream(path).good());
  SessionTraceWriter empty;
  ASSERT_TRUE(empty.Open(path).ok());
  const Status st = empty.Close();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("no frames"), std::string::npos) << st.message();
  EXPECT_FALSE(std::ifstream(path).good());
  SessionTraceWriter nowhere;
  const Status bad = nowhere.Open("/nonexistent-dir/x.trace.json");
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("/nonexistent-dir/x.trace.json"), std::string::npos) << bad.message();
}

TEST(RecordedReplay, RecognisesWhatTheLiveRecognizerDid) {
  const auto demo = Task2Frames();
  PipelineOptions options;
  LaggedRecognizer live(options.gap_bridge, options.hammer);
  std::vector<nlohmann::json> trace;
  for (const auto& f : demo) {
    live.Push(f.world, f.relevance);
    trace.push_back(FrameResultToTraceJson(ToFrameResult(f)));
  }
  live.Finish();
  const std::string path = TempPath("task2.trace.json");
  ASSERT_TRUE(WriteSessionTrace(trace, path).ok());
  std::vector<RecordedFrame> recorded;
  ASSERT_TRUE(ReadSessionTrace(path, &recorded).ok());

  const RecognitionSummary replayed = RecognizeRecorded(recorded, options);
  std::vector<std::string> live_script;
  for (const auto& a : live.actions()) live_script.push_back(a.ToString());
  ASSERT_FALSE(live_script.empty());
  EXPECT_EQ(replayed.script, live_script);
  EXPECT_EQ(replayed.registered, std::vector<int>{4});
  EXPECT_EQ(replayed.frames, static_cast<int>(demo.size()));
}

TEST(RecordedReplay, AblationsApplyToTheRecordedRelevance) {
  RelevanceFrame r;
  r.trv = {{1, 40.0}, {3, 2.0}, {4, 0.5}};
  r.relevant = {1, 4};
  r.registered = {4};
  r.new_registrations = {{4, 10, 0.33}};
  r.shaking = {4};
  r.shakes_recognised = {4};
  PipelineOptions options;
  RelevanceFrame same = ReapplyRelevanceOptions(r, options.relevance);
  EXPECT_EQ(same.relevant, (std::vector<int>{1, 4}));
  EXPECT_EQ(same.registered, std::vector<int>{4});

  ASSERT_TRUE(ApplyAblation("trv", &options));
  const RelevanceFrame no_trv = ReapplyRelevanceOptions(r, options.relevance);
  EXPECT_EQ(no_trv.relevant, (std::vector<int>{1, 3, 4}));  // every block

  PipelineOptions no_registration_options;
  ASSERT_TRUE(ApplyAblation("registration", &no_registration_options));
  const RelevanceFrame no_registration = ReapplyRelevanceOptions(r, no_registration_options.relevance);
  EXPECT_EQ(no_registration.relevant, std::vector<int>{1});
  EXPECT_TRUE(no_registration.registered.empty());
  EXPECT_TRUE(no_registration.new_registrations.empty());
  // The shake is still a gesture, not an action.
  EXPECT_EQ(no_registration.shakes_recognised, std::vector<int>{4});
  EXPECT_EQ(no_registration.shaking, std::vector<int>{4});
}

}  // namespace
}  // namespace heed
