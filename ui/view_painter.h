#pragma once

#include <array>
#include <string>
#include <vector>

#include <QColor>
#include <QFont>
#include <QRect>
#include <QString>

#include "engine/core/camera_model.h"
#include "engine/perception/desk_layout.h"
#include "engine/pipeline/pipeline.h"

class QPainter;

namespace heed::ui {

// How a camera view is drawn: which overlays, how strong, and what the
// FrameResult does not carry (the cameras' intrinsics and names, which tags
// are table markers), filled from the desk layout by ViewStyleForLayout.
struct ViewStyle {
  // The motion-saliency map over the camera image (default on).
  bool show_saliency = true;
  // Its strongest alpha, at saliency 1 (0..1, default 0.6); weaker saliency
  // is more transparent, none is invisible.
  double saliency_opacity = 0.6;
  // Each detected tag's outline and id (default on).
  bool show_tags = true;
  // Each block's image region coloured by its TRV, with its label
  // (default on).
  bool show_blocks = true;
  // The table's world axes, projected with the camera's pose from the
  // markers (default on; needs intrinsics).
  bool show_axes = true;
  // The camera's name and the frame number in the top-left corner
  // (default on).
  bool show_caption = true;
  // The relevance threshold of eq. (1)'s TRV: a block over it is relevant
  // (default 10, RelevanceOptions::threshold).
  double trv_threshold = 10.0;
  // Length of each drawn world axis (m, default 0.1).
  double axis_length_m = 0.1;
  // Each camera's intrinsics, for projecting the world axes; width_px 0 =
  // unknown (the axes are then not drawn).
  std::array<CameraIntrinsics, 2> intrinsics;
  std::array<std::string, 2> camera_names{"left", "right"};
  // Tag ids of the table markers, drawn apart from block tags.
  std::vector<int> marker_tags;

  // False, with the offending field named, for an opacity outside [0, 1], a
  // threshold or axis length that is not positive.
  bool Check(std::string* error) const;
};

// A style with the layout's intrinsics, camera names and table markers.
ViewStyle ViewStyleForLayout(const DeskLayout& layout);

// The colour of a block's region for its TRV: cool grey-blue at 0, warming
// towards amber as the TRV nears the threshold, and a saturated red-orange
// over it (eq. 1: relevant). Shared by the views and the TRV bars so the
// two agree.
QColor TrvColor(double trv, double threshold);

// Where an image of image_size lands in target when scaled to fit keeping
// its aspect ratio, centred.
QRectF FitRect(const QSize& image_size, const QRect& target);

// A block's label in a camera view, as PaintCameraView lays it out.
struct ViewLabel {
  int block = -1;
  // The text drawn: "4  TRV 92.4  1 cam" in full, shortened to "4  92.4  1
  // cam", "4  92.4" or "4" when the full one finds no free place.
  QString text;
  // The whole label on screen, the "R" badge of a registered block included.
  QRectF box;
  bool registered = false;
  // A leader line back to the block, when the label does not touch it.
  bool leader = false;
  QPointF leader_from, leader_to;
};

// Where PaintCameraView puts what it draws over the camera image.
struct ViewLayout {
  // Where the image lands in the target.
  QRectF fit;
  // The size of the image the overlays' pixel coordinates refer to.
  QSize image_size;
  // One per block label placed, the relevant blocks first. A block whose
  // label fits nowhere (a view far too small) has none.
  std::vector<ViewLabel> labels;
  // What no label may cover: each tag's outline box and its id beside it,
  // the caption and the no-pose message.
  std::vector<QRectF> keep_clear;
};

// The layout of camera `camera`'s view of `frame` in `target` with `font`
// (PaintCameraView's font is `font` at 12 px): labels moved off their
// blocks, apart from each other and from every tag (LayoutLabels), with a
// leader line when moved away and a shorter text when crowded. The one
// layout code: PaintCameraView draws what this returns.
ViewLayout LayoutCameraView(const QRect& target, const FrameResult& frame, int camera, const ViewStyle& style,
                            const QFont& font);

// Draws camera `camera` (0 or 1) of `frame` into `target`: the camera image
// scaled to fit keeping its aspect ratio, then (per `style`) the saliency
// overlay, tag outlines and ids, block regions coloured by TRV (relevant
// thick, registered with an "R" badge, hidden or one-camera blocks dotted and
// labelled "hidden" / "1 cam"; labels laid out by LayoutCameraView), the
// world axes and a caption. Without an
// image (PipelineOptions::keep_view off) the panel says so and still draws
// the overlays in the layout's image size. The one drawing code of the
// camera views: CameraView and headless rendering both call it.
void PaintCameraView(QPainter* painter, const QRect& target, const FrameResult& frame, int camera,
                     const ViewStyle& style);

}  // namespace heed::ui
