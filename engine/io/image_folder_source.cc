#include "engine/io/image_folder_source.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/nesting_depth.h"

namespace heed {

namespace fs = std::filesystem;

std::string ImageFolderFramePath(const std::string& folder, const std::string& side, int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  return (fs::path(folder) / side / name).string();
}

namespace {

// Reads only the frame rate from truth.json; returns false with a reason when
// the file exists but has no usable "fps".
bool ReadFps(const fs::path& truth_path, double* fps, std::string* error) {
  std::ifstream in(truth_path);
  if (!in) return true;  // no truth.json: the default rate stands
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    *error = truth_path.string() + ": " + deep;
    return false;
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    *error = truth_path.string() + ": not a JSON object";
    return false;
  }
  auto it = j.find("fps");
  if (it == j.end()) return true;
  if (!it->is_number() || it->get<double>() <= 0) {
    *error = truth_path.string() + ": \"fps\" must be a positive number";
    return false;
  }
  *fps = it->get<double>();
  return true;
}

}  // namespace

ImageFolderSource::ImageFolderSource(std::string folder) : folder_(std::move(folder)) {
  const fs::path root(folder_);
  std::error_code ec;
  for (const char* side : {"left", "right"}) {
    if (!fs::is_directory(root / side, ec)) {
      status_ = {SourceState::kError, "image folder " + folder_ + ": no '" + side + "' subfolder (expected " +
                                          ImageFolderFramePath(folder_, side, 0) + ")"};
      return;
    }
  }
  std::string error;
  if (!ReadFps(root / "truth.json", &fps_, &error)) {
    status_ = {SourceState::kError, error};
    return;
  }
  const fs::path times_path = root / "times.csv";
  if (fs::exists(times_path, ec)) {
    std::ifstream in(times_path);
    std::string line;
    std::getline(in, line);  // header
    int line_no = 1;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      int frame = -1, dl = 0, dr = 0;
      Times t;
      if (std::sscanf(line.c_str(), "%d,%lf,%lf,%d,%d", &frame, &t.t_s[0], &t.t_s[1], &dl, &dr) != 5 ||
          frame != static_cast<int>(times_.size()) || (dl != 0 && dl != 1) || (dr != 0 && dr != 1) ||
          (frame == 0 && (dl || dr))) {
        status_ = {SourceState::kError, times_path.string() + ": line " + std::to_string(line_no) +
                                            ": expected \"" + std::to_string(times_.size()) +
                                            ",t_left_s,t_right_s,left_dropped,right_dropped\" (0 or 1; "
                                            "frame 0 of both cameras present)"};
        return;
      }
      t.dropped = {dl == 1, dr == 1};
      for (int c = 0; c < 2; ++c) {
        const std::string path = ImageFolderFramePath(folder_, c == 0 ? "left" : "right", frame);
        if (!t.dropped[c] && !fs::exists(path, ec)) {
          status_ = {SourceState::kError, times_path.string() + ": frame " + std::to_string(frame) +
                                              " is not marked dropped but " + path + " is missing"};
          return;
        }
      }
      times_.push_back(t);
    }
    if (times_.empty()) {
      status_ = {SourceState::kError, times_path.string() + ": no frames listed"};
      return;
    }
    frame_count_ = static_cast<int>(times_.size());
    return;
  }
  int count = 0;
  while (fs::exists(ImageFolderFramePath(folder_, "left", count), ec) &&
         fs::exists(ImageFolderFramePath(folder_, "right", count), ec)) {
    ++count;
  }
  if (count == 0) {
    status_ = {SourceState::kError, "image folder " + folder_ + ": no frame pair (missing " +
                                        ImageFolderFramePath(folder_, "left", 0) + " or " +
                                        ImageFolderFramePath(folder_, "right", 0) + ")"};
    return;
  }
  frame_count_ = count;
}

bool ImageFolderSource::Next(StereoFrame* frame) {
  if (!status_.streaming()) return false;
  if (!times_.empty()) {
    if (next_index_ >= static_cast<int>(times_.size())) {
      status_ = {SourceState::kEndOfStream,
                 "image folder " + folder_ + ": end after " + std::to_string(next_index_) + " frames"};
      return false;
    }
    const Times& t = times_[static_cast<size_t>(next_index_)];
    StereoFrame out;
    out.index = next_index_;
    out.t_s = t.t_s;
    for (int c = 0; c < 2; ++c) {
      out.missing[c] = t.dropped[c];
      if (!t.dropped[c]) {
        const std::string path = ImageFolderFramePath(folder_, c == 0 ? "left" : "right", next_index_);
        cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
        if (image.empty()) {
          status_ = {SourceState::kError, path + ": cannot decode image"};
          return false;
        }
        last_image_[c] = image;
      }
      out.image[c] = last_image_[c];
    }
    *frame = out;
    ++next_index_;
    return true;
  }
  const std::string left = ImageFolderFramePath(folder_, "left", next_index_);
  const std::string right = ImageFolderFramePath(folder_, "right", next_index_);
  std::error_code ec;
  const bool has_left = fs::exists(left, ec);
  const bool has_right = fs::exists(right, ec);
  if (!has_left && !has_right) {
    status_ = {SourceState::kEndOfStream,
               "image folder " + folder_ + ": end after " + std::to_string(next_index_) + " frames"};
    return false;
  }
  if (has_left != has_right) {
    // Not a clean end: the two cameras' recordings disagree (a copy cut
    // short, a disk that filled up), and a run that stopped here would be
    // scored as if the demonstration were over.
    status_ = {SourceState::kError, "image folder " + folder_ + ": " + (has_left ? "right" : "left") +
                                        " side ends at frame " + std::to_string(next_index_) + " (missing " +
                                        (has_left ? right : left) + ")"};
    return false;
  }
  cv::Mat images[2] = {cv::imread(left, cv::IMREAD_COLOR), cv::imread(right, cv::IMREAD_COLOR)};
  for (int c = 0; c < 2; ++c) {
    if (images[c].empty()) {
      status_ = {SourceState::kError, (c == 0 ? left : right) + ": cannot decode image"};
      return false;
    }
  }
  frame->index = next_index_;
  frame->t_s = {next_index_ / fps_, next_index_ / fps_};
  frame->image = {images[0], images[1]};
  ++next_index_;
  return true;
}

std::string ImageFolderSource::description() const { return "image folder " + folder_; }

}  // namespace heed
