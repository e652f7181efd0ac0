// The camera views' label layout (issue 26, "Labels collide exactly where
// the task ends"): LayoutLabels on hand-made rectangles, and the whole
// view's layout (LayoutCameraView) on the final desks of both shared
// examples, where every task ends with its blocks set down side by side.
#include "ui/label_layout.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <QApplication>
#include <QImage>
#include <QPainter>
#include <opencv2/imgproc.hpp>

#include "engine/sim/demonstrator.h"
#include "engine/sim/render_scene.h"
#include "engine/sim/scenario.h"
#include "ui/view_painter.h"

namespace heed::ui {
namespace {

bool Overlap(const QRectF& a, const QRectF& b) {
  return a.left() < b.right() && b.left() < a.right() && a.top() < b.bottom() && b.top() < a.bottom();
}

// Four 20 px blocks set down in a row, 4 px apart, as a task ends.
std::vector<LabelRequest> Row(int n, double width = 110) {
  std::vector<LabelRequest> out;
  for (int i = 0; i < n; ++i) {
    LabelRequest r;
    r.target = QRectF(200 + i * 24, 200, 20, 20);
    r.sizes = {QSizeF(width, 16), QSizeF(width / 2, 16), QSizeF(14, 16)};
    out.push_back(r);
  }
  return out;
}

TEST(LayoutLabels, ALoneLabelSitsJustAboveItsBlock) {
  LabelRequest r;
  r.target = QRectF(100, 100, 30, 30);
  r.sizes = {QSizeF(80, 16)};
  const auto placed = LayoutLabels({r}, {}, QRectF(0, 0, 640, 480));
  ASSERT_TRUE(placed[0].placed);
  EXPECT_EQ(placed[0].text, 0);
  EXPECT_DOUBLE_EQ(placed[0].box.bottom(), 100);
  EXPECT_DOUBLE_EQ(placed[0].box.center().x(), 115);
  EXPECT_FALSE(placed[0].leader);
}

TEST(LayoutLabels, BlocksSideBySideGetLabelsApartWithLeaders) {
  const auto requests = Row(4);
  const auto placed = LayoutLabels(requests, {}, QRectF(0, 0, 640, 480));
  for (size_t i = 0; i < placed.size(); ++i) {
    ASSERT_TRUE(placed[i].placed) << i;
    EXPECT_EQ(placed[i].text, 0) << i << ": there is room for the full text";
    EXPECT_FALSE(Overlap(placed[i].box, requests[i].target)) << i << " covers its own block";
    for (size_t j = 0; j < i; ++j) EXPECT_FALSE(Overlap(placed[i].box, placed[j].box)) << i << " on " << j;
    const QRectF t = requests[i].target.adjusted(-3.01, -3.01, 3.01, 3.01);
    if (placed[i].leader) {
      // The leader runs from the label's edge to its own block's edge.
      EXPECT_TRUE(t.contains(placed[i].leader_to)) << i;
      const QRectF b = placed[i].box.adjusted(-0.01, -0.01, 0.01, 0.01);
      EXPECT_TRUE(b.contains(placed[i].leader_from)) << i;
    } else {
      // Without one, the label touches its block.
      EXPECT_TRUE(t.intersects(placed[i].box)) << i << " is apart from its block without a leader";
    }
  }
  // The first (most relevant) keeps the caption place above its block.
  EXPECT_DOUBLE_EQ(placed[0].box.bottom(), requests[0].target.top());
}

// A block ringed by what must stay clear (tags all round it): no place
// touches it, so its label goes further and a leader line leads back.
TEST(LayoutLabels, ALabelMovedAwayGetsALeaderLine) {
  LabelRequest r;
  r.target = QRectF(100, 100, 20, 20);
  r.sizes = {QSizeF(60, 16)};
  const std::vector<QRectF> ring = {QRectF(40, 60, 140, 38), QRectF(40, 122, 140, 38), QRectF(40, 98, 58, 24),
                                    QRectF(122, 98, 58, 24)};
  const auto placed = LayoutLabels({r}, ring, QRectF(0, 0, 640, 480));
  ASSERT_TRUE(placed[0].placed);
  EXPECT_TRUE(placed[0].leader);
  for (const QRectF& k : ring) EXPECT_FALSE(Overlap(placed[0].box, k));
  EXPECT_TRUE(r.target.adjusted(-0.01, -0.01, 0.01, 0.01).contains(placed[0].leader_to));
}

TEST(LayoutLabels, ShortensWhenCrowdedAndNeverCoversWhatMustStayClear) {
  // A small view: the full texts do not all fit within reach.
  const auto requests = Row(4, 300);
  const std::vector<QRectF> tags = {QRectF(204, 204, 10, 10), QRectF(228, 204, 10, 10)};
  const QRectF bounds(150, 150, 320, 120);
  const auto placed = LayoutLabels(requests, tags, bounds);
  bool shortened = false;
  for (size_t i = 0; i < placed.size(); ++i) {
    ASSERT_TRUE(placed[i].placed) << i;
    shortened = shortened || placed[i].text > 0;
    EXPECT_TRUE(bounds.contains(placed[i].box)) << i;
    for (const QRectF& tag : tags) EXPECT_FALSE(Overlap(placed[i].box, tag)) << i;
    for (size_t j = 0; j < i; ++j) EXPECT_FALSE(Overlap(placed[i].box, placed[j].box)) << i << " on " << j;
  }
  EXPECT_TRUE(shortened);
}

TEST(LayoutLabels, ALabelThatFitsNowhereIsLeftOut) {
  LabelRequest r;
  r.target = QRectF(10, 10, 10, 10);
  r.sizes = {QSizeF(200, 16)};
  const auto placed = LayoutLabels({r}, {}, QRectF(0, 0, 100, 100));
  EXPECT_FALSE(placed[0].placed);
  LabelLayoutOptions options;
  options.step_px = 0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("step_px"), std::string::npos);
}

// A shared example's final desk as the pipeline would report it in one
// camera: each block's projected box (its convex hull, as the block tracker
// makes it) and every tag facing the camera, projected with the scenario's
// own cameras. This is drawing input, not recognizer input. Every label is
// made as long as it can be (three-digit TRV, "1 cam", a registered block's
// badge) so the layout is tested at its most crowded.
FrameResult FinalDesk(const Scenario& scenario) {
  const Demonstrator demonstrator(scenario);
  const DeskState state = demonstrator.StateAt(demonstrator.duration_s());
  const RenderScene scene(scenario);
  FrameResult frame;
  frame.frame = demonstrator.frame_count() - 1;
  frame.t_s = demonstrator.duration_s();
  for (int c = 0; c < 2; ++c) {
    const CameraSpec& camera = scenario.cameras[c];
    const Rigid3d camera_from_world = camera.CameraFromWorld();
    frame.camera_from_world[c] = camera_from_world;
    for (const SceneTag& tag : scene.Tags(state)) {
      if (tag.normal_in_world.dot(camera.position - tag.center_in_world) <= 0) continue;  // faces away
      TagDetection d;
      d.id = tag.tag;
      bool in_front = true;
      const auto corners = tag.CornersInWorld();
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector2d px;
        in_front = in_front && ProjectToPixel(camera.intrinsics, camera_from_world * corners[k], &px);
        d.corners_px[k] = px;
      }
      if (in_front) frame.detections[c].push_back(d);
    }
  }
  for (const BlockState& b : state.blocks) {
    const BlockSpec* spec = scenario.FindBlock(b.id);
    TrackedBlock block;
    block.id = b.id;
    block.size_m = spec->size_m;
    block.position_in_world = b.center_in_world;
    block.ever_seen = true;
    block.seen_by = 1;
    for (int c = 0; c < 2; ++c) {
      std::vector<cv::Point2f> corners;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d offset((k & 1 ? 0.5 : -0.5) * spec->size_m, (k & 2 ? 0.5 : -0.5) * spec->size_m,
                                     (k & 4 ? 0.5 : -0.5) * spec->size_m);
        const Eigen::Vector3d corner = b.center_in_world + b.world_from_block_rotation * offset;
        Eigen::Vector2d px;
        if (ProjectToPixel(scenario.cameras[c].intrinsics, scenario.cameras[c].CameraFromWorld() * corner,
                           &px))
          corners.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
      }
      cv::convexHull(corners, block.image_hull[c]);
    }
    frame.world.blocks.push_back(block);
    frame.relevance.trv[b.id] = 100.0 + 7.3 * b.id;  // "107.3", ...
    frame.relevance.relevant.push_back(b.id);
  }
  frame.relevance.registered = scenario.expected.registered;
  if (frame.relevance.registered.empty()) frame.relevance.registered.push_back(state.blocks.front().id);
  return frame;
}

