#include "tracker/refine/ranker.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

TEST_CASE("Ranker scores the true pose above displaced hypotheses", "[ranker]") {
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  for (const testing::TestAsset& asset : testing::ProceduralAssets()) {
    testing::TestScene scene(asset);
    const Intrinsics camera = testing::TestIntrinsics();
    const MaskRenderer renderer(asset.mesh);
    const Ranker ranker(asset.info.diameter);
    Rng rng(9);
    for (int trial = 0; trial < 4; ++trial) {
      const Rigid3d truth = testing::RandomTestPose(rng);
      const testing::TestView view = scene.Render(truth, camera, tof, trial);
      ColorHistograms histograms;
      histograms.InitializeFromMask(view.frame.rgb, view.visible_mask, 30);
      const RankScore good = ranker.Score(view.frame, renderer.Render(truth, camera), histograms);
      CHECK(good.depth_inliers > 0.9);
      CHECK(good.free_space < 0.05);
      CHECK(good.silhouette > 0.7);
      for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(0, 0, 0.04)}) {
        const Rigid3d wrong(truth.rotation, truth.translation + offset);
        const RankScore bad = ranker.Score(view.frame, renderer.Render(wrong, camera), histograms);
        INFO(asset.name << " good " << good.score << " bad " << bad.score);
        CHECK(bad.score < good.score);
      }
    }
  }
}

// The view with the object's pixels left of column `cut` hidden by a grey occluder 10 cm nearer.
Frame Occluded(const testing::TestView& view, int cut, cv::Mat* visible) {
  Frame frame = view.frame;
  frame.rgb = view.frame.rgb.clone();
  frame.depth = view.frame.depth.clone();
  *visible = view.visible_mask.clone();
  for (int y = 0; y < frame.depth.rows; ++y) {
    for (int x = 0; x < std::min(cut, frame.depth.cols); ++x) {
      if (!view.visible_mask.at<uchar>(y, x)) continue;
      frame.depth.at<float>(y, x) -= 0.10f;
      frame.rgb.at<cv::Vec3b>(y, x) = {128, 128, 128};
      visible->at<uchar>(y, x) = 0;
    }
  }
  return frame;
}

TEST_CASE("Ranker's occlusion-aware cues judge the true pose by its visible part", "[ranker]") {
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  const testing::TestAsset asset = testing::ProceduralAssets().front();
  testing::TestScene scene(asset);
  const Intrinsics camera = testing::TestIntrinsics();
  const MaskRenderer renderer(asset.mesh);
  RankerOptions aware_options;
  aware_options.occlusion_aware = true;
  const Ranker plain(asset.info.diameter), aware(asset.info.diameter, aware_options);
  Rng rng(5);
  const Rigid3d truth = testing::RandomTestPose(rng);
  const testing::TestView view = scene.Render(truth, camera, tof, 0);
  ColorHistograms histograms;
  histograms.InitializeFromMask(view.frame.rgb, view.visible_mask, 30);
  const MaskRender render = renderer.Render(truth, camera);
  const cv::Rect box = cv::boundingRect(view.visible_mask);

  // Half hidden: the plain cues count the hidden half against the pose, the aware ones do not.
  cv::Mat visible;
  const Frame half = Occluded(view, box.x + box.width / 2, &visible);
  const RankScore plain_half = plain.Score(half, render, histograms, visible);
  const RankScore aware_half = aware.Score(half, render, histograms, visible);
  CHECK(aware_half.visible_share == Approx(0.5).margin(0.15));
  CHECK(aware_half.silhouette > plain_half.silhouette + 0.2);
  CHECK(aware_half.silhouette > 0.7);
  CHECK(aware_half.color > plain_half.color);
  CHECK(aware_half.depth_inliers == plain_half.depth_inliers);  // the depth cues were always aware
  CHECK(aware_half.score > plain_half.score);
  // A wrong pose gains nothing from the occluder.
  const Rigid3d wrong(truth.rotation, truth.translation + Eigen::Vector3d(0.03, 0, 0));
  CHECK(aware.Score(half, renderer.Render(wrong, camera), histograms, visible).score < aware_half.score);

  // Mostly hidden (visible share below min_visible_share): the aware ranker uses every pixel.
  const Frame most = Occluded(view, box.x + box.width * 9 / 10, &visible);
  const RankScore plain_most = plain.Score(most, render, histograms, visible);
  const RankScore aware_most = aware.Score(most, render, histograms, visible);
  CHECK(aware_most.visible_share < aware_options.min_visible_share);
  CHECK(aware_most.silhouette == plain_most.silhouette);
  CHECK(aware_most.color == plain_most.color);
}

TEST_CASE("Ranker options reject a visible share outside [0, 1]", "[ranker]") {
  RankerOptions options;
  options.min_visible_share = 1.5;
  CHECK_THROWS_AS(options.Check(), InputError);
  CHECK_THROWS_AS(RankerOptions::FromJson({{"min_visible_share", -0.1}}, "cfg.json"), InputError);
  CHECK(RankerOptions::FromJson({{"occlusion_aware", true}}, "cfg.json").occlusion_aware);
}

TEST_CASE("Ranker gives an empty render no support", "[ranker]") {
  const Ranker ranker(0.1);
  Frame frame;
  frame.intrinsics = testing::TestIntrinsics();
  const RankScore score = ranker.Score(frame, MaskRender{}, ColorHistograms{});
  CHECK(score.depth_inliers == 0.0);
  CHECK(score.silhouette == 0.0);
  CHECK(score.score < 0.05);
}

}  // namespace
}  // namespace rrbench
