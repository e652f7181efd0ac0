#include "engine/sim/link_codec.h"

#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace heed {
namespace {

std::string AvError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

}  // namespace

// An encoder and a decoder of one camera's stream, frames in YUV 4:2:0 (as
// every H.264 camera sends them; x264 needs even sizes, odd ones are padded
// by a column or row and cropped back).
struct LinkCodec::H264 {
  AVCodecContext* encoder = nullptr;
  AVCodecContext* decoder = nullptr;
  AVFrame* in = nullptr;
  AVFrame* out = nullptr;
  AVPacket* packet = nullptr;
  int width = 0, height = 0;  // even
  long long next_pts = 0;

  ~H264() {
    avcodec_free_context(&encoder);
    avcodec_free_context(&decoder);
    av_frame_free(&in);
    av_frame_free(&out);
    av_packet_free(&packet);
  }

  void Open(const CompressionSpec& spec, double fps, int w, int h) {
    width = w + (w & 1);
    height = h + (h & 1);
    // libx264 prints its statistics at info level when it closes; a
    // simulated camera's link reports only errors.
    if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
    const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
    if (x264 == nullptr) x264 = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (x264 == nullptr) throw std::runtime_error("H.264 link: this FFmpeg has no H.264 encoder");
    encoder = avcodec_alloc_context3(x264);
    encoder->width = width;
    encoder->height = height;
    encoder->pix_fmt = AV_PIX_FMT_YUV420P;
    // Frame times in milliseconds: fps need not be a whole number.
    encoder->time_base = AVRational{1, 1000};
    encoder->framerate = AVRational{static_cast<int>(fps * 1000 + 0.5), 1000};
    encoder->bit_rate = static_cast<int64_t>(spec.bitrate_kbps) * 1000;
    // A camera's rate control holds the bitrate over about a second.
    encoder->rc_max_rate = encoder->bit_rate;
    encoder->rc_buffer_size = static_cast<int>(encoder->bit_rate);
    encoder->gop_size = spec.gop;
    encoder->keyint_min = spec.gop;
    encoder->max_b_frames = 0;
    encoder->thread_count = 1;
    av_opt_set(encoder->priv_data, "preset", "veryfast", 0);
    av_opt_set(encoder->priv_data, "tune", "zerolatency", 0);
    // Key frames exactly every gop frames, as the camera's setting says.
    av_opt_set(encoder->priv_data, "x264-params", "scenecut=0", 0);
    int rc = avcodec_open2(encoder, x264, nullptr);
    if (rc < 0) throw std::runtime_error("H.264 link: cannot open the encoder: " + AvError(rc));

    const AVCodec* h264 = avcodec_find_decoder(AV_CODEC_ID_H264);
    if (h264 == nullptr) throw std::runtime_error("H.264 link: this FFmpeg has no H.264 decoder");
    decoder = avcodec_alloc_context3(h264);
    decoder->thread_count = 1;
    decoder->flags |= AV_CODEC_FLAG_LOW_DELAY;
    rc = avcodec_open2(decoder, h264, nullptr);
    if (rc < 0) throw std::runtime_error("H.264 link: cannot open the decoder: " + AvError(rc));

    in = av_frame_alloc();
    out = av_frame_alloc();
    packet = av_packet_alloc();
    in->format = AV_PIX_FMT_YUV420P;
    in->width = width;
    in->height = height;
    rc = av_frame_get_buffer(in, 0);
    if (rc < 0) throw std::runtime_error("H.264 link: cannot allocate a frame: " + AvError(rc));
  }

