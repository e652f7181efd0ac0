// Recording a rendered demonstration, replaying it, and recovering it after
// the recorder was killed (issue 13, "What must hold").

#include "engine/session/session_recording.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/perception/desk_layout.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "tests/engine/io/fake_capture_pair.h"
#include "tests/engine/session/session_test_util.h"

namespace heed {
namespace {

// Frames of the clip the tests record: three seconds, the hand reaching for
// block 1 and starting to lift it.
constexpr int kClipFrames = 90;

SessionMetadata MetadataOf(const Scenario& scenario, const FrameSource& source) {
  SessionMetadata m;
  m.source = source.description();
  m.fps = source.fps();
  m.layout = DeskLayoutFromScenario(scenario);  // layout only, never the truth
  return m;
}

TEST(SessionReplay, ReplayReproducesTheRecordingExactly) {
  const Scenario scenario = testing::ShortScenario();
  const std::string dir = testing::FreshTempDir("session_replay");
  SimulatorSource simulator(scenario);
  testing::FramesOf source(&simulator, kClipFrames);
  const SessionMetadata metadata = MetadataOf(scenario, source);
  SessionWriter writer;
  ASSERT_TRUE(writer.Create(dir, metadata).ok());
  RecognitionSummary summary;
  const Status recorded = RecordSession(&source, metadata, &writer, &summary);
  ASSERT_TRUE(recorded.ok()) << recorded.message();

  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  EXPECT_TRUE(reader.finished());
  ASSERT_EQ(static_cast<int>(reader.frames().size()), kClipFrames);
  ASSERT_EQ(summary.frames, kClipFrames);
  ReplayReport report;
  const Status replayed = ReplaySession(&reader, &report);
  ASSERT_TRUE(replayed.ok()) << replayed.message();
  EXPECT_EQ(report.frames, summary.frames);
  EXPECT_EQ(report.differing_frames, 0) << report.ToJson().dump(1);
  EXPECT_TRUE(report.task_compared);
  EXPECT_TRUE(report.task_equal) << report.ToJson().dump(1);
  // The pipeline actually saw the desk (a replay of nothing would be
  // trivially equal): tags were detected and block 1 was tracked.
  SqliteStatement st(reader.db(), "SELECT COUNT(*) FROM detections");
  ASSERT_TRUE(st.Step());
  EXPECT_GT(st.Int(0), kClipFrames);
  SqliteStatement seen(reader.db(), "SELECT COUNT(*) FROM blocks WHERE block = 1 AND ever_seen = 1");
  ASSERT_TRUE(seen.Step());
  EXPECT_GT(seen.Int(0), 0);

  // `heed eval --replay-dir` reads the session's recorded stages as it
  // reads a trace, and recognises the same task from them.
  std::vector<RecordedFrame> stages;
  const Status read = ReadSessionRecordedFrames(dir, &stages);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(static_cast<int>(stages.size()), kClipFrames);
  for (int i = 0; i < kClipFrames; ++i) EXPECT_EQ(stages[i].relevance.frame, i);
  PipelineOptions options;
  ASSERT_TRUE(SessionPipelineOptions(metadata, &options));
  EXPECT_EQ(RecognizeRecorded(stages, options).script, summary.script);
  // A folder that is not a session is named.
  const Status bad = ReadSessionRecordedFrames(dir + "/left", &stages);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find(dir + "/left"), std::string::npos) << bad.message();
}

// Issue 13, live cameras: the right camera of a live pair stops after 20
// frames and comes back at frame 36 (the gap crosses a batch), and from
// frame 40 its times lag 50 ms. The recording goes on, the gap is stored
// as a gap (no pixels, the frame's flag), lagging pairs are flagged, and
// the session replays to the very same outputs.
TEST(SessionReplay, ACameraGapIsStoredAsAGapAndReplaysExactly) {
  constexpr int kFrames = 48, kStop = 20, kResume = 36, kLagFrom = 40;
  const Scenario scenario = testing::ShortScenario();
  const std::string dir = testing::FreshTempDir("session_gap");
  SimulatorSource simulator(scenario);
  testing::FakeCapturePair source([&](int i, StereoFrame* f) { return i < kFrames && simulator.Next(f); },
                                  kStop, kResume, 30, kLagFrom, 0.05);
  const SessionMetadata metadata = MetadataOf(scenario, simulator);
  SessionWriter writer;
  ASSERT_TRUE(writer.Create(dir, metadata).ok());
  std::vector<std::string> log;
  const Status recorded = RecordSession(&source, metadata, &writer, nullptr, {},
                                        [&](const std::string& line) { log.push_back(line); });
  ASSERT_TRUE(recorded.ok()) << recorded.message();
  EXPECT_EQ(writer.frames_committed(), kFrames);
  EXPECT_EQ(writer.gap_frames(), kResume - kStop);
  EXPECT_EQ(writer.unsynced_frames(), kFrames - kLagFrom);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].find("right camera stopped delivering at frame 20"), std::string::npos) << log[0];
  EXPECT_NE(log[1].find("right camera delivers again at frame 36"), std::string::npos) << log[1];

  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  EXPECT_EQ(reader.schema_version(), kSessionSchemaVersion);
  ASSERT_EQ(static_cast<int>(reader.frames().size()), kFrames);
  for (const SessionFrame& f : reader.frames()) {
    EXPECT_FALSE(f.missing[0]);
    EXPECT_EQ(f.missing[1], f.frame >= kStop && f.frame < kResume) << "frame " << f.frame;
    EXPECT_EQ(f.unsynced, f.frame >= kLagFrom) << "frame " << f.frame;
  }
  EXPECT_EQ(reader.gap_frames(), kResume - kStop);
  // The gap's frames hold the right camera's last image, frame 19's.
  StereoFrame before, in_gap, after;
  ASSERT_TRUE(reader.ReadFrame(kStop - 1, &before).ok());
  ASSERT_TRUE(reader.ReadFrame(kStop + 3, &in_gap).ok());
  ASSERT_TRUE(reader.ReadFrame(kResume, &after).ok());
  EXPECT_TRUE(in_gap.missing[1]);
  EXPECT_EQ(cv::norm(in_gap.image[1], before.image[1], cv::NORM_INF), 0);
  EXPECT_FALSE(after.missing[1]);
  // Nothing of the gap is stored: the right camera's chunks hold 16 frames
  // fewer than the left camera's.
  SqliteStatement gaps(reader.db(), "SELECT COUNT(*) FROM frames WHERE gap = 2");
  ASSERT_TRUE(gaps.Step());
  EXPECT_EQ(gaps.Int(0), kResume - kStop);
  if (reader.storage() == FrameStorage::kFfv1Matroska) {
    int counted[2] = {0, 0};
    for (int c = 0; c < 2; ++c) {
      for (int chunk = 0; chunk < 2; ++chunk) {
        cv::VideoCapture v(dir + "/" + kCameraFolders[c] + "/" + ChunkFileName(chunk), cv::CAP_FFMPEG);
        while (v.grab()) ++counted[c];
      }
    }
    EXPECT_EQ(counted[0], kFrames);
    EXPECT_EQ(counted[1], kFrames - (kResume - kStop));
  }

  ReplayReport report;
  const Status replayed = ReplaySession(&reader, &report);
  ASSERT_TRUE(replayed.ok()) << replayed.message();
  EXPECT_EQ(report.frames, kFrames);
  EXPECT_EQ(report.gap_frames, kResume - kStop);
  EXPECT_EQ(report.unsynced_frames, kFrames - kLagFrom);
  EXPECT_EQ(report.differing_frames, 0) << report.ToJson().dump(1);
  EXPECT_TRUE(report.task_equal);
  std::filesystem::remove_all(dir);
}

