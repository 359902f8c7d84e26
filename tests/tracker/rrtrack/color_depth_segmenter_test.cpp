#include "tracker/rrtrack/color_depth_segmenter.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

using testing::TestAsset;
using testing::TestScene;
using testing::MaskIou;
using testing::TestView;
using testing::ViewInObj;

constexpr double kDegree = M_PI / 180.0;

/// `pose` off by exactly `angle` radians about a random axis through the object origin and
/// `translation` metres in a random direction.
Rigid3d Offset(const Rigid3d& pose, double angle, double translation, Rng& rng) {
  return Rigid3d(pose.rotation * AxisAngleRotation(rng.UnitVector(), angle),
                 pose.translation + translation * rng.UnitVector());
}

SensorModel Tof() {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kTof;
  return sensor;
}

/// A colour of the most common 16^3 bin under `mask`: the target's typical colour.
cv::Scalar MostCommonColour(const cv::Mat& bgr, const cv::Mat& mask) {
  std::vector<int> count(4096, 0);
  std::vector<cv::Vec3b> example(4096);
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      const int bin = ((c[0] >> 4) << 8) | ((c[1] >> 4) << 4) | (c[2] >> 4);
      ++count[bin];
      example[bin] = c;
    }
  }
  const cv::Vec3b c = example[std::max_element(count.begin(), count.end()) - count.begin()];
  return cv::Scalar(c[0], c[1], c[2]);
}

/// An asset, its scene and a mask renderer, and a segmenter started on a first frame.
struct Setup {
  explicit Setup(const TestAsset& a, const Intrinsics& k = testing::TestIntrinsics())
      : asset(a), scene(asset), renderer(asset.mesh), camera(k) {}
  ColorDepthSegmenter Start(const Rigid3d& pose, uint64_t seed,
                            const ColorDepthSegmenterOptions& options = {}) {
    first = scene.Render(pose, camera, Tof(), seed, plane_gap);
    return ColorDepthSegmenter(first.frame, first.visible_mask, ViewInObj(pose), asset.info.diameter, options);
  }
  TestAsset asset;
  TestScene scene;
  MaskRenderer renderer;
  Intrinsics camera;
  TestView first;
  double plane_gap = 0.25;  // wall behind the object's centre in Start, metres
};

/// `view`'s frame with the target's pixels showing the wall behind it (rendered without the
/// target); the depth is kept.
Frame Camouflaged(Setup& setup, const TestView& view) {
  const Rigid3d away(Eigen::Matrix3d::Identity(), {5.0, 0.0, view.cam_from_obj.translation.z()});
  const TestView wall = setup.scene.Render(away, setup.camera, Tof(), 99);
  Frame frame = view.frame;
  frame.rgb = view.frame.rgb.clone();
  wall.frame.rgb.copyTo(frame.rgb, view.visible_mask);
  return frame;
}

TEST_CASE("ColorDepthSegmenter propagates the visible mask from a true or slightly wrong prediction",
          "[color_depth_segmenter]") {
  Rng rng(11);
  for (const TestAsset& asset : testing::ProceduralAssets()) {
    Setup setup(asset);
    for (int trial = 0; trial < 3; ++trial) {
      const Rigid3d start = testing::RandomTestPose(rng);
      ColorDepthSegmenter segmenter = setup.Start(start, 100 + trial);
      const Rigid3d truth = testing::Perturb(start, 10 * kDegree, 0.02, rng);
      const TestView view = setup.scene.Render(truth, setup.camera, Tof(), 200 + trial);
      const Rigid3d wrong = Offset(truth, 5 * kDegree, 0.01, rng);
      const double margin = 16.0;

      const Segmentation exact = segmenter.Propagate(view.frame, setup.renderer.Render(truth, setup.camera),
                                                     ViewInObj(truth), margin);
      const Segmentation off = segmenter.Propagate(view.frame, setup.renderer.Render(wrong, setup.camera),
                                                   ViewInObj(wrong), margin);
      INFO(asset.name << " trial " << trial);
      CHECK(MaskIou(exact.mask, view.visible_mask) > 0.85);
      CHECK(MaskIou(off.mask, view.visible_mask) > 0.7);
      // The reported area and region describe the mask.
      CHECK(exact.area == cv::countNonZero(exact.mask));
      CHECK(exact.mask.size() == view.frame.rgb.size());
      CHECK(cv::countNonZero(exact.mask(exact.roi)) == exact.area);
      CHECK(exact.likelihood > 0.0);
    }
  }
}

