#include "ui/view_painter.h"

#include <algorithm>
#include <cmath>

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include "ui/label_layout.h"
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
// text, kept inside `bounds` so labels near the edge stay readable.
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

constexpr double kBadgeRadius = 7;  // the "R" badge's
constexpr int kFontPixels = 12;

QFont ViewFont(const QFont& base) {
  QFont font = base;
  font.setPixelSize(kFontPixels);
  return font;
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

// The size the overlays' pixel coordinates refer to: the camera image's,
// else the calibrated one, else the saliency map's.
QSize ImageSize(const FrameResult& frame, int camera, const ViewStyle& style, const QRect& target) {
  const cv::Mat& image = frame.image[camera];
  if (!image.empty()) return QSize(image.cols, image.rows);
  if (style.intrinsics[camera].width_px > 0)
    return QSize(style.intrinsics[camera].width_px, style.intrinsics[camera].height_px);
  if (!frame.saliency[camera].empty()) return QSize(frame.saliency[camera].cols, frame.saliency[camera].rows);
  return target.size();
}

// A block as drawn in one view.
struct BlockLook {
  int id = -1;
  QPolygonF polygon;
  double trv = 0;
  bool relevant = false;
  bool registered = false;
  bool hidden = false;
  bool one_camera = false;
  QColor color;
};

std::vector<BlockLook> LookOfBlocks(const FrameResult& frame, int camera, const ViewStyle& style,
                                    const ImageToTarget& map) {
  std::vector<BlockLook> out;
  for (const TrackedBlock& block : frame.world.blocks) {
    const auto& hull = block.image_hull[camera];
    if (!block.ever_seen || hull.size() < 3) continue;
    BlockLook look;
    look.id = block.id;
    for (const auto& p : hull) look.polygon << map(p.x, p.y);
    const auto trv_it = frame.relevance.trv.find(block.id);
    look.trv = trv_it == frame.relevance.trv.end() ? 0.0 : trv_it->second;
    look.relevant = Contains(frame.relevance.relevant, block.id);
    look.registered = Contains(frame.relevance.registered, block.id);
    look.hidden = block.stale || block.seen_by == 0;
    look.one_camera = !look.hidden && block.seen_by == 1;
    look.color = TrvColor(look.trv, style.trv_threshold);
    out.push_back(look);
  }
  return out;
}

// A label's texts, longest first: the full one, without "TRV", without how
// it is seen (the dotted outline still says it), the id alone.
std::vector<QString> LabelTexts(const BlockLook& b) {
  const QString id = QString::number(b.id);
  const QString trv = QString::number(b.trv, 'f', 1);
  const QString seen = b.hidden ? QString("  hidden") : b.one_camera ? QString("  1 cam") : QString();
  std::vector<QString> texts = {QString("%1  TRV %2%3").arg(id, trv, seen),
                                QString("%1  %2%3").arg(id, trv, seen)};
  if (!seen.isEmpty()) texts.push_back(QString("%1  %2").arg(id, trv));
  texts.push_back(id);
  return texts;
}

QSizeF TextBoxSize(const QFontMetricsF& metrics, const QString& text, bool registered) {
  return QSizeF(metrics.horizontalAdvance(text) + 8 + (registered ? 2 * kBadgeRadius + 2 : 0),
                metrics.height() + 2);
}

QString CaptionText(const FrameResult& frame, int camera, const ViewStyle& style) {
  return QString("%1 · frame %2 · %3 s")
      .arg(QString::fromStdString(style.camera_names[camera]))
      .arg(frame.frame)
      .arg(frame.t_s, 0, 'f', 2);
}

QRectF CaptionBox(const QFontMetricsF& metrics, const QRectF& fit, const QString& caption) {
  return QRectF(fit.left() + 6, fit.top() + 6, metrics.horizontalAdvance(caption) + 10, metrics.height() + 4);
}

const char kNoPose[] = "table markers not found: no camera pose";

bool NoPose(const FrameResult& frame, int camera) {
  return !frame.image[camera].empty() && !frame.camera_from_world[camera];
}

// A tag's id goes beside its outline, not over it: block tags are 20-40 px
// wide and a label on top would hide the outline it names.
QPointF TagIdAt(const QRectF& outline) { return QPointF(outline.right() + 2, outline.top() + 2); }

void PaintBlocks(QPainter* painter, const std::vector<BlockLook>& blocks) {
  for (const BlockLook& b : blocks) {
    QColor fill = b.color;
    fill.setAlpha(b.hidden ? 40 : 90);
    // Outline: thickness says relevant, the dash says how well it is seen
    // (solid by both cameras, dotted by one or none).
    QPen pen(b.relevant ? b.color.lighter(120) : b.color, b.relevant ? 3.0 : 1.5);
    pen.setStyle(b.hidden || b.one_camera ? Qt::DotLine : Qt::SolidLine);
    pen.setJoinStyle(Qt::RoundJoin);
    painter->setPen(pen);
    painter->setBrush(fill);
    painter->drawPolygon(b.polygon);
  }
}

// After everything else over the image, so nothing covers a label.
void PaintLabels(QPainter* painter, const std::vector<BlockLook>& blocks, const ViewLayout& layout) {
  // Leader lines first, then every label over them.
  for (const ViewLabel& label : layout.labels) {
    if (!label.leader) continue;
    const auto it =
        std::find_if(blocks.begin(), blocks.end(), [&](const BlockLook& b) { return b.id == label.block; });
    const QColor color = it == blocks.end() ? QColor(Qt::white) : it->color.lighter(130);
    painter->setPen(QPen(QColor(20, 20, 24, 200), 3.0, Qt::SolidLine, Qt::RoundCap));
    painter->drawLine(label.leader_from, label.leader_to);
    painter->setPen(QPen(color, 1.2, Qt::SolidLine, Qt::RoundCap));
    painter->drawLine(label.leader_from, label.leader_to);
    painter->setBrush(color);
    painter->setPen(Qt::NoPen);
    painter->drawEllipse(label.leader_to, 2.0, 2.0);
  }
  for (const ViewLabel& label : layout.labels) {
    const auto it =
        std::find_if(blocks.begin(), blocks.end(), [&](const BlockLook& b) { return b.id == label.block; });
    const QColor color = it == blocks.end() ? QColor(Qt::white) : it->color.lighter(130);
    const double r = kBadgeRadius;
    const double badge = label.registered ? 2 * r + 2 : 0;
    const QRectF text_box(label.box.left(), label.box.top(), label.box.width() - badge, label.box.height());
    DrawLabelIn(painter, text_box, label.text, color);
    if (label.registered) {
      // Registered by a shake (paper, III-C): always relevant, whatever the
      // TRV. The badge ends the label, inside its box.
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
    painter->setPen(color);
    painter->drawText(TagIdAt(polygon.boundingRect()), QString::number(tag.id));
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

ViewLayout LayoutCameraView(const QRect& target, const FrameResult& frame, int camera, const ViewStyle& style,
                            const QFont& font) {
  ViewLayout layout;
  if (camera != 0 && camera != 1) return layout;
  layout.image_size = ImageSize(frame, camera, style, target);
  layout.fit = FitRect(layout.image_size, target);
  const ImageToTarget map{layout.fit, layout.fit.width() / layout.image_size.width(),
                          layout.fit.height() / layout.image_size.height()};
  const QFontMetricsF metrics(ViewFont(font));
  if (style.show_tags) {
    for (const TagDetection& tag : frame.detections[camera]) {
      QPolygonF polygon;
      for (const auto& c : tag.corners_px) polygon << map(c.x(), c.y());
      const QRectF outline = polygon.boundingRect();
      layout.keep_clear.push_back(outline.adjusted(-1, -1, 1, 1));
      const QPointF at = TagIdAt(outline);
      const QString id = QString::number(tag.id);
      layout.keep_clear.push_back(
          QRectF(at.x(), at.y() - metrics.ascent(), metrics.horizontalAdvance(id), metrics.height()));
    }
  }
  if (style.show_caption) {
    layout.keep_clear.push_back(CaptionBox(metrics, layout.fit, CaptionText(frame, camera, style)));
    if (NoPose(frame, camera)) {
      layout.keep_clear.push_back(
          LabelBox(metrics, QPointF(layout.fit.center().x(), layout.fit.bottom() - 6), kNoPose, layout.fit));
    }
  }
  if (!style.show_blocks) return layout;
  std::vector<BlockLook> blocks = LookOfBlocks(frame, camera, style, map);
  // The relevant blocks choose their place first (registered, then by TRV):
  // they are what the teacher reads during a demonstration.
  std::stable_sort(blocks.begin(), blocks.end(), [](const BlockLook& a, const BlockLook& b) {
    if (a.relevant != b.relevant) return a.relevant;
    if (a.registered != b.registered) return a.registered;
    return a.trv > b.trv;
  });
  std::vector<LabelRequest> requests;
  std::vector<std::vector<QString>> texts;
  for (const BlockLook& b : blocks) {
    LabelRequest request;
    request.target = b.polygon.boundingRect();
    texts.push_back(LabelTexts(b));
    for (const QString& text : texts.back())
      request.sizes.push_back(TextBoxSize(metrics, text, b.registered));
    requests.push_back(request);
  }
  const std::vector<PlacedLabel> placed = LayoutLabels(requests, layout.keep_clear, layout.fit);
  for (size_t i = 0; i < placed.size(); ++i) {
    if (!placed[i].placed) continue;
    ViewLabel label;
    label.block = blocks[i].id;
    label.text = texts[i][placed[i].text];
    label.box = placed[i].box;
    label.registered = blocks[i].registered;
    label.leader = placed[i].leader;
    label.leader_from = placed[i].leader_from;
    label.leader_to = placed[i].leader_to;
    layout.labels.push_back(label);
  }
  return layout;
}

void PaintCameraView(QPainter* painter, const QRect& target, const FrameResult& frame, int camera,
                     const ViewStyle& style) {
  painter->save();
  painter->setClipRect(target);
  painter->fillRect(target, kBackground);
  const QFont base = painter->font();
  painter->setFont(ViewFont(base));
  if (camera != 0 && camera != 1) {
    painter->setPen(Qt::white);
    painter->drawText(target, Qt::AlignCenter, QString("no camera %1 (0 or 1)").arg(camera));
    painter->restore();
    return;
  }
  const ViewLayout layout = LayoutCameraView(target, frame, camera, style, base);
  const cv::Mat& image = frame.image[camera];
  const QRectF fit = layout.fit;
  const QSize image_size = layout.image_size;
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
    // Only the part with motion: the rest of the overlay is transparent.
    const cv::Mat& saliency = frame.saliency[camera];
    QRect part;
    const QImage overlay = SaliencyOverlayPart(saliency, style.saliency_opacity, &part);
    if (!overlay.isNull()) {
      const double sx = fit.width() / saliency.cols, sy = fit.height() / saliency.rows;
      painter->drawImage(QRectF(fit.left() + part.x() * sx, fit.top() + part.y() * sy, part.width() * sx,
                                part.height() * sy),
                         overlay);
    }
  }
  std::vector<BlockLook> blocks;
  if (style.show_blocks) {
    blocks = LookOfBlocks(frame, camera, style, map);
    PaintBlocks(painter, blocks);
  }
  if (style.show_tags) PaintTags(painter, frame, camera, style, map);
  if (style.show_axes) PaintAxes(painter, frame, camera, style, image_size, map);
  if (style.show_blocks) PaintLabels(painter, blocks, layout);
  if (style.show_caption) {
    const QString caption = CaptionText(frame, camera, style);
    const QFontMetricsF metrics(painter->font());
    const QRectF box = CaptionBox(metrics, fit, caption);
    painter->setPen(Qt::NoPen);
    painter->setBrush(kLabelBackground);
    painter->drawRoundedRect(box, 3, 3);
    painter->setPen(Qt::white);
    painter->drawText(box, Qt::AlignCenter, caption);
    if (NoPose(frame, camera)) {
      // Without the table pose there are no block regions or axes; say why.
      DrawLabelIn(painter, LabelBox(metrics, QPointF(fit.center().x(), fit.bottom() - 6), kNoPose, fit),
                  kNoPose, kMarkerTag);
    }
  }
  painter->restore();
}

}  // namespace heed::ui