// Replay determinism on the second shared example (issue 13, "What must
// hold"), its first 45 frames to keep CI cheap: recorded and replayed, every
// frame's outputs and the task are the same. The whole of both examples is
// checked by the command in docs/session-format.md ("Replay determinism").
TEST(SessionReplay, Task2ExampleClipReplaysIdentically) {
  constexpr int kFrames = 45;
  const ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/task2-example.json");
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  const std::string dir = testing::FreshTempDir("session_task2");
  SimulatorSource simulator(loaded.scenario);
  testing::FramesOf source(&simulator, kFrames);
  const SessionMetadata metadata = MetadataOf(loaded.scenario, source);
  SessionWriter writer;
  ASSERT_TRUE(writer.Create(dir, metadata).ok());
  RecognitionSummary summary;
  const Status recorded = RecordSession(&source, metadata, &writer, &summary);
  ASSERT_TRUE(recorded.ok()) << recorded.message();
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  ReplayReport report;
  const Status replayed = ReplaySession(&reader, &report);
  ASSERT_TRUE(replayed.ok()) << replayed.message();
  EXPECT_EQ(report.frames, kFrames);
  EXPECT_EQ(report.differing_frames, 0) << report.ToJson().dump(1);
  ASSERT_TRUE(report.task_compared);
  EXPECT_TRUE(report.task_equal) << report.ToJson().dump(1);
  // Not a replay of nothing: the desk's tags were seen in both cameras.
  SqliteStatement cams(reader.db(), "SELECT COUNT(DISTINCT camera) FROM detections");
  ASSERT_TRUE(cams.Step());
  EXPECT_EQ(cams.Int(0), 2);
  std::filesystem::remove_all(dir);
}

