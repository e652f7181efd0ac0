#include "ui/label_layout.h"

#include <algorithm>
#include <cmath>

#include <QLineF>

namespace heed::ui {

namespace {

// Gap between two rectangles (0 when they touch or overlap).
double Distance(const QRectF& a, const QRectF& b) {
  const double dx = std::max({0.0, b.left() - a.right(), a.left() - b.right()});
  const double dy = std::max({0.0, b.top() - a.bottom(), a.top() - b.bottom()});
  // hypot is exact but slow; side by side or one over the other (most
  // candidates) the gap is the other one alone, as hypot gives it.
  if (dx == 0) return dy;
  if (dy == 0) return dx;
  return std::hypot(dx, dy);
}

QPointF Clamp(const QPointF& p, const QRectF& r) {
  return QPointF(std::clamp(p.x(), r.left(), r.right()), std::clamp(p.y(), r.top(), r.bottom()));
}

// Open intersection: rectangles that only share an edge do not overlap.
bool Overlaps(const QRectF& a, const QRectF& b) {
  return a.left() < b.right() && b.left() < a.right() && a.top() < b.bottom() && b.top() < a.bottom();
}

bool SegmentCrosses(const QLineF& segment, const QRectF& r) {
  if (r.contains(segment.p1()) || r.contains(segment.p2())) return true;
  const QLineF edges[] = {QLineF(r.topLeft(), r.topRight()), QLineF(r.topRight(), r.bottomRight()),
                          QLineF(r.bottomRight(), r.bottomLeft()), QLineF(r.bottomLeft(), r.topLeft())};
  for (const QLineF& edge : edges) {
    if (segment.intersects(edge, nullptr) == QLineF::BoundedIntersection) return true;
  }
  return false;
}

struct Candidate {
  QRectF box;
  double cost = 0;
  int index = 0;  // generation order: equal costs are tried in it
};

// The candidates of Around, handed out cheapest first as they are asked
// for: most labels take the first or one of the first few, so the whole
// list is ordered (a heap, not a sort) only for a label that fits nowhere
// near its block. The order is that of a stable sort by cost.
class CandidateOrder {
 public:
  explicit CandidateOrder(std::vector<Candidate> candidates) : heap_(std::move(candidates)) {
    std::make_heap(heap_.begin(), heap_.end(), Later);
  }
  // The i-th cheapest (i counts from 0, asked in any order); null past the end.
  const Candidate* At(size_t i) {
    while (sorted_.size() <= i && !heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), Later);
      sorted_.push_back(heap_.back());
      heap_.pop_back();
    }
    return i < sorted_.size() ? &sorted_[i] : nullptr;
  }

 private:
  // The heap's order: the top is the cheapest, the earliest among equals.
  static bool Later(const Candidate& a, const Candidate& b) {
    return a.cost != b.cost ? a.cost > b.cost : a.index > b.index;
  }
  std::vector<Candidate> heap_;
  std::vector<Candidate> sorted_;
};

// Every box of `size` on a step grid within `reach` of `target`, in
// generation order (CandidateOrder hands them out cheapest first):
// touching the target beats a leader line, above it beats its sides, which
// beat below it (the label reads like a caption over the block, as the
// camera views always drew it).
std::vector<Candidate> Around(const QRectF& target, const QSizeF& size, double reach, double step) {
  std::vector<Candidate> out;
  const double w = size.width(), h = size.height();
  const double x0 = target.left() - reach - w, x1 = target.right() + reach;
  const double y0 = target.top() - reach - h, y1 = target.bottom() + reach;
  // The grid is aligned on the centred-above position so that position is
  // one of the candidates exactly.
  const double cx = target.center().x() - w / 2, cy = target.top() - h;
  const int i0 = static_cast<int>(std::floor((x0 - cx) / step)),
            i1 = static_cast<int>(std::ceil((x1 - cx) / step));
  const int j0 = static_cast<int>(std::floor((y0 - cy) / step)),
            j1 = static_cast<int>(std::ceil((y1 - cy) / step));
  out.reserve(static_cast<size_t>((i1 - i0 + 1) * (j1 - j0 + 1)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const QRectF box(cx + i * step, cy + j * step, w, h);
      const double d = Distance(box, target);
      if (d > reach) continue;
      double side = 0;
      if (box.bottom() <= target.top() + 1e-9) {
        side = 0;
      } else if (box.top() >= target.bottom() - 1e-9) {
        side = 2 * step;
      } else {
        side = step;
      }
      const double off_centre = std::abs(box.center().x() - target.center().x());
      out.push_back({box, d + side + 0.05 * off_centre, static_cast<int>(out.size())});
    }
  }
  return out;
}

}  // namespace

