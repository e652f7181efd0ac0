#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/io/camera_gap_monitor.h"
#include "engine/io/capture_source.h"
#include "engine/io/image_folder_source.h"
#include "tests/engine/io/fake_capture_pair.h"
#include "tests/support/temp_dir.h"

namespace heed {
namespace {

namespace fs = std::filesystem;

// Every file these tests write goes into one fresh folder of this process.
std::string TempPath(const std::string& name) {
  static const std::string dir = testing::FreshTempDir("io");
  return dir + "/" + name;
}

cv::Mat Numbered(int i) {
  cv::Mat m(96, 128, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::rectangle(m, cv::Rect(8 + 4 * i, 20, 20, 20), cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}

// A tiny MJPG .avi of `frames` frames (Debian's OpenCV writes this).
std::string WriteVideo(const std::string& name, int frames, double fps = 30) {
  const std::string path = TempPath(name);
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(128, 96));
  EXPECT_TRUE(writer.isOpened()) << "cannot write " << path;
  for (int i = 0; i < frames; ++i) writer.write(Numbered(i));
  return path;
}

TEST(VideoFileSource, ReadsPairsWithTimestampsUntilACleanEnd) {
  VideoFileSource source(WriteVideo("a.avi", 5), WriteVideo("b.avi", 5));
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  EXPECT_NEAR(source.fps(), 30, 1e-6);
  StereoFrame frame;
  int n = 0;
  while (source.Next(&frame)) {
    EXPECT_EQ(frame.index, n);
    EXPECT_EQ(frame.image[0].size(), cv::Size(128, 96));
    EXPECT_EQ(frame.image[1].type(), CV_8UC3);
    EXPECT_NEAR(frame.t_s[0], n / 30.0, 1e-3);
    EXPECT_NEAR(frame.t_s[1], n / 30.0, 1e-3);
    ++n;
  }
  EXPECT_EQ(n, 5);
  EXPECT_TRUE(source.status().ended()) << source.status().message;
  EXPECT_TRUE(source.warnings().empty()) << source.warnings()[0];
}

TEST(VideoFileSource, OneSideEndingEarlyIsAnErrorNamingTheFileAndTheFrame) {
  const std::string right = WriteVideo("short.avi", 3);
  const std::string left = WriteVideo("long.avi", 6);
  VideoFileSource source(left, right);
  StereoFrame frame;
  int n = 0;
  while (source.Next(&frame)) ++n;
  EXPECT_EQ(n, 3);
  ASSERT_TRUE(source.status().failed()) << source.status().message;
  EXPECT_NE(source.status().message.find("right video " + right + ": ends at frame 3"), std::string::npos)
      << source.status().message;
  EXPECT_EQ(source.status().message.find("left video " + left + ": ends"), std::string::npos)
      << source.status().message;
  EXPECT_FALSE(source.Next(&frame));  // stays failed
  // The left side short is named just the same.
  VideoFileSource other(WriteVideo("short2.avi", 2), WriteVideo("long2.avi", 4));
  while (other.Next(&frame)) {
  }
  ASSERT_TRUE(other.status().failed());
  EXPECT_NE(other.status().message.find("left video " + TempPath("short2.avi") + ": ends at frame 2"),
            std::string::npos)
      << other.status().message;
  for (const char* name : {"short.avi", "long.avi", "short2.avi", "long2.avi"}) fs::remove(TempPath(name));
}

TEST(VideoFileSource, TwoFilesAtDifferentFrameRatesAreRefusedNamingBoth) {
  const std::string left = WriteVideo("rate30.avi", 4, 30);
  const std::string right = WriteVideo("rate15.avi", 4, 15);
  VideoFileSource source(left, right);
  ASSERT_TRUE(source.status().failed());
  EXPECT_EQ(source.status().message, "right video " + right + ": 15 frames/s while left video " + left +
                                         " is at 30 frames/s (both must be recorded at one rate)");
  StereoFrame frame;
  EXPECT_FALSE(source.Next(&frame));
  for (const char* name : {"rate30.avi", "rate15.avi"}) fs::remove(TempPath(name));
}

TEST(VideoFileSource, TwoFilesOfDifferentLengthsAreNamedWhenOpened) {
  const std::string left = WriteVideo("len6.avi", 6);
  const std::string right = WriteVideo("len4.avi", 4);
  VideoFileSource source(left, right);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  ASSERT_EQ(source.warnings().size(), 1u);
  EXPECT_EQ(source.warnings()[0], "right video " + right + " has 4 frames and left video " + left +
                                      " 6: the demonstration is read up to the shorter one's end");
  EXPECT_EQ(source.frame_count(), 4);
  // Equal lengths say nothing.
  VideoFileSource same(WriteVideo("len4b.avi", 4), right);
  EXPECT_TRUE(same.warnings().empty());
  for (const char* name : {"len6.avi", "len4.avi", "len4b.avi"}) fs::remove(TempPath(name));
}

TEST(RecordedFrameTime, AFileWithoutTimestampsIsTakenAtTheNominalRate) {
  bool fell_back = false;
  // Timed frames keep the container's time.
  EXPECT_DOUBLE_EQ(RecordedFrameTime(0, 0, 30, 0, &fell_back), 0.0);
  EXPECT_DOUBLE_EQ(RecordedFrameTime(40, 1, 25, 0, &fell_back), 0.04);
  EXPECT_FALSE(fell_back);
  // No time after the first frame (0, or no later than the one before).
  EXPECT_DOUBLE_EQ(RecordedFrameTime(0, 3, 30, 0, &fell_back), 0.1);
  EXPECT_TRUE(fell_back);
  fell_back = false;
  EXPECT_DOUBLE_EQ(RecordedFrameTime(40, 2, 25, 0.04, &fell_back), 0.08);
  EXPECT_TRUE(fell_back);
}

TEST(VideoFileSource, BothSidesEndingTogetherIsACleanEnd) {
  VideoFileSource source(WriteVideo("same_a.avi", 3), WriteVideo("same_b.avi", 3));
  StereoFrame frame;
  while (source.Next(&frame)) {
  }
  EXPECT_TRUE(source.status().ended()) << source.status().message;
  for (const char* name : {"same_a.avi", "same_b.avi"}) fs::remove(TempPath(name));
}

// Frames 0..n-1 of two distinct numbered images per side.
testing::FakeCapturePair::Provider NumberedPairs(int n) {
  return [n](int i, StereoFrame* f) {
    if (i >= n) return false;
    f->index = i;
    f->t_s = {i / 30.0, i / 30.0};
    f->image = {Numbered(i), Numbered(i + 10)};
    return true;
  };
}

TEST(CapturePairSource, ALiveCameraThatStopsIsAGapWithItsLastImageHeld) {
  // The right camera delivers frames 0..2, nothing on 3..5, then again.
  testing::FakeCapturePair source(NumberedPairs(8), 3, 6);
  CameraGapMonitor monitor;
  std::vector<std::string> log;
  StereoFrame frame;
  int n = 0;
  while (source.Next(&frame)) {
    for (const auto& line : monitor.Update(frame)) log.push_back(line);
    ASSERT_EQ(frame.index, n);
    const bool gap = n >= 3 && n < 6;
    EXPECT_FALSE(frame.missing[0]);
    EXPECT_EQ(frame.missing[1], gap) << "frame " << n;
    // The left camera goes on; the right one holds frame 2's image.
    EXPECT_EQ(cv::norm(frame.image[0], Numbered(n), cv::NORM_INF), 0) << "frame " << n;
    EXPECT_EQ(cv::norm(frame.image[1], Numbered((gap ? 2 : n) + 10), cv::NORM_INF), 0) << "frame " << n;
    // The clock keeps running through the gap.
    EXPECT_NEAR(frame.t_s[1], n / 30.0, 1e-9);
    EXPECT_EQ(source.missing_frames(1), gap ? n - 2 : 0);
    if (n == 4) {
      EXPECT_EQ(monitor.Summary(), "right camera: no frames since frame 3");
    }
    ++n;
  }
  EXPECT_EQ(n, 8);
  EXPECT_TRUE(source.status().ended()) << source.status().message;
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0], "right camera stopped delivering at frame 3 (recording goes on with the left camera)");
  EXPECT_EQ(log[1], "right camera delivers again at frame 6 (a gap of 3 frames, 0.10 s)");
  EXPECT_EQ(monitor.gap_frames(), 3);
  EXPECT_EQ(monitor.Summary(), "");
}

TEST(CapturePairSource, ACameraThatGivesNoFirstFrameIsStillAnError) {
  // No image to hold yet: a gap needs a camera that has delivered once.
  testing::FakeCapturePair source(NumberedPairs(5), 0, 3);
  StereoFrame frame;
  EXPECT_FALSE(source.Next(&frame));
  ASSERT_TRUE(source.status().failed());
  EXPECT_NE(source.status().message.find("right camera fake1 ends after 0 frames"), std::string::npos)
      << source.status().message;
}

TEST(CameraGapMonitor, CountsPairsTooFarApart) {
  // From frame 4 the right camera's times run 30 ms behind (> 20 ms).
  testing::FakeCapturePair source(NumberedPairs(10), 100, 100, 30, 4, 0.03);
  CameraGapMonitor monitor(0.02);
  StereoFrame frame;
  while (source.Next(&frame)) EXPECT_TRUE(monitor.Update(frame).empty());
  EXPECT_EQ(monitor.unsynced_frames(), 6);
  EXPECT_EQ(monitor.gap_frames(), 0);
}

TEST(VideoFileSource, AMissingOrUndecodableFileIsAnErrorNamingIt) {
  VideoFileSource missing(WriteVideo("ok.avi", 2), TempPath("nope.avi"));
  ASSERT_TRUE(missing.status().failed());
  EXPECT_NE(missing.status().message.find("right video"), std::string::npos) << missing.status().message;
  const std::string junk = TempPath("junk.avi");
  std::ofstream(junk) << "not a video";
  VideoFileSource bad(junk, WriteVideo("ok2.avi", 2));
  StereoFrame frame;
  EXPECT_FALSE(bad.Next(&frame));
  ASSERT_TRUE(bad.status().failed()) << bad.status().message;
  EXPECT_NE(bad.status().message.find(junk), std::string::npos) << bad.status().message;
}

TEST(CameraSource, ANonexistentDeviceIsAnErrorNamingTheCamera) {
  CameraSource source("/dev/video-heed-test-none", "/dev/video-heed-test-none2");
  ASSERT_TRUE(source.status().failed());
  EXPECT_NE(source.status().message.find("left camera /dev/video-heed-test-none"), std::string::npos)
      << source.status().message;
  StereoFrame frame;
  EXPECT_FALSE(source.Next(&frame));
}

TEST(CameraSource, AnIndexWithNoCameraGivesNoFramesAndAnError) {
  CameraSource source("63", "62");
  StereoFrame frame;
  EXPECT_FALSE(source.Next(&frame));
  ASSERT_TRUE(source.status().failed());
  EXPECT_NE(source.status().message.find("camera 6"), std::string::npos) << source.status().message;
}

void WriteFolder(const std::string& dir, int left, int right, const std::string& truth) {
  fs::remove_all(dir);
  fs::create_directories(dir + "/left");
  fs::create_directories(dir + "/right");
  for (int i = 0; i < left; ++i) cv::imwrite(ImageFolderFramePath(dir, "left", i), Numbered(i));
  for (int i = 0; i < right; ++i) cv::imwrite(ImageFolderFramePath(dir, "right", i), Numbered(i));
  if (!truth.empty()) std::ofstream(dir + "/truth.json") << truth;
}

TEST(ImageFolderSource, ReadsTheFramesAndOnlyTheFpsOfTruthJson) {
  const std::string dir = TempPath("folder");
  // Truth's frames are nonsense on purpose: the source must not read them.
  WriteFolder(dir, 4, 4, R"({"fps": 25, "frames": "not read"})");
  ImageFolderSource source(dir);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  EXPECT_DOUBLE_EQ(source.fps(), 25);
  EXPECT_EQ(source.frame_count(), 4);
  StereoFrame frame;
  int n = 0;
  while (source.Next(&frame)) {
    EXPECT_DOUBLE_EQ(frame.t_s[1], n / 25.0);
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_TRUE(source.status().ended());
}

// Issue 13: one side ending early used to be reported as a clean end of
// stream; it is an error naming the folder and the frame.
TEST(ImageFolderSource, DefaultsTo30FpsAndOneSideEndingEarlyIsAnError) {
  const std::string dir = TempPath("short_folder");
  WriteFolder(dir, 3, 2, "");
  ImageFolderSource source(dir);
  EXPECT_DOUBLE_EQ(source.fps(), 30);
  StereoFrame frame;
  int n = 0;
  while (source.Next(&frame)) ++n;
  EXPECT_EQ(n, 2);
  ASSERT_TRUE(source.status().failed()) << SourceStateName(source.status().state);
  EXPECT_NE(source.status().message.find("image folder " + dir), std::string::npos)
      << source.status().message;
  EXPECT_NE(source.status().message.find("right side ends at frame 2"), std::string::npos)
      << source.status().message;
  // The left side ending early is the same error.
  const std::string left_short = TempPath("left_short_folder");
  WriteFolder(left_short, 1, 2, "");
  ImageFolderSource other(left_short);
  while (other.Next(&frame)) {
  }
  ASSERT_TRUE(other.status().failed());
  EXPECT_NE(other.status().message.find("left side ends at frame 1"), std::string::npos)
      << other.status().message;
}

// heed simulate's times.csv: each camera's capture time, and a frame a
// camera dropped (no image) delivered as that camera missing, its last
// image held: a gap, not the end.
TEST(ImageFolderSource, TimesCsvGivesCaptureTimesAndDroppedFramesAreGaps) {
  const std::string dir = TempPath("times_folder");
  WriteFolder(dir, 4, 4, "");
  fs::remove(ImageFolderFramePath(dir, "right", 2));
  std::ofstream(dir + "/times.csv") << "frame,t_left_s,t_right_s,left_dropped,right_dropped\n"
                                       "0,0.000000,0.020000,0,0\n1,0.033333,0.053333,0,0\n"
                                       "2,0.066667,0.086667,0,1\n3,0.100000,0.120000,0,0\n";
  ImageFolderSource source(dir);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  EXPECT_EQ(source.frame_count(), 4);
  StereoFrame frame;
  std::vector<StereoFrame> frames;
  while (source.Next(&frame)) frames.push_back(frame);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(source.status().ended());
  EXPECT_DOUBLE_EQ(frames[1].t_s[1], 0.053333);
  EXPECT_DOUBLE_EQ(frames[3].t_s[0], 0.1);
  EXPECT_TRUE(frames[2].missing[1]);
  EXPECT_FALSE(frames[2].missing[0]);
  EXPECT_FALSE(frames[3].missing[1]);
  EXPECT_EQ(cv::norm(frames[2].image[1], frames[1].image[1], cv::NORM_INF), 0.0);  // held
  // A frame not marked dropped whose image is missing is an error naming it.
  fs::remove(ImageFolderFramePath(dir, "left", 3));
  ImageFolderSource broken(dir);
  ASSERT_TRUE(broken.status().failed());
  EXPECT_NE(broken.status().message.find("frame 3 is not marked dropped"), std::string::npos)
      << broken.status().message;
}

TEST(ImageFolderSource, AFolderWithoutFramesIsAnError) {
  ImageFolderSource none(TempPath("does_not_exist"));
  ASSERT_TRUE(none.status().failed());
  EXPECT_NE(none.status().message.find("left"), std::string::npos);
  const std::string dir = TempPath("empty_folder");
  WriteFolder(dir, 0, 0, "");
  ImageFolderSource empty(dir);
  EXPECT_TRUE(empty.status().failed());
}

}  // namespace
}  // namespace heed
