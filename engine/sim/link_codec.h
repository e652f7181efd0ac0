#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "engine/sim/scenario.h"

namespace heed {

// What a camera's link does to each frame before anyone sees it
// (shared/spec/scenario.md, imaging.compression), through the real codecs:
// MJPEG as a USB webcam sends it, each frame a JPEG at the libjpeg quality
// (OpenCV's encoder and decoder); H.264 as an IP camera streams it, by
// FFmpeg's libx264 encoder at the bitrate and GOP (zero-latency tuning, so
// each frame comes back as soon as it is sent, with no B-frames) and
// FFmpeg's H.264 decoder. One codec per camera; frames go through in
// order (an H.264 frame depends on the ones before it since the last key
// frame). Deterministic: single-threaded encoding and decoding. Throws
// std::runtime_error naming the codec step that failed.
class LinkCodec {
 public:
  explicit LinkCodec(const CompressionSpec& spec, double fps);
  ~LinkCodec();
  LinkCodec(const LinkCodec&) = delete;
  LinkCodec& operator=(const LinkCodec&) = delete;

  // The frame as the receiving end decodes it (8-bit BGR, same size). With
  // codec none, the frame itself.
  cv::Mat Transmit(const cv::Mat& bgr);
  // Bytes the link carried so far (compressed frames), for measurements.
  long long bytes_sent() const { return bytes_sent_; }

 private:
  struct H264;
  CompressionSpec spec_;
  double fps_;
  std::unique_ptr<H264> h264_;
  long long bytes_sent_ = 0;
};

}  // namespace heed
