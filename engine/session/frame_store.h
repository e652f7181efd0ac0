#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/status.h"

namespace heed {

// How a session keeps its camera streams, both lossless so a replay sees
// the recorded pixels bit for bit: FFV1 in Matroska through OpenCV's video
// I/O (FFmpeg backend) when this build writes it and reads it back exactly,
// else one PNG per frame.
enum class FrameStorage { kFfv1Matroska, kPng };
const char* FrameStorageName(FrameStorage storage);  // "ffv1-mkv", "png"
bool ParseFrameStorage(const std::string& name, FrameStorage* storage);

// Writes a few frames of noise as FFV1/Matroska into `scratch_dir` and
// reads them back: kFfv1Matroska only when every pixel comes back equal.
// `why` (optional) says what failed when it returns kPng. The answer is
// computed once per process.
FrameStorage DetectLosslessStorage(const std::string& scratch_dir, std::string* why = nullptr);

// The camera folders of a session ("left", "right") and the file that holds
// a frame: a chunk file per batch for FFV1 (chunk files are closed before
// their batch is committed, so a crash never leaves a committed frame in an
// unfinished video), one PNG per frame otherwise.
inline constexpr std::array<const char*, 2> kCameraFolders = {"left", "right"};
std::string ChunkFileName(int chunk);  // "c000012.mkv"
std::string PngFileName(int frame);    // "000123.png"

// Writes one camera's frames of one batch. Not thread-safe.
class ChunkWriter {
 public:
  ChunkWriter(std::string camera_dir, FrameStorage storage, double fps);
  ~ChunkWriter();
  // Starts chunk `chunk`; frames added then belong to it.
  Status Begin(int chunk);
  // Adds one 8-bit BGR image (frame number `frame` of the session).
  Status Write(int frame, const cv::Mat& image);
  // Closes the chunk and makes it durable (fsync of the file and folder;
  // FFV1 chunks are written under a temporary name, read back to check
  // every frame reached the file, and renamed here).
  Status End();

 private:
  std::string camera_dir_;
  FrameStorage storage_;
  double fps_;
  int chunk_ = -1;
  std::string part_path_;
  std::unique_ptr<cv::VideoWriter> writer_;
  cv::Size size_;
  int frames_in_chunk_ = 0;
  std::vector<std::string> written_;  // PNGs of this chunk, to sync at End
};

// Reads one camera's frames back, sequentially within a chunk (FFV1 has no
// exact seek; a session is read in order). Not thread-safe.
class ChunkReader {
 public:
  ChunkReader(std::string camera_dir, FrameStorage storage);
  // Frame `frame`, the `index_in_chunk`-th of chunk `chunk`. A missing file,
  // a video that ends early (truncated) or does not decode is an error
  // naming the file and the frame.
  Status Read(int chunk, int index_in_chunk, int frame, cv::Mat* image);

 private:
  std::string camera_dir_;
  FrameStorage storage_;
  int open_chunk_ = -1;
  int next_index_ = 0;
  cv::VideoCapture capture_;
};

}  // namespace heed