TEST_CASE("ColorDepthSegmenter excludes an occluder nearer than the predicted surface",
          "[color_depth_segmenter]") {
  Setup setup(testing::ProceduralAssets()[0]);
  Rng rng(3);
  const Rigid3d pose = testing::RandomTestPose(rng);
  ColorDepthSegmenter segmenter = setup.Start(pose, 1);
  const TestView view = setup.scene.Render(pose, setup.camera, Tof(), 2);
  const MaskRender predicted = setup.renderer.Render(pose, setup.camera);

  // A patch over the left third of the object and the wall beside it, all in the target's
  // colours (its own pixels, the wall painted in its most common colour) so that only depth
  // can tell it apart; placed 10 cm in front of the object.
  const cv::Rect box = cv::boundingRect(view.visible_mask);
  const cv::Rect patch(box.x - 4, box.y - 4, box.width / 3 + 4, box.height + 8);
  const float object_depth = static_cast<float>(cv::mean(view.frame.depth, view.visible_mask)[0]);
  cv::Mat patch_mask = cv::Mat::zeros(view.visible_mask.size(), CV_8U);
  patch_mask(patch).setTo(255);
  cv::Mat visible_patch, wall_patch;
  cv::bitwise_and(patch_mask, view.visible_mask, visible_patch);
  cv::bitwise_and(patch_mask, ~view.visible_mask, wall_patch);
  REQUIRE(cv::countNonZero(visible_patch) > 200);

  Frame painted = view.frame;
  painted.rgb = view.frame.rgb.clone();
  painted.rgb.setTo(MostCommonColour(view.frame.rgb, view.visible_mask), wall_patch);
  Frame occluded = painted;
  occluded.depth = view.frame.depth.clone();
  occluded.depth(patch).setTo(object_depth - 0.10f);

  const Segmentation with_occluder = segmenter.Propagate(occluded, predicted, ViewInObj(pose), 16.0);
  cv::Mat in_patch;
  cv::bitwise_and(with_occluder.mask, patch_mask, in_patch);
  CHECK(cv::countNonZero(in_patch) < 0.03 * cv::countNonZero(visible_patch));
  cv::Mat unoccluded;
  cv::bitwise_and(view.visible_mask, ~patch_mask, unoccluded);
  CHECK(MaskIou(with_occluder.mask, unoccluded) > 0.8);

  // Control: at the object's depth the same pixels are kept, so it is the depth test that
  // excludes the occluder.
  const Segmentation without_occluder = segmenter.Propagate(painted, predicted, ViewInObj(pose), 16.0);
  cv::Mat kept;
  cv::bitwise_and(without_occluder.mask, visible_patch, kept);
  CHECK(cv::countNonZero(kept) > 0.8 * cv::countNonZero(visible_patch));
}

TEST_CASE("ColorDepthSegmenter keeps only the regions connected to the prediction", "[color_depth_segmenter]") {
  // A target-coloured blob at the target's depth inside the search window but apart from the
  // predicted silhouette (a distractor, or a part of the image the prior does not explain).
  Setup setup(testing::ProceduralAssets()[2]);
  Rng rng(6);
  const Rigid3d pose = testing::RandomTestPose(rng);
  ColorDepthSegmenter segmenter = setup.Start(pose, 3);
  const TestView view = setup.scene.Render(pose, setup.camera, Tof(), 4);
  const MaskRender predicted = setup.renderer.Render(pose, setup.camera);
  const cv::Rect box = cv::boundingRect(view.visible_mask);
  const cv::Rect blob(box.x + box.width + 8, box.y + box.height / 2 - 5, 10, 10);
  Frame frame = view.frame;
  frame.rgb = view.frame.rgb.clone();
  frame.depth = view.frame.depth.clone();
  frame.rgb(blob).setTo(MostCommonColour(view.frame.rgb, view.visible_mask));
  frame.depth(blob).setTo(cv::mean(view.frame.depth, view.visible_mask)[0]);
  const double margin = 24.0;
  const Segmentation s = segmenter.Propagate(frame, predicted, ViewInObj(pose), margin);
  REQUIRE(s.roi.contains(blob.br()));
  CHECK(cv::countNonZero(s.mask(blob)) == 0);
  CHECK(MaskIou(s.mask, view.visible_mask) > 0.85);
}

