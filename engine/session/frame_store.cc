#include "engine/session/frame_store.h"

#include <cstdio>
#include <filesystem>
#include <mutex>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/atomic_file.h"

namespace heed {
namespace {

std::string Join(const std::string& dir, const std::string& name) { return dir + "/" + name; }

}  // namespace

const char* FrameStorageName(FrameStorage storage) {
  return storage == FrameStorage::kFfv1Matroska ? "ffv1-mkv" : "png";
}

bool ParseFrameStorage(const std::string& name, FrameStorage* storage) {
  if (name == "ffv1-mkv") {
    *storage = FrameStorage::kFfv1Matroska;
  } else if (name == "png") {
    *storage = FrameStorage::kPng;
  } else {
    return false;
  }
  return true;
}

FrameStorage DetectLosslessStorage(const std::string& scratch_dir, std::string* why) {
  static std::mutex mutex;
  static bool done = false;
  static FrameStorage answer = FrameStorage::kPng;
  static std::string reason;
  std::lock_guard<std::mutex> lock(mutex);
  if (!done) {
    done = true;
    const std::string path = Join(scratch_dir, ".heed-ffv1-probe.mkv");
    cv::RNG rng(13);
    std::vector<cv::Mat> frames;
    for (int i = 0; i < 3; ++i) {
      cv::Mat m(48, 64, CV_8UC3);
      rng.fill(m, cv::RNG::UNIFORM, 0, 256);
      frames.push_back(m);
    }
    {
      cv::VideoWriter writer(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30,
                             frames[0].size());
      if (!writer.isOpened()) {
        reason = "OpenCV's FFmpeg backend cannot write FFV1 in Matroska";
      } else {
        for (const cv::Mat& f : frames) writer.write(f);
      }
    }
    if (reason.empty()) {
      cv::VideoCapture capture(path, cv::CAP_FFMPEG);
      cv::Mat m;
      size_t n = 0;
      while (reason.empty() && capture.isOpened() && capture.read(m)) {
        if (n >= frames.size() || m.size() != frames[n].size() || m.type() != frames[n].type() ||
            cv::norm(m, frames[n], cv::NORM_INF) != 0) {
          reason = "FFV1 frames do not read back bit-exact";
        }
        ++n;
      }
      if (reason.empty() && n != frames.size())
        reason = "FFV1 frames do not read back (" + std::to_string(n) + " of 3)";
    }
    std::remove(path.c_str());
    if (reason.empty()) answer = FrameStorage::kFfv1Matroska;
  }
  if (why != nullptr) *why = reason;
  return answer;
}

std::string ChunkFileName(int chunk) {
  char name[32];
  std::snprintf(name, sizeof name, "c%06d.mkv", chunk);
  return name;
}

std::string PngFileName(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", frame);
  return name;
}

ChunkWriter::ChunkWriter(std::string camera_dir, FrameStorage storage, double fps)
    : camera_dir_(std::move(camera_dir)), storage_(storage), fps_(fps > 0 ? fps : 30) {}

ChunkWriter::~ChunkWriter() {
  // An unfinished chunk (recording stopped by an error) is not part of the
  // session: its batch was never committed.
  writer_.reset();
  if (!part_path_.empty()) std::remove(part_path_.c_str());
}

Status ChunkWriter::Begin(int chunk) {
  chunk_ = chunk;
  written_.clear();
  writer_.reset();
  part_path_.clear();
  frames_in_chunk_ = 0;
  return Status::Ok();
}

Status ChunkWriter::Write(int frame, const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC3) {
    return Status::Error(camera_dir_ + ": frame " + std::to_string(frame) + " is not an 8-bit BGR image");
  }
  if (storage_ == FrameStorage::kPng) {
    const std::string path = Join(camera_dir_, PngFileName(frame));
    bool ok = false;
    try {
      ok = cv::imwrite(path, image);
    } catch (const cv::Exception& e) {
      return Status::Error(path + ": cannot write: " + e.what());
    }
    if (!ok) return Status::Error(path + ": cannot write the frame (disk full or folder not writable?)");
    written_.push_back(path);
    return Status::Ok();
  }
  if (!writer_) {
    part_path_ = Join(camera_dir_, "c" + std::to_string(chunk_) + ".part.mkv");
    size_ = image.size();
    writer_ = std::make_unique<cv::VideoWriter>(part_path_, cv::CAP_FFMPEG,
                                                cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps_, size_);
    if (!writer_->isOpened()) {
      writer_.reset();
      return Status::Error(part_path_ + ": cannot open an FFV1 video for writing");
    }
  }
  if (image.size() != size_) {
    return Status::Error(camera_dir_ + ": frame " + std::to_string(frame) + " is " +
                         std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                         ", the chunk's frames are " + std::to_string(size_.width) + "x" +
                         std::to_string(size_.height));
  }
  writer_->write(image);
  ++frames_in_chunk_;
  return Status::Ok();
}

