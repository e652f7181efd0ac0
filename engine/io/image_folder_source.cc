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
      status_ = {SourceState::kError,
                 "image folder " + folder_ + ": no '" + side + "' subfolder (expected " +
                     ImageFolderFramePath(folder_, side, 0) + ")"};
      return;
    }
  }
  std::string error;
  if (!ReadFps(root / "truth.json", &fps_, &error)) {
    status_ = {SourceState::kError, error};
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
    status_ = {SourceState::kError,
               "image folder " + folder_ + ": " + (has_left ? "right" : "left") +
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
