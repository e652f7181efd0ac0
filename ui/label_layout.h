#pragma once

#include <string>
#include <vector>

#include <QPointF>
#include <QRectF>
#include <QSizeF>

namespace heed::ui {

// Where the labels of a camera view go so that none covers another, a tag
// or the caption: pure geometry on screen rectangles, no painting, so it is
// tested on its own and the painter only draws what it decides.
struct LabelLayoutOptions {
  // Free space kept between two labels, and between a label and what it
  // must not cover (px, default 2).
  double gap_px = 2.0;
  // How far from its block a label may be moved before a shorter text is
  // tried (px from the block's box to the label's box, default 90): beyond
  // that the leader line gets too long to follow at a glance.
  double reach_px = 90.0;
  // Step between the candidate positions tried around a block (px,
  // default 6).
  double step_px = 6.0;
  // False, naming the field, unless gap_px >= 0 and reach_px, step_px > 0.
  bool Check(std::string* error) const;
};

// One label to place.
struct LabelRequest {
  // What the label names, on screen (a block's region's bounding box).
  QRectF target;
  // The label's box for each of its texts, longest first ("4  TRV 92.4  1
  // cam", "4  92.4", "4"); at least one. A shorter text is used only when
  // no longer one fits.
  std::vector<QSizeF> sizes;
};

// Where a label went.
struct PlacedLabel {
  // False when not even the shortest text fits anywhere in the bounds (a
  // view far too small); then nothing is drawn for it.
  bool placed = false;
  // Index into LabelRequest::sizes of the text used.
  int text = 0;
  QRectF box;
  // A leader line from the box to its target, when the box does not touch
  // the target: from a point on the box's edge to the target's edge.
  bool leader = false;
  QPointF leader_from, leader_to;
};

// Places `labels` in order (the first gets the best place: put the
// relevant blocks first), each inside `bounds`, apart from every label
// placed before it and from every rectangle in `keep_clear` (tags, their
// ids, the caption) by gap_px. A label prefers to sit just above its target,
// then anywhere around it, nearest first, with its full text; a position
// over another label's target (a block) is taken only when nothing clear of
// the blocks is within reach; then the next shorter text is tried. When no
// text fits within reach, the whole of `bounds` is searched for the
// shortest one. Labels never overlap one another or `keep_clear`: a label
// that cannot be placed so is left out (placed = false).
std::vector<PlacedLabel> LayoutLabels(const std::vector<LabelRequest>& labels,
                                      const std::vector<QRectF>& keep_clear, const QRectF& bounds,
                                      const LabelLayoutOptions& options = {});

}  // namespace heed::ui