void ExpectReadable(const std::string& name, QSize size) {
  const ScenarioLoadResult loaded = LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name);
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  const FrameResult frame = FinalDesk(loaded.scenario);
  ViewStyle style;
  for (int c = 0; c < 2; ++c) style.intrinsics[c] = loaded.scenario.cameras[c].intrinsics;
  for (const auto& marker : loaded.scenario.table.markers) style.marker_tags.push_back(marker.tag);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(name + " camera " + std::to_string(c) + " at " + std::to_string(size.width()) + "x" +
                 std::to_string(size.height()));
    const ViewLayout layout =
        LayoutCameraView(QRect(QPoint(0, 0), size), frame, c, style, QApplication::font());
    int blocks_in_view = 0;
    for (const TrackedBlock& b : frame.world.blocks) blocks_in_view += b.image_hull[c].size() >= 3;
    ASSERT_GT(frame.detections[c].size(), 4u) << "the cameras see the tags";
    // Every block has a label, inside the image.
    EXPECT_EQ(static_cast<int>(layout.labels.size()), blocks_in_view);
    const double sx = layout.fit.width() / layout.image_size.width();
    const double sy = layout.fit.height() / layout.image_size.height();
    for (size_t i = 0; i < layout.labels.size(); ++i) {
      const ViewLabel& label = layout.labels[i];
      EXPECT_TRUE(layout.fit.contains(label.box)) << label.text.toStdString();
      // No two labels intersect.
      for (size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(Overlap(label.box, layout.labels[j].box))
            << label.text.toStdString() << " on " << layout.labels[j].text.toStdString();
      }
      // No label covers a tag corner (block tags and table markers).
      for (const TagDetection& tag : frame.detections[c]) {
        for (const auto& corner : tag.corners_px) {
          const QPointF p(layout.fit.left() + corner.x() * sx, layout.fit.top() + corner.y() * sy);
          EXPECT_FALSE(label.box.contains(p))
              << label.text.toStdString() << " covers a corner of tag " << tag.id;
        }
      }
    }
  }
}

