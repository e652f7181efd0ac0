#include "ui/view_painter.h"

#include <algorithm>
#include <cmath>

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include "ui/qt_convert.h"

namespace heed::ui {

namespace {

const QColor kBackground(30, 31, 36);
const QColor kMarkerTag(255, 213, 79);   // table markers: yellow
const QColor kBlockTag(77, 208, 225);    // block tags: cyan
const QColor kRegistered(255, 235, 59);  // the "R" badge
const QColor kLabelBackground(20, 20, 24, 200);

QColor Mix(const QColor& a, const QColor& b, double t) {
  return QColor::fromRgbF(a.redF() + (b.redF() - a.redF()) * t, a.greenF() + (b.greenF() - a.greenF()) * t,
                          a.blueF() + (b.blueF() - a.blueF()) * t);
}

// Where a label whose bottom centre sits at `anchor` goes: a box around the
// text, kept inside `bounds` so labels of blocks near the edge stay
// readable.
QRectF LabelBox(const QFontMetricsF& metrics, const QPointF& anchor, const QString& text,
                const QRectF& bounds) {
  const QSizeF size(metrics.horizontalAdvance(text) + 8, metrics.height() + 2);
  QRectF box(anchor.x() - size.width() / 2, anchor.y() - size.height(), size.width(), size.height());
  if (box.left() < bounds.left()) box.moveLeft(bounds.left());
  if (box.right() > bounds.right()) box.moveRight(bounds.right());
  if (box.top() < bounds.top()) box.moveTop(bounds.top());
  if (box.bottom() > bounds.bottom()) box.moveBottom(bounds.bottom());
  return box;
}

// The text in a dark rounded box.
void DrawLabelIn(QPainter* painter, const QRectF& box, const QString& text, const QColor& color) {
  painter->setPen(Qt::NoPen);
  painter->setBrush(kLabelBackground);
  painter->drawRoundedRect(box, 3, 3);
  painter->setPen(color);
  painter->drawText(box, Qt::AlignCenter, text);
}

QRectF DrawLabel(QPainter* painter, const QPointF& anchor, const QString& text, const QColor& color,
                 const QRectF& bounds) {
  const QRectF box = LabelBox(QFontMetricsF(painter->font()), anchor, text, bounds);
  DrawLabelIn(painter, box, text, color);
  return box;
}

// Image pixels to target pixels for an image of image_size fitted in fit.
struct ImageToTarget {
  QRectF fit;
  double sx = 1, sy = 1;
  QPointF operator()(double x, double y) const { return QPointF(fit.left() + x * sx, fit.top() + y * sy); }
};

bool Contains(const std::vector<int>& sorted_or_not, int id) {
  return std::find(sorted_or_not.begin(), sorted_or_not.end(), id) != sorted_or_not.end();
}

void PaintBlocks(QPainter* painter, const FrameResult& frame, int camera, const ViewStyle& style,
                 const ImageToTarget& map) {
  struct Label {
    QRectF region;  // the block's region on screen
    QString text;
    QColor color;
    bool registered = false;
  };
  std::vector<Label> labels;
  for (const TrackedBlock& block : frame.world.blocks) {
    const auto& hull = block.image_hull[camera];
    if (!block.ever_seen || hull.size() < 3) continue;
    QPolygonF polygon;
    for (const auto& p : hull) polygon << map(p.x, p.y);
    const auto trv_it = frame.relevance.trv.find(block.id);
    const double trv = trv_it == frame.relevance.trv.end() ? 0.0 : trv_it->second;
    const bool relevant = Contains(frame.relevance.relevant, block.id);
    const bool registered = Contains(frame.relevance.registered, block.id);
    const bool hidden = block.stale || block.seen_by == 0;
    const bool one_camera = !hidden && block.seen_by == 1;
    const QColor color = TrvColor(trv, style.trv_threshold);
    QColor fill = color;
    fill.setAlpha(hidden ? 40 : 90);
    // Outline: thickness says relevant, the dash says how well it is seen
    // (solid by both cameras, dotted by one or none).
    QPen pen(relevant ? color.lighter(120) : color, relevant ? 3.0 : 1.5);
    pen.setStyle(hidden || one_camera ? Qt::DotLine : Qt::SolidLine);
    pen.setJoinStyle(Qt::RoundJoin);
    painter->setPen(pen);
    painter->setBrush(fill);
    painter->drawPolygon(polygon);

    QString text = QString("%1  TRV %2").arg(block.id).arg(trv, 0, 'f', 1);
    if (hidden) text += "  hidden";
    if (one_camera) text += "  1 cam";
    labels.push_back({polygon.boundingRect(), text, color.lighter(130), registered});
  }

  // Labels after every region, so none is painted over; a label that would
  // cover one already placed (blocks side by side or stacked) moves up a
  // line, then below its block, with a leader line back to it.
  const QFontMetricsF metrics(painter->font());
  const double r = 7;  // the "R" badge's radius
  std::vector<QRectF> placed;
  auto overlaps = [&](const QRectF& box) {
    for (const QRectF& other : placed) {
      if (box.intersects(other)) return true;
    }
    return false;
  };
  for (const Label& label : labels) {
    const double badge = label.registered ? 2 * r + 2 : 0;
    auto box_at = [&](const QPointF& anchor) {
      QRectF box = LabelBox(metrics, anchor, label.text, map.fit);
      return QRectF(box.left(), box.top(), box.width() + badge, box.height());
    };
    const QPointF above(label.region.center().x(), label.region.top() - 2);
    QRectF box = box_at(above);
    for (int step = 1; step <= 3 && overlaps(box); ++step) {
      box = box_at(above - QPointF(0, step * (metrics.height() + 3)));
    }
    if (overlaps(box))
      box = box_at(QPointF(label.region.center().x(), label.region.bottom() + metrics.height() + 4));
    if (box.bottom() < label.region.top() - 4 || box.top() > label.region.bottom()) {
      painter->setPen(QPen(label.color, 1));
      const double y = box.top() > label.region.bottom() ? label.region.bottom() : label.region.top();
      painter->drawLine(
          QPointF(box.center().x(), box.top() > label.region.bottom() ? box.top() : box.bottom()),
          QPointF(label.region.center().x(), y));
    }
    placed.push_back(box);
    const QRectF text_box(box.left(), box.top(), box.width() - badge, box.height());
    DrawLabelIn(painter, text_box, label.text, label.color);
    if (label.registered) {
      // Registered by a shake (paper, III-C): always relevant, whatever the
      // TRV. The badge ends the label, where it covers neither text nor tags.
      const QPointF c(text_box.right() + r + 1, text_box.center().y());
      painter->setPen(QPen(Qt::black, 1));
      painter->setBrush(kRegistered);
      painter->drawEllipse(c, r, r);
      painter->setPen(Qt::black);
      QFont bold = painter->font();
      bold.setBold(true);
      painter->save();
      painter->setFont(bold);
      painter->drawText(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), Qt::AlignCenter, "R");
      painter->restore();
    }
  }
}

void PaintTags(QPainter* painter, const FrameResult& frame, int camera, const ViewStyle& style,
               const ImageToTarget& map) {
  for (const TagDetection& tag : frame.detections[camera]) {
    const QColor color = Contains(style.marker_tags, tag.id) ? kMarkerTag : kBlockTag;
    QPolygonF polygon;
    for (const auto& c : tag.corners_px) polygon << map(c.x(), c.y());
    painter->setPen(QPen(color, 1.5));
    painter->setBrush(Qt::NoBrush);
    painter->drawPolygon(polygon);
    // The id beside the tag, not over it: block tags are 20-40 px wide and a
    // label on top would hide the outline it names.
    const QRectF box = polygon.boundingRect();
    painter->setPen(color);
    painter->drawText(QPointF(box.right() + 2, box.top() + 2), QString::number(tag.id));
  }
}

void PaintAxes(QPainter* painter, const FrameResult& frame, int camera, const ViewStyle& style,
               const QSize& image_size, const ImageToTarget& map) {
  const auto& pose = frame.camera_from_world[camera];
  const CameraIntrinsics& intrinsics = style.intrinsics[camera];
  if (!pose || intrinsics.width_px <= 0 || intrinsics.height_px <= 0) return;
  // The intrinsics are for the calibrated size; an image of another size is
  // the same view scaled.
  const double kx = static_cast<double>(image_size.width()) / intrinsics.width_px;
  const double ky = static_cast<double>(image_size.height()) / intrinsics.height_px;
  auto project = [&](const Eigen::Vector3d& point_in_world, QPointF* out) {
    Eigen::Vector2d px;
    if (!ProjectToPixel(intrinsics, *pose * point_in_world, &px)) return false;
    *out = map(px.x() * kx, px.y() * ky);
    return true;
  };
  QPointF origin;
  if (!project(Eigen::Vector3d::Zero(), &origin)) return;
  const struct {
    Eigen::Vector3d direction;
    QColor color;
    const char* name;
  } axes[] = {{Eigen::Vector3d::UnitX(), QColor(239, 83, 80), "x"},
              {Eigen::Vector3d::UnitY(), QColor(102, 187, 106), "y"},
              {Eigen::Vector3d::UnitZ(), QColor(66, 165, 245), "z"}};
  for (const auto& axis : axes) {
    QPointF end;
    if (!project(axis.direction * style.axis_length_m, &end)) continue;
    painter->setPen(QPen(axis.color, 2.5, Qt::SolidLine, Qt::RoundCap));
    painter->drawLine(origin, end);
    painter->drawText(end + QPointF(3, -3), axis.name);
  }
  painter->setPen(Qt::NoPen);
  painter->setBrush(Qt::white);
  painter->drawEllipse(origin, 2.5, 2.5);
}

}  // namespace