TEST_CASE("ColorDepthSegmenter's entropy is in [0, 1] and higher when the target looks like the background",
          "[color_depth_segmenter]") {
  // Camouflage by editing the images: the target's pixels show the wall behind it (rendered
  // without the target), its depth stays. The segmenter starts on a camouflaged first frame too,
  // so that its memory holds the background's colours as the target's.
  Setup setup(testing::ProceduralAssets()[0]);
  auto camouflage = [&](const TestView& view) { return Camouflaged(setup, view); };
  Rng rng(21);
  for (int trial = 0; trial < 3; ++trial) {
    const Rigid3d pose = testing::RandomTestPose(rng);
    const Rigid3d next = testing::Perturb(pose, 5 * kDegree, 0.01, rng);
    const TestView first = setup.scene.Render(pose, setup.camera, Tof(), 30 + trial);
    const TestView view = setup.scene.Render(next, setup.camera, Tof(), 40 + trial);
    const MaskRender predicted = setup.renderer.Render(next, setup.camera);
    ColorDepthSegmenter clean(first.frame, first.visible_mask, ViewInObj(pose), setup.asset.info.diameter);
    ColorDepthSegmenter camouflaged(camouflage(first), first.visible_mask, ViewInObj(pose), setup.asset.info.diameter);
    const Segmentation a = clean.Propagate(view.frame, predicted, ViewInObj(next), 16.0);
    const Segmentation b = camouflaged.Propagate(camouflage(view), predicted, ViewInObj(next), 16.0);
    INFO("trial " << trial << " clean H " << a.entropy << " camouflaged H " << b.entropy);
    REQUIRE_FALSE(a.empty());
    REQUIRE_FALSE(b.empty());
    for (const Segmentation* s : {&a, &b}) {
      CHECK(s->entropy >= 0.0);
      CHECK(s->entropy <= 1.0);
    }
    CHECK(a.entropy + 0.2 < b.entropy);
  }
}

TEST_CASE("ColorDepthSegmenter falls back on the predicted silhouette without colour or depth evidence",
          "[color_depth_segmenter]") {
  Setup setup(testing::ProceduralAssets()[3]);
  Rng rng(12);
  const Rigid3d pose = testing::RandomTestPose(rng);
  const TestView first = setup.scene.Render(pose, setup.camera, Tof(), 70);
  ColorDepthSegmenter segmenter(Camouflaged(setup, first), first.visible_mask, ViewInObj(pose), setup.asset.info.diameter);
  const TestView view = setup.scene.Render(pose, setup.camera, Tof(), 71);
  Frame frame = Camouflaged(setup, view);
  frame.depth = cv::Mat::zeros(frame.depth.size(), CV_32F);  // no depth measured
  const Segmentation s = segmenter.Propagate(frame, setup.renderer.Render(pose, setup.camera), ViewInObj(pose), 16.0);
  INFO("IoU " << MaskIou(s.mask, view.visible_mask) << " H " << s.entropy);
  CHECK(MaskIou(s.mask, view.visible_mask) > 0.8);
  CHECK(s.entropy > 0.8);  // and says that it saw nothing to support it
}