// The camera view's own size (640x480), its size in the window at 1600x900
// (about 480x360) and at 1280x800 (about 370x280).
TEST(LayoutCameraView, FinalDeskOfTask1HasLabelsApartAndOffTheTags) {
  for (QSize size : {QSize(640, 480), QSize(480, 360), QSize(370, 278)})
    ExpectReadable("task1-example.json", size);
}

TEST(LayoutCameraView, FinalDeskOfTask2HasLabelsApartAndOffTheTags) {
  for (QSize size : {QSize(640, 480), QSize(480, 360), QSize(370, 278)})
    ExpectReadable("task2-example.json", size);
}

// What is painted is what the layout said: the label's box is drawn dark
// where the layout put it.
TEST(LayoutCameraView, PaintCameraViewDrawsTheLabelsWhereTheLayoutPutsThem) {
  const ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  FrameResult frame = FinalDesk(loaded.scenario);
  for (int c = 0; c < 2; ++c) frame.image[c] = cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  ViewStyle style;
  style.show_saliency = false;
  style.show_axes = false;
  QImage out(640, 480, QImage::Format_RGB32);
  QPainter painter(&out);
  PaintCameraView(&painter, out.rect(), frame, 0, style);
  painter.end();
  const ViewLayout layout = LayoutCameraView(out.rect(), frame, 0, style, QApplication::font());
  ASSERT_FALSE(layout.labels.empty());
  for (const ViewLabel& label : layout.labels) {
    // Left of the text, inside the box's padding: the label's dark background.
    const QPoint p(static_cast<int>(label.box.left() + 3), static_cast<int>(label.box.center().y()));
    EXPECT_LT(out.pixelColor(p).lightness(), 80) << label.text.toStdString();
  }
}

}  // namespace
}  // namespace heed::ui