bool ViewStyle::Check(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = "ViewStyle: " + message;
    return false;
  };
  if (!(saliency_opacity >= 0 && saliency_opacity <= 1)) return fail("saliency_opacity must be in [0, 1]");
  if (!(trv_threshold > 0)) return fail("trv_threshold must be positive");
  if (!(axis_length_m > 0)) return fail("axis_length_m must be positive");
  return true;
}

ViewStyle ViewStyleForLayout(const DeskLayout& layout) {
  ViewStyle style;
  style.intrinsics = layout.intrinsics;
  style.camera_names = layout.camera_names;
  for (const auto& marker : layout.markers) style.marker_tags.push_back(marker.tag);
  return style;
}

QColor TrvColor(double trv, double threshold) {
  static const QColor kCold(120, 144, 170);
  static const QColor kWarm(236, 176, 62);
  static const QColor kRelevant(244, 81, 30);
  if (threshold > 0 && trv > threshold) return kRelevant;
  const double t = threshold > 0 ? std::clamp(trv / threshold, 0.0, 1.0) : 0.0;
  return Mix(kCold, kWarm, t);
}

QRectF FitRect(const QSize& image_size, const QRect& target) {
  if (image_size.isEmpty() || target.isEmpty()) return QRectF(target);
  const double scale = std::min(static_cast<double>(target.width()) / image_size.width(),
                                static_cast<double>(target.height()) / image_size.height());
  const QSizeF size(image_size.width() * scale, image_size.height() * scale);
  return QRectF(target.left() + (target.width() - size.width()) / 2,
                target.top() + (target.height() - size.height()) / 2, size.width(), size.height());
}

