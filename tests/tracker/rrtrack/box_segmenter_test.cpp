#include "tracker/rrtrack/box_segmenter.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "tracker/core/mask_statistics.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/rrtrack/color_depth_segmenter.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

using testing::MaskIou;
using testing::ViewInObj;

TEST_CASE("BoxSegmenter segments where its box tracker sees a fast target, the colour-depth segmenter alone where "
          "the stale prediction is",
          "[box_segmenter]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  testing::TestScene scene(asset);
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  const Intrinsics k = testing::TestIntrinsics(320, 240, 260.0);
  const Eigen::Matrix3d rotation = AxisAngleRotation(Eigen::Vector3d(1.0, 0.4, 0.2).normalized(), 2.2);
  std::vector<testing::TestView> views;
  for (int i = 0; i < 4; ++i) {
    // 3 cm a frame at 0.5 m: 16 px, a quarter of the object's size.
    views.push_back(scene.Render(Rigid3d(rotation, Eigen::Vector3d(-0.06 + 0.03 * i, 0.0, 0.5)), k, tof, i));
  }
  const double diameter = asset.info.diameter;
  const MaskRenderer renderer(asset.mesh);
  ColorDepthSegmenter alone(views[0].frame, views[0].visible_mask, ViewInObj(views[0].cam_from_obj), diameter);
  BoxSegmenter boxed(std::make_unique<ColorDepthSegmenter>(views[0].frame, views[0].visible_mask,
                                                           ViewInObj(views[0].cam_from_obj), diameter),
                     views[0].frame, views[0].visible_mask);
  for (int i = 1; i < 4; ++i) {
    INFO("frame " << i);
    // The prediction lags: it is the first frame's pose, 1 to 3 steps behind.
    const MaskRender predicted = renderer.Render(views[0].cam_from_obj, k);
    boxed.BeginFrame(views[i].frame);
    alone.BeginFrame(views[i].frame);
    const Segmentation by_box = boxed.Propagate(views[i].frame, predicted, ViewInObj(views[0].cam_from_obj), 4.0);
    const Segmentation by_colour = alone.Propagate(views[i].frame, predicted, ViewInObj(views[0].cam_from_obj), 4.0);
    REQUIRE(boxed.box().has_value());
    const cv::Rect truth = cv::boundingRect(views[i].visible_mask);
    CHECK(std::abs(RectCentre(*boxed.box()).x() - RectCentre(truth).x()) < 6.0);
    const double box_iou = MaskIou(by_box.mask, views[i].visible_mask);
    const double colour_iou = MaskIou(by_colour.mask, views[i].visible_mask);
    INFO("IoU with the truth: box backbone " << box_iou << ", colour-depth alone " << colour_iou);
    CHECK(box_iou > 0.9);
    CHECK(box_iou >= colour_iou);
    // Three steps (48 px) behind, the prediction's shape prior holds the colour-depth mask back.
    if (i == 3) CHECK(box_iou > colour_iou + 0.2);
    // A second Propagate of the same frame (a recovery hypothesis) does not move the box tracker on.
    const cv::Rect before = *boxed.box();
    boxed.Propagate(views[i].frame, predicted, ViewInObj(views[0].cam_from_obj), 4.0);
    CHECK(*boxed.box() == before);
  }
}

TEST_CASE("Shifted moves a render's grid by whole grid pixels", "[box_segmenter]") {
  MaskRender render;
  render.mask = cv::Mat(10, 10, CV_8U, cv::Scalar(255));
  render.area = 100;
  render.scale = 0.5;
  render.roi_scaled = cv::Rect(20, 30, 10, 10);
  const MaskRender moved = Shifted(render, Eigen::Vector2d(8.2, -4.0));
  CHECK(moved.roi_scaled == cv::Rect(24, 28, 10, 10));
  CHECK(moved.FullResolutionRoi().x == render.FullResolutionRoi().x + 8);
}

}  // namespace
}  // namespace rrbench