TEST_CASE("ColorDepthSegmenter gives an empty mask for an empty prediction", "[color_depth_segmenter]") {
  Setup setup(testing::ProceduralAssets()[1]);
  Rng rng(8);
  const Rigid3d pose = testing::RandomTestPose(rng);
  ColorDepthSegmenter segmenter = setup.Start(pose, 5);
  const TestView view = setup.scene.Render(pose, setup.camera, Tof(), 6);
  const MaskRender behind = setup.renderer.Render(Rigid3d(pose.rotation, {0, 0, -0.5}), setup.camera);
  REQUIRE(behind.empty());
  for (const MaskRender& predicted : {behind, MaskRender{}}) {
    const Segmentation s = segmenter.Propagate(view.frame, predicted, ViewInObj(pose), 16.0);
    CHECK(s.empty());
    CHECK(s.area == 0);
    CHECK(s.entropy == 1.0);
    CHECK(s.mask.size() == view.frame.rgb.size());
    CHECK(cv::countNonZero(s.mask) == 0);
  }
  // Control: the true prediction of the same frame is not empty.
  CHECK_FALSE(segmenter.Propagate(view.frame, setup.renderer.Render(pose, setup.camera), ViewInObj(pose), 16.0).empty());
}

TEST_CASE("ColorDepthSegmenter's Search finds the target far from the last prediction", "[color_depth_segmenter]") {
  Rng rng(17);
  for (const TestAsset& asset : testing::ProceduralAssets()) {
    Setup setup(asset);
    const Eigen::Matrix3d rotation = rng.UniformRotation();
    const Rigid3d start(rotation, {-0.12, -0.03, 0.7});
    ColorDepthSegmenter segmenter = setup.Start(start, 50);
    const Rigid3d moved(rotation * AxisAngleRotation(rng.UnitVector(), 20 * kDegree), {0.12, 0.04, 0.7});
    const TestView view = setup.scene.Render(moved, setup.camera, Tof(), 51);
    INFO(asset.name);
    // The old prediction no longer finds it ...
    const Segmentation stale = segmenter.Propagate(view.frame, setup.renderer.Render(start, setup.camera),
                                                   ViewInObj(start), 16.0);
    CHECK(MaskIou(stale.mask, view.visible_mask) < 0.1);
    // ... the whole-frame search does.
    const std::vector<Segmentation> candidates = segmenter.Search(view.frame, 3);
    REQUIRE_FALSE(candidates.empty());
    CHECK(candidates.size() <= 3);
    CHECK(MaskIou(candidates[0].mask, view.visible_mask) > 0.5);
    for (size_t i = 1; i < candidates.size(); ++i) CHECK(candidates[i].likelihood <= candidates[i - 1].likelihood);
    for (const Segmentation& c : candidates) {
      CHECK(c.area == cv::countNonZero(c.mask));
      CHECK(c.entropy >= 0.0);
      CHECK(c.entropy <= 1.0);
    }
    // Nothing target-like when the target is out of view.
    const TestView gone = setup.scene.Render(Rigid3d(rotation, {3.0, 0.0, 0.7}), setup.camera, Tof(), 52);
    CHECK(segmenter.Search(gone.frame, 3).empty());
    CHECK(segmenter.Search(view.frame, 0).empty());
  }
}

TEST_CASE("ColorDepthSegmenter's long-term memory merges near views and evicts beyond its size",
          "[color_depth_segmenter]") {
  Setup setup(testing::ProceduralAssets()[0]);
  Rng rng(4);
  const Rigid3d pose = testing::RandomTestPose(rng);
  ColorDepthSegmenterOptions options;
  options.max_keyframes = 4;
  ColorDepthSegmenter segmenter = setup.Start(pose, 9, options);
  REQUIRE(segmenter.keyframe_count() == 1);
  const Eigen::Vector3d view = ViewInObj(pose);
  const Eigen::Vector3d axis = view.unitOrthogonal();
  auto turned = [&](double angle) { return Eigen::Vector3d(AxisAngleRotation(axis, angle) * view); };
  segmenter.WriteLongTerm(setup.first.frame, setup.first.visible_mask, turned(10 * kDegree));
  CHECK(segmenter.keyframe_count() == 1);  // within 20 deg: merged
  segmenter.WriteLongTerm(setup.first.frame, setup.first.visible_mask, turned(40 * kDegree));
  CHECK(segmenter.keyframe_count() == 2);  // beyond: inserted
  for (int i = 0; i < 6; ++i) {
    segmenter.WriteLongTerm(setup.first.frame, setup.first.visible_mask, turned((80 + 40 * i) * kDegree));
  }
  CHECK(segmenter.keyframe_count() == 4);
  // An empty mask writes nothing.
  segmenter.WriteLongTerm(setup.first.frame, cv::Mat::zeros(setup.first.visible_mask.size(), CV_8U),
                          turned(-90 * kDegree));
  CHECK(segmenter.keyframe_count() == 4);
}

