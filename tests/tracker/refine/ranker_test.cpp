#include "tracker/refine/ranker.h"

#include <catch2/catch.hpp>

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
      for (const Eigen::Vector3d offset : {Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(0, 0, 0.04)}) {
        const Rigid3d wrong(truth.rotation, truth.translation + offset);
        const RankScore bad = ranker.Score(view.frame, renderer.Render(wrong, camera), histograms);
        INFO(asset.name << " good " << good.score << " bad " << bad.score);
        CHECK(bad.score < good.score);
      }
    }
  }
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