TEST(SessionReplay, ReplayReportsADifference) {
  const std::string dir = testing::FreshTempDir("session_replaydiff");
  // Hand-made "recorded" outputs cannot be what the pipeline makes of
  // noise images: every frame must be reported as different.
  ASSERT_TRUE(testing::WriteTinySession(dir, 4).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  ReplayReport report;
  ASSERT_TRUE(ReplaySession(&reader, &report).ok());
  EXPECT_EQ(report.frames, 4);
  EXPECT_EQ(report.differing_frames, 4);
  ASSERT_FALSE(report.differences.empty());
  EXPECT_FALSE(report.differences[0].paths.empty());
  EXPECT_FALSE(report.identical());
}

// The recorder runs in a child process that reports each frame it has
// processed through a pipe; the parent kills it with SIGKILL mid-way, then
// reopens the session: every frame up to the last committed batch is there
// (at most one second lost) and replays to the same outputs. The child
// re-executes this test binary (environment HEED_SIGKILL_CHILD_DIR and
// _FD): a fork alone would inherit a renderer whose threads an earlier test
// of this process left behind, and hang.
TEST(SessionReplay, SurvivesSigkillMidRecording) {
  const Scenario scenario = testing::ShortScenario();
  if (const char* child_dir = std::getenv("HEED_SIGKILL_CHILD_DIR")) {
    const int fd = std::atoi(std::getenv("HEED_SIGKILL_CHILD_FD"));
    SimulatorSource simulator(scenario);
    testing::FramesOf source(&simulator, kClipFrames);
    const SessionMetadata metadata = MetadataOf(scenario, source);
    SessionWriter writer;
    if (!writer.Create(child_dir, metadata).ok()) ::_exit(2);
    RecordSession(&source, metadata, &writer, nullptr, [&](const FrameResult& r, const SessionWriter&) {
      const int frame = r.frame;
      if (::write(fd, &frame, sizeof frame) != sizeof frame) ::_exit(3);
      return true;
    });
    ::_exit(0);  // not reached when the parent kills it first
  }
  const std::string dir = testing::FreshTempDir("session_sigkill");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    ::setenv("HEED_SIGKILL_CHILD_DIR", dir.c_str(), 1);
    ::setenv("HEED_SIGKILL_CHILD_FD", std::to_string(fds[1]).c_str(), 1);
    ::execl("/proc/self/exe", "session_replay_test",
            "--gtest_filter=SessionReplay.SurvivesSigkillMidRecording", static_cast<char*>(nullptr));
    ::_exit(4);
  }
  ::close(fds[1]);
  int last = -1, frame = 0;
  const int kill_after = 70;  // mid-way through the clip, mid-batch
  while (last < kill_after && ::read(fds[0], &frame, sizeof frame) == sizeof frame) last = frame;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the recorder ended before it was killed";
  ASSERT_GE(last, kill_after);

  SessionReader reader;
  const Status opened = reader.Open(dir);
  ASSERT_TRUE(opened.ok()) << opened.message();
  EXPECT_TRUE(reader.recovered());
  EXPECT_NE(reader.message().find(std::to_string(reader.frames().size()) + " frames recovered"),
            std::string::npos)
      << reader.message();
  const int recovered = static_cast<int>(reader.frames().size());
  // At most one second (30 frames at 30 fps) of what was processed is lost.
  EXPECT_GE(recovered, last + 1 - 30) << "processed " << last + 1 << ", recovered " << recovered;
  EXPECT_LE(recovered, last + 1);
  for (int i = 0; i < recovered; ++i) EXPECT_EQ(reader.frames()[i].frame, i);
  ReplayReport report;
  const Status replayed = ReplaySession(&reader, &report);
  ASSERT_TRUE(replayed.ok()) << replayed.message();
  EXPECT_EQ(report.frames, recovered);
  EXPECT_EQ(report.differing_frames, 0) << report.ToJson().dump(1);
  EXPECT_FALSE(report.task_compared);
}

}  // namespace
}  // namespace heed