TEST_CASE("ColorDepthSegmenter's short-term memory learns a changed appearance", "[color_depth_segmenter]") {
  // The first frame shows a red box; then the target turns green (the cylinder's colour). Without
  // writes the green target is background-coloured; after a few short-term writes of its
  // verified mask it is target-coloured again.
  const std::vector<TestAsset> assets = testing::ProceduralAssets();
  TestAsset green = assets[0];
  green.material = assets[1].material;
  Setup red_setup(assets[0]), green_setup(green);
  Rng rng(13);
  const Rigid3d pose = testing::RandomTestPose(rng);
  ColorDepthSegmenter segmenter = red_setup.Start(pose, 60);
  const TestView view = green_setup.scene.Render(pose, green_setup.camera, Tof(), 61);
  const MaskRender predicted = green_setup.renderer.Render(pose, green_setup.camera);
  const Segmentation before = segmenter.Propagate(view.frame, predicted, ViewInObj(pose), 16.0);
  Segmentation truth;
  truth.mask = view.visible_mask.clone();
  truth.area = cv::countNonZero(truth.mask);
  for (int i = 0; i < 5; ++i) segmenter.WriteShortTerm(view.frame, truth);
  const Segmentation after = segmenter.Propagate(view.frame, predicted, ViewInObj(pose), 16.0);
  INFO("likelihood before " << before.likelihood << " after " << after.likelihood);
  // Unseen colours are neutral (log odds 0), learnt ones strongly target-like.
  CHECK(before.likelihood < 0.5);
  CHECK(after.likelihood > before.likelihood + 1.0);
  CHECK(after.entropy < before.entropy);
}

TEST_CASE("ColorDepthSegmenterOptions reject unknown keys and bad values", "[color_depth_segmenter]") {
  const ColorDepthSegmenterOptions defaults;
  REQUIRE_NOTHROW(defaults.Check());
  const ColorDepthSegmenterOptions round_trip = ColorDepthSegmenterOptions::FromJson(defaults.ToJson(), "test");
  CHECK(round_trip.ToJson() == defaults.ToJson());
  const ColorDepthSegmenterOptions changed =
      ColorDepthSegmenterOptions::FromJson({{"short_term_rate", 0.3}, {"max_keyframes", 8}}, "test");
  CHECK(changed.short_term_rate == 0.3);
  CHECK(changed.max_keyframes == 8);

  auto message = [](const nlohmann::json& json) -> std::string {
    try {
      ColorDepthSegmenterOptions::FromJson(json, "segmenter.json");
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  CHECK_THAT(message({{"short_term_rat", 0.2}}), Catch::Contains("short_term_rat"));
  CHECK_THAT(message({{"short_term_rate", 1.5}}), Catch::Contains("short_term_rate"));
  CHECK_THAT(message({{"min_scale", 0.5}, {"max_scale", 0.25}}), Catch::Contains("max_scale"));
  CHECK_THAT(message({{"bins_per_channel", 12}}), Catch::Contains("bins_per_channel"));
  CHECK_THAT(message({{"shape_amplitude", 0.5}}), Catch::Contains("shape_amplitude"));
  CHECK_THAT(message({{"max_keyframes", 0}}), Catch::Contains("max_keyframes"));
  CHECK_THAT(message({{"occluder_margin", "3 cm"}}), Catch::Contains("occluder_margin"));
  CHECK_THAT(message(nlohmann::json::array()), Catch::Contains("segmenter.json"));

  Setup setup(testing::ProceduralAssets()[0]);
  Rng rng(1);
  ColorDepthSegmenterOptions bad;
  bad.search_max_area_ratio = 0.1;
  CHECK_THROWS_AS(setup.Start(testing::RandomTestPose(rng), 1, bad), InputError);
}

}  // namespace
}  // namespace rrbench
