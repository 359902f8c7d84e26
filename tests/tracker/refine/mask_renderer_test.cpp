#include "tracker/refine/mask_renderer.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

TEST_CASE("MaskRenderer agrees with the full renderer's visible mask on its grid", "[mask_renderer]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  testing::TestScene scene(asset);
  const Intrinsics camera = testing::TestIntrinsics();
  Rng rng(5);
  for (double scale : {1.0, 0.5, 0.25}) {
    MaskRendererOptions options;
    options.scale = scale;
    const MaskRenderer renderer(asset.mesh, options);
    for (int trial = 0; trial < 5; ++trial) {
      const Rigid3d pose = testing::RandomTestPose(rng);
      const testing::TestView view = scene.Render(pose, camera, SensorModel{}, trial);
      const MaskRender render = renderer.Render(pose, camera);
      REQUIRE_FALSE(render.empty());
      CHECK(render.mask.cols == render.roi_scaled.width);
      const MaskAgreement same = CompareMasks(SampleOnGrid(view.visible_mask, render), render.mask);
      INFO("scale " << scale << " P " << same.precision << " S " << same.support);
      // Identical silhouettes sampled at the same pixel centres (scale 1) match exactly; at
      // reduced resolution only where a grid centre falls between full-resolution centres.
      CHECK(same.iou > (scale == 1.0 ? 0.999 : 0.9));
      // The crop holds the whole silhouette.
      CHECK(same.observed_area == cv::countNonZero(SampleOnGrid(view.visible_mask, render)));
      const Rigid3d shifted(pose.rotation, pose.translation + Eigen::Vector3d(0.03, 0, 0));
      const MaskRender moved = renderer.Render(shifted, camera, render.FullResolutionRoi());
      const MaskAgreement other = CompareMasks(SampleOnGrid(view.visible_mask, moved), moved.mask);
      CHECK(other.iou < same.iou - 0.1);
    }
  }
}

TEST_CASE("MaskRenderer gives an empty render behind the camera or out of view", "[mask_renderer]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[1];
  const MaskRenderer renderer(asset.mesh);
  const Intrinsics camera = testing::TestIntrinsics();
  CHECK(renderer.Render(Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, -0.5}), camera).empty());
  CHECK(renderer.Render(Rigid3d(Eigen::Matrix3d::Identity(), {5, 0, 0.5}), camera).empty());
}

TEST_CASE("CompareMasks computes the paper's P and S", "[mask_renderer]") {
  cv::Mat observed(10, 10, CV_8U, cv::Scalar(0)), rendered(10, 10, CV_8U, cv::Scalar(0));
  observed(cv::Rect(0, 0, 4, 5)).setTo(255);  // 20 pixels
  rendered(cv::Rect(0, 0, 2, 5)).setTo(255);  // 10 pixels, all inside observed
  const MaskAgreement a = CompareMasks(observed, rendered);
  CHECK(a.precision == Approx(0.5));
  CHECK(a.support == Approx(1.0));
  CHECK(a.iou == Approx(0.5));
  const MaskAgreement empty = CompareMasks(cv::Mat::zeros(3, 3, CV_8U), cv::Mat::zeros(3, 3, CV_8U));
  CHECK(empty.precision == 0.0);
  CHECK(empty.support == 0.0);
}

}  // namespace
}  // namespace rrbench