  // Encodes one frame and decodes what the encoder sent; returns the bytes.
  long long Transmit(const cv::Mat& bgr, double fps, cv::Mat* decoded) {
    cv::Mat padded = bgr;
    if (bgr.cols != width || bgr.rows != height) {
      cv::copyMakeBorder(bgr, padded, 0, height - bgr.rows, 0, width - bgr.cols, cv::BORDER_REPLICATE);
    }
    cv::Mat i420;
    cv::cvtColor(padded, i420, cv::COLOR_BGR2YUV_I420);
    int rc = av_frame_make_writable(in);
    if (rc < 0) throw std::runtime_error("H.264 link: frame not writable: " + AvError(rc));
    const uint8_t* src = i420.data;
    for (int y = 0; y < height; ++y)
      std::copy(src + y * width, src + (y + 1) * width, in->data[0] + y * in->linesize[0]);
    src += width * height;
    for (int p = 1; p <= 2; ++p) {
      for (int y = 0; y < height / 2; ++y) {
        std::copy(src + y * (width / 2), src + (y + 1) * (width / 2), in->data[p] + y * in->linesize[p]);
      }
      src += (width / 2) * (height / 2);
    }
    in->pts = static_cast<int64_t>(next_pts * 1000.0 / fps + 0.5);
    ++next_pts;
    rc = avcodec_send_frame(encoder, in);
    if (rc < 0) throw std::runtime_error("H.264 link: encoding failed: " + AvError(rc));
    long long bytes = 0;
    bool have = false;
    while (true) {
      rc = avcodec_receive_packet(encoder, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) break;
      if (rc < 0) throw std::runtime_error("H.264 link: encoding failed: " + AvError(rc));
      bytes += packet->size;
      rc = avcodec_send_packet(decoder, packet);
      av_packet_unref(packet);
      if (rc < 0) throw std::runtime_error("H.264 link: decoding failed: " + AvError(rc));
      while (true) {
        rc = avcodec_receive_frame(decoder, out);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) break;
        if (rc < 0) throw std::runtime_error("H.264 link: decoding failed: " + AvError(rc));
        cv::Mat yuv(height * 3 / 2, width, CV_8UC1);
        uint8_t* dst = yuv.data;
        for (int y = 0; y < height; ++y)
          std::copy(out->data[0] + y * out->linesize[0], out->data[0] + y * out->linesize[0] + width,
                    dst + y * width);
        dst += width * height;
        for (int p = 1; p <= 2; ++p) {
          for (int y = 0; y < height / 2; ++y) {
            std::copy(out->data[p] + y * out->linesize[p], out->data[p] + y * out->linesize[p] + width / 2,
                      dst + y * (width / 2));
          }
          dst += (width / 2) * (height / 2);
        }
        cv::Mat full;
        cv::cvtColor(yuv, full, cv::COLOR_YUV2BGR_I420);
        *decoded = full(cv::Rect(0, 0, bgr.cols, bgr.rows)).clone();
        have = true;
        av_frame_unref(out);
      }
    }
    if (!have) {
      throw std::runtime_error("H.264 link: the decoder returned no picture for frame " +
                               std::to_string(next_pts - 1) + " (a zero-latency stream gives one per frame)");
    }
    return bytes;
  }
};

LinkCodec::LinkCodec(const CompressionSpec& spec, double fps) : spec_(spec), fps_(fps) {}

LinkCodec::~LinkCodec() = default;

cv::Mat LinkCodec::Transmit(const cv::Mat& bgr) {
  switch (spec_.codec) {
    case CompressionSpec::Codec::kNone:
      return bgr;
    case CompressionSpec::Codec::kMjpeg: {
      std::vector<uchar> jpeg;
      if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, spec_.quality})) {
        throw std::runtime_error("MJPEG link: the JPEG encoder refused the frame");
      }
      bytes_sent_ += static_cast<long long>(jpeg.size());
      cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
      if (decoded.empty()) throw std::runtime_error("MJPEG link: the JPEG decoder returned nothing");
      return decoded;
    }
    case CompressionSpec::Codec::kH264: {
      if (!h264_) {
        h264_ = std::make_unique<H264>();
        h264_->Open(spec_, fps_, bgr.cols, bgr.rows);
      }
      cv::Mat decoded;
      bytes_sent_ += h264_->Transmit(bgr, fps_, &decoded);
      return decoded;
    }
  }
  return bgr;
}

}  // namespace heed