void PaintCameraView(QPainter* painter, const QRect& target, const FrameResult& frame, int camera,
                     const ViewStyle& style) {
  painter->save();
  painter->setClipRect(target);
  painter->fillRect(target, kBackground);
  QFont font = painter->font();
  font.setPixelSize(12);
  painter->setFont(font);
  if (camera != 0 && camera != 1) {
    painter->setPen(Qt::white);
    painter->drawText(target, Qt::AlignCenter, QString("no camera %1 (0 or 1)").arg(camera));
    painter->restore();
    return;
  }
  const cv::Mat& image = frame.image[camera];
  QSize image_size;
  if (!image.empty()) {
    image_size = QSize(image.cols, image.rows);
  } else if (style.intrinsics[camera].width_px > 0) {
    image_size = QSize(style.intrinsics[camera].width_px, style.intrinsics[camera].height_px);
  } else if (!frame.saliency[camera].empty()) {
    image_size = QSize(frame.saliency[camera].cols, frame.saliency[camera].rows);
  } else {
    image_size = target.size();
  }
  const QRectF fit = FitRect(image_size, target);
  ImageToTarget map{fit, fit.width() / image_size.width(), fit.height() / image_size.height()};
  painter->setRenderHint(QPainter::Antialiasing, true);
  painter->setRenderHint(QPainter::SmoothPixmapTransform, true);

  std::string error;
  const QImage picture = MatToQImage(image, &error);
  if (!picture.isNull()) {
    painter->drawImage(fit, picture);
  } else {
    painter->fillRect(fit, QColor(45, 46, 52));
    painter->setPen(QColor(160, 160, 170));
    painter->drawText(fit, Qt::AlignCenter,
                      image.empty() ? QString("no camera image (the pipeline keeps none: keep_view off)")
                                    : QString::fromStdString(error));
  }
  if (style.show_saliency && !frame.saliency[camera].empty()) {
    const QImage overlay = SaliencyToOverlay(frame.saliency[camera], style.saliency_opacity);
    if (!overlay.isNull()) painter->drawImage(fit, overlay);
  }
  if (style.show_blocks) PaintBlocks(painter, frame, camera, style, map);
  if (style.show_tags) PaintTags(painter, frame, camera, style, map);
  if (style.show_axes) PaintAxes(painter, frame, camera, style, image_size, map);
  if (style.show_caption) {
    QString caption = QString("%1 · frame %2 · %3 s")
                          .arg(QString::fromStdString(style.camera_names[camera]))
                          .arg(frame.frame)
                          .arg(frame.t_s, 0, 'f', 2);
    const bool no_pose = !image.empty() && !frame.camera_from_world[camera];
    const QFontMetricsF metrics(painter->font());
    const QRectF box(fit.left() + 6, fit.top() + 6, metrics.horizontalAdvance(caption) + 10,
                     metrics.height() + 4);
    painter->setPen(Qt::NoPen);
    painter->setBrush(kLabelBackground);
    painter->drawRoundedRect(box, 3, 3);
    painter->setPen(Qt::white);
    painter->drawText(box, Qt::AlignCenter, caption);
    if (no_pose) {
      // Without the table pose there are no block regions or axes; say why.
      DrawLabel(painter, QPointF(fit.center().x(), fit.bottom() - 6),
                "table markers not found: no camera pose", kMarkerTag, fit);
    }
  }
  painter->restore();
}

}  // namespace heed::ui
