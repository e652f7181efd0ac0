#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/io/frame_source.h"

namespace heed {

// The frames of a folder as `heed simulate` writes it: DIR/left/%06d.png and
// DIR/right/%06d.png from 000000 on. The frame rate comes from the "fps" key
// of DIR/truth.json when that file exists (30 otherwise); nothing else of
// truth.json is read, since perception must not see simulator truth.
// Capture times are index / fps for both cameras, unless DIR/times.csv
// (written by `heed simulate`) gives them: a header line, then per frame
// "frame,t_left_s,t_right_s,left_dropped,right_dropped". A frame a camera
// dropped has no image file; it is delivered as that camera missing
// (StereoFrame::missing, its last image held), a gap and not the end.
class ImageFolderSource : public FrameSource {
 public:
  explicit ImageFolderSource(std::string folder);

  bool Next(StereoFrame* frame) override;
  SourceStatus status() const override { return status_; }
  std::string description() const override;
  double fps() const override { return fps_; }
  int frame_count() const override { return frame_count_; }

 private:
  std::string folder_;
  double fps_ = 30;
  int frame_count_ = -1;
  int next_index_ = 0;
  SourceStatus status_;
  // From times.csv, one per frame; empty without that file.
  struct Times {
    std::array<double, 2> t_s{0, 0};
    std::array<bool, 2> dropped{false, false};
  };
  std::vector<Times> times_;
  std::array<cv::Mat, 2> last_image_;
};

// The path of one frame image in such a folder ("left" or "right" side).
std::string ImageFolderFramePath(const std::string& folder, const std::string& side, int index);

}  // namespace heed