Status ChunkWriter::End() {
  if (storage_ == FrameStorage::kPng) {
    for (const std::string& path : written_) {
      if (Status s = SyncPath(path); !s.ok()) return s;
    }
    written_.clear();
    return SyncPath(camera_dir_);
  }
  if (!writer_) return Status::Ok();  // no frame in this chunk
  writer_->release();
  writer_.reset();
  const std::string final_path = Join(camera_dir_, ChunkFileName(chunk_));
  std::error_code ec;
  const auto size = std::filesystem::file_size(part_path_, ec);
  if (ec || size == 0) {
    const std::string why = part_path_ + ": the video was not written (disk full?)";
    std::remove(part_path_.c_str());
    part_path_.clear();
    return Status::Error(why);
  }
  // OpenCV's writer does not report a failed write (a full disk): count
  // the frames that reached the file before the batch may be committed.
  {
    cv::VideoCapture check(part_path_, cv::CAP_FFMPEG);
    int readable = 0;
    while (check.isOpened() && readable < frames_in_chunk_ && check.grab()) ++readable;
    if (readable < frames_in_chunk_) {
      const std::string why = part_path_ + ": only " + std::to_string(readable) + " of " +
                              std::to_string(frames_in_chunk_) + " frames reached the disk (disk full?)";
      std::remove(part_path_.c_str());
      part_path_.clear();
      return Status::Error(why);
    }
  }
  if (Status s = SyncPath(part_path_); !s.ok()) return s;
  if (std::rename(part_path_.c_str(), final_path.c_str()) != 0) {
    return Status::Error(final_path + ": cannot rename the finished chunk into place");
  }
  part_path_.clear();
  return SyncPath(camera_dir_);
}

ChunkReader::ChunkReader(std::string camera_dir, FrameStorage storage)
    : camera_dir_(std::move(camera_dir)), storage_(storage) {}

Status ChunkReader::Read(int chunk, int index_in_chunk, int frame, cv::Mat* image) {
  const std::string where = " (frame " + std::to_string(frame) + ")";
  if (storage_ == FrameStorage::kPng) {
    const std::string path = Join(camera_dir_, PngFileName(frame));
    cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
    if (m.empty()) return Status::Error(path + ": missing or does not decode" + where);
    *image = m;
    return Status::Ok();
  }
  const std::string path = Join(camera_dir_, ChunkFileName(chunk));
  if (chunk != open_chunk_ || index_in_chunk < next_index_) {
    capture_.release();
    open_chunk_ = -1;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return Status::Error(path + ": missing" + where);
    if (!capture_.open(path, cv::CAP_FFMPEG))
      return Status::Error(path + ": does not open as a video" + where);
    open_chunk_ = chunk;
    next_index_ = 0;
  }
  cv::Mat m;
  while (next_index_ <= index_in_chunk) {
    if (!capture_.read(m) || m.empty()) {
      const int got = next_index_;
      capture_.release();
      open_chunk_ = -1;
      return Status::Error(path + ": truncated: ends after " + std::to_string(got) + " frames, needs frame " +
                           std::to_string(index_in_chunk) + " of the chunk" + where);
    }
    ++next_index_;
  }
  *image = m;
  return Status::Ok();
}

}  // namespace heed