bool LabelLayoutOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = "LabelLayoutOptions: " + message;
    return false;
  };
  if (!(gap_px >= 0)) return fail("gap_px must not be negative");
  if (!(reach_px > 0)) return fail("reach_px must be positive");
  if (!(step_px > 0)) return fail("step_px must be positive");
  return true;
}

std::vector<PlacedLabel> LayoutLabels(const std::vector<LabelRequest>& labels,
                                      const std::vector<QRectF>& keep_clear, const QRectF& bounds,
                                      const LabelLayoutOptions& options) {
  std::vector<PlacedLabel> out(labels.size());
  std::string error;
  if (!options.Check(&error) || bounds.isEmpty()) return out;
  const double g = options.gap_px;
  std::vector<QRectF> placed;  // boxes of the labels placed so far
  std::vector<QLineF> leaders;

  for (size_t i = 0; i < labels.size(); ++i) {
    const LabelRequest& label = labels[i];
    if (label.sizes.empty()) continue;
    const QRectF& target = label.target;
    // `clear_of_blocks`: also off every block (the first choice); else a
    // label may lie over another block, never over a label or a tag.
    auto fits = [&](const QRectF& box, bool clear_of_blocks, QLineF* leader) {
      if (box.left() < bounds.left() || box.right() > bounds.right() || box.top() < bounds.top() ||
          box.bottom() > bounds.bottom())
        return false;
      const QRectF grown = box.adjusted(-g, -g, g, g);
      for (const QRectF& other : placed) {
        if (Overlaps(grown, other)) return false;
      }
      for (const QRectF& r : keep_clear) {
        if (Overlaps(grown, r)) return false;
      }
      if (Overlaps(box, target)) return false;  // off its own block: it names it
      if (clear_of_blocks) {
        for (const LabelRequest& other : labels) {
          if (&other != &label && Overlaps(box, other.target)) return false;
        }
      }
      // A leader line when the box does not touch its block.
      *leader = QLineF();
      if (Distance(box, target) > g + 1) {
        const QPointF from = Clamp(target.center(), box);
        *leader = QLineF(from, Clamp(from, target));
        for (const QRectF& other : placed) {
          if (SegmentCrosses(*leader, other)) return false;
        }
      }
      // Nor may a leader placed before cross this label.
      for (const QLineF& l : leaders) {
        if (SegmentCrosses(l, box)) return false;
      }
      return true;
    };
    auto take = [&](int text, const QRectF& box, const QLineF& leader) {
      PlacedLabel& p = out[i];
      p.placed = true;
      p.text = text;
      p.box = box;
      p.leader = !leader.isNull();
      if (p.leader) {
        p.leader_from = leader.p1();
        p.leader_to = leader.p2();
        leaders.push_back(leader);
      }
      placed.push_back(box);
    };

    bool done = false;
    for (int t = 0; t < static_cast<int>(label.sizes.size()) && !done; ++t) {
      // Around's cheapest candidate, centred just above the block, is where
      // most labels go: tried before the others are made.
      const QSizeF& size = label.sizes[t];
      const QRectF above(target.center().x() - size.width() / 2, target.top() - size.height(), size.width(),
                         size.height());
      QLineF above_leader;
      if (fits(above, true, &above_leader)) {
        take(t, above, above_leader);
        done = true;
        break;
      }
      CandidateOrder candidates(Around(target, size, options.reach_px, options.step_px));
      for (bool clear_of_blocks : {true, false}) {
        for (size_t k = 0; const Candidate* c = candidates.At(k); ++k) {
          QLineF leader;
          if (fits(c->box, clear_of_blocks, &leader)) {
            take(t, c->box, leader);
            done = true;
            break;
          }
        }
        if (done) break;
      }
    }
    if (done) continue;
    // Crowded beyond reach: the shortest text anywhere in the view, the
    // nearest free place, with its leader line.
    const int t = static_cast<int>(label.sizes.size()) - 1;
    const QSizeF size = label.sizes[t];
    const double reach = std::hypot(bounds.width(), bounds.height());
    CandidateOrder anywhere(Around(target, size, reach, options.step_px));
    for (size_t k = 0; const Candidate* c = anywhere.At(k); ++k) {
      QLineF leader;
      if (fits(c->box, false, &leader)) {
        take(t, c->box, leader);
        break;
      }
    }
  }
  return out;
}

}  // namespace heed::ui
