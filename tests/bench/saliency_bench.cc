// Motion saliency speed per camera (one thread, as in the pipeline) at the
// two usual image sizes, and the optical flow methods' speed and accuracy on
// a synthetic moving pattern (docs/saliency.md).

#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/saliency/motion_saliency.h"
#include "tests/engine/saliency/synthetic_images.h"

namespace heed {
namespace {

// A plain desk (uniform gray, like the simulator's) with a few still
// textured patches (tags), and a textured square of 1/8 of the width moving
// `speed_px` per frame to the right, sub-pixel, with sensor noise sigma 2.
std::vector<cv::Mat> Sequence(cv::Size size, int frames, double speed_px) {
  cv::Mat desk(size, CV_8U, cv::Scalar(180));
  const int tag = size.width / 16;
  for (int i = 0; i < 4; ++i) {
    Texture(cv::Size(tag, tag), 10 + i, 1.0)
        .copyTo(desk(cv::Rect(size.width / 8 + i * size.width / 4, size.height - 2 * tag, tag, tag)));
  }
  const int side = size.width / 8;
  const cv::Mat square = Texture(cv::Size(side, side), 3, 1.5);
  const cv::Mat square_mask(square.size(), CV_8U, cv::Scalar(255));
  cv::RNG rng(5);
  std::vector<cv::Mat> out;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat shift =
        (cv::Mat_<double>(2, 3) << 1, 0, size.width / 4 + speed_px * f, 0, 1, size.height / 3);
    cv::Mat warped, mask;
    cv::warpAffine(square, warped, shift, size, cv::INTER_LINEAR);
    cv::warpAffine(square_mask, mask, shift, size, cv::INTER_NEAREST);
    cv::Mat frame = desk.clone();
    warped.copyTo(frame, mask);
    cv::Mat bgr = AddNoise(frame, 2.0, &rng);
    out.push_back(bgr);
  }
  return out;
}

void BM_MotionSaliency(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  MotionSaliencyOptions options;
  options.flow_method = static_cast<FlowMethod>(state.range(2));
  cv::setNumThreads(1);  // one thread per camera in the pipeline
  const std::vector<cv::Mat> frames = Sequence(size, 16, 4.0);
  MotionSaliency saliency(options);
  size_t i = 0;
  for (auto _ : state) {
    SaliencyResult result = saliency.Process(frames[i++ % frames.size()]);
    benchmark::DoNotOptimize(result.saliency.data);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Arguments: width, height, FlowMethod (0 DIS ultrafast, 1 DIS fast, 2 Farneback).
BENCHMARK(BM_MotionSaliency)
    ->Args({640, 480, 1})
    ->Args({1280, 720, 1})
    ->Args({640, 480, 0})
    ->Args({1280, 720, 0})
    ->Args({640, 480, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The channel alone (pyramid, centre-surround, N(.)), without the flow.
void BM_MotionChannel(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::setNumThreads(1);
  cv::Mat feature = cv::Mat::zeros(size, CV_32F);
  feature(cv::Rect(size.width / 4, size.height / 3, size.width / 8, size.width / 8)).setTo(3.0f);
  const MotionSaliencyOptions options;
  for (auto _ : state) {
    cv::Mat channel = MotionChannel(feature, options, 0.0);
    benchmark::DoNotOptimize(channel.data);
  }
}
BENCHMARK(BM_MotionChannel)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

// Flow methods at 640x480: time per pair, and accuracy as counters: mean
// endpoint error inside the moving square (px) and the largest flow on the
// still plain desk far from it (px/frame; DIS runs away there, which the
// saliency's change gate removes).
void BM_Flow(benchmark::State& state) {
  const cv::Size size(640, 480);
  const double speed_px = static_cast<double>(state.range(1)) / 2.0;
  const int method = static_cast<int>(state.range(0));
  cv::setNumThreads(1);
  const std::vector<cv::Mat> frames = Sequence(size, 2, speed_px);
  cv::Mat gray[2];
  for (int i = 0; i < 2; ++i) {
    cv::cvtColor(frames[i], gray[i], cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(gray[i], gray[i], cv::Size(0, 0), 1.0);
  }
  cv::Ptr<cv::DISOpticalFlow> dis;
  if (method < 2) dis = cv::DISOpticalFlow::create(method);
  cv::Mat flow;
  for (auto _ : state) {
    if (dis) {
      dis->calc(gray[0], gray[1], flow);
    } else {
      cv::calcOpticalFlowFarneback(gray[0], gray[1], flow, 0.5, 3, 15, 3, 5, 1.2, 0);
    }
    benchmark::DoNotOptimize(flow.data);
  }
  const int side = size.width / 8;
  const cv::Rect inside(size.width / 4 + 8, size.height / 3 + 8, side - 16, side - 16);
  double error = 0;
  for (int y = inside.y; y < inside.br().y; ++y) {
    for (int x = inside.x; x < inside.br().x; ++x) {
      const cv::Point2f f = flow.at<cv::Point2f>(y, x);
      error += std::hypot(f.x - speed_px, f.y);
    }
  }
  state.counters["epe_px"] = error / inside.area();
  cv::Mat parts[2], magnitude;
  cv::split(flow, parts);
  cv::magnitude(parts[0], parts[1], magnitude);
  double still_max = 0;
  cv::minMaxLoc(magnitude(cv::Rect(0, 0, size.width, size.height / 4)), nullptr, &still_max);
  state.counters["plain_desk_max_px"] = still_max;
}
// Arguments: method (0 DIS ultrafast, 1 DIS fast, 2 Farneback), 2 * speed (px/frame).
BENCHMARK(BM_Flow)->ArgsProduct({{0, 1, 2}, {3, 8, 16}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace heed
