#include "tracker/detect/linemod_detector.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

using testing::TestAsset;
using testing::TestScene;
using testing::TestView;

const TestAsset& Asset(const std::string& name) {
  static const std::vector<TestAsset> assets = testing::ProceduralAssets();
  for (const TestAsset& asset : assets) {
    if (asset.name == name) return asset;
  }
  throw std::logic_error("no asset " + name);
}

/// A generic view (three faces seen) of the object `range` metres away at `offset` (metres,
/// x and y in the camera frame), turned by `turn` radians about the optical axis.
Rigid3d ViewPose(double range, const Eigen::Vector2d& offset, double turn = 0.0) {
  const Eigen::Matrix3d rotation = AxisAngleRotation(Eigen::Vector3d::UnitZ(), turn) *
                                   AxisAngleRotation(Eigen::Vector3d(1.0, 0.4, 0.2).normalized(), 2.2);
  return Rigid3d(rotation, Eigen::Vector3d(offset.x() * range, offset.y() * range, range));
}

cv::Rect2d MaskBox(const cv::Mat& mask) { return cv::Rect2d(cv::boundingRect(mask)); }

double BoxSize(const cv::Rect2d& box) { return std::sqrt(box.area()); }

}  // namespace

TEST_CASE("LineModDetector finds a rendered object at three sizes and not where it is absent", "[detect]") {
  // The textured box is larger: seen from farther to get the same sizes.
  for (const auto& [name, distance] : {std::pair<const char*, double>{"box", 1.0}, {"textured_box", 1.4}}) {
    INFO(name);
    TestScene scene(Asset(name));
    const Intrinsics k = testing::TestIntrinsics(320, 240, 520.0);
    // The view: the object seen well (about 50 px), left of centre.
    const TestView anchor = scene.Render(ViewPose(0.7 * distance, {-0.08, -0.02}), k, SensorModel{}, 1);
    LineModDetector detector;
    const ViewOutcome added = detector.AddView(anchor.frame.rgb, anchor.visible_mask, 7);
    INFO(added.Reason());
    REQUIRE(added.added);
    REQUIRE(detector.view_count() == 1);

    // Three sizes (about 25, 50 and 90 px), elsewhere in the image and turned a little.
    for (double range : {1.4, 0.7, 0.4}) {
      INFO("range " << range);
      const TestView view = scene.Render(ViewPose(range * distance, {0.06, 0.03}, 0.08), k, SensorModel{}, 2);
      const cv::Rect2d truth = MaskBox(view.visible_mask);
      INFO("size " << BoxSize(truth));
      const std::vector<Detection> found =
          detector.Detect(view.frame.rgb, cv::Rect(0, 0, k.width, k.height), BoxSize(truth));
      REQUIRE_FALSE(found.empty());
      CHECK(BoxIou(found.front().box, truth) >= 0.5);
      CHECK(found.front().view == 7);
      CHECK(found.front().scale == Approx(BoxSize(truth) / BoxSize(MaskBox(anchor.visible_mask))).epsilon(0.3));
      // The expected size is a guess: 20% off, still found.
      const std::vector<Detection> guessed =
          detector.Detect(view.frame.rgb, cv::Rect(0, 0, k.width, k.height), 1.2 * BoxSize(truth));
      REQUIRE_FALSE(guessed.empty());
      CHECK(BoxIou(guessed.front().box, truth) >= 0.5);
    }

    // The same scene without the object (it sits behind the camera).
    const TestView empty = scene.Render(Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -1.0)), k,
                                        SensorModel{}, 3, 1.7);
    REQUIRE(cv::countNonZero(empty.visible_mask) == 0);
    for (double size : {25.0, 50.0, 90.0}) {
      INFO("size " << size);
      const std::vector<Detection> found = detector.Detect(empty.frame.rgb, cv::Rect(0, 0, k.width, k.height), size);
      // Nothing, or nothing that looks like the object in both shape and colour.
      for (const Detection& detection : found) CHECK(detection.color < 0.5);
    }
  }
}

TEST_CASE("LineModDetector searches only its region and is deterministic", "[detect]") {
  TestScene scene(Asset("box"));
  const Intrinsics k = testing::TestIntrinsics(320, 240, 520.0);
  const TestView anchor = scene.Render(ViewPose(0.7, {-0.08, -0.02}), k, SensorModel{}, 1);
  LineModDetector detector;
  REQUIRE(detector.AddView(anchor.frame.rgb, anchor.visible_mask, 0).added);
  const TestView view = scene.Render(ViewPose(0.7, {0.08, 0.03}, 0.05), k, SensorModel{}, 2);
  const cv::Rect2d truth = MaskBox(view.visible_mask);
  const std::vector<Detection> first = detector.Detect(view.frame.rgb, cv::Rect(0, 0, k.width, k.height), BoxSize(truth));
  const std::vector<Detection> again = detector.Detect(view.frame.rgb, cv::Rect(0, 0, k.width, k.height), BoxSize(truth));
  REQUIRE(first.size() == again.size());
  for (size_t i = 0; i < first.size(); ++i) {
    CHECK(first[i].box == again[i].box);
    CHECK(first[i].score == again[i].score);
  }
  // The left half holds no object: nothing found there overlaps it.
  const cv::Rect left(0, 0, k.width / 2 - 10, k.height);
  REQUIRE(truth.x > left.width);
  for (const Detection& detection : detector.Detect(view.frame.rgb, left, BoxSize(truth))) {
    CHECK(BoxIou(detection.box, truth) < 0.1);
    CHECK(detection.box.x + 0.5 * detection.box.width < left.width + 1.0);
  }
}

TEST_CASE("LineModDetector says why a template is refused", "[detect]") {
  LineModDetector detector;
  const cv::Mat grey(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  SECTION("empty mask") {
    const ViewOutcome outcome = detector.AddView(grey, cv::Mat(120, 160, CV_8U, cv::Scalar(0)), 0);
    CHECK_FALSE(outcome.added);
    REQUIRE(outcome.templates.size() == detector.options().template_scales.size());
    CHECK_THAT(outcome.Reason(), Catch::Contains("empty mask"));
  }
  SECTION("tiny object") {
    cv::Mat mask(120, 160, CV_8U, cv::Scalar(0));
    mask(cv::Rect(40, 40, 2, 9)).setTo(255);
    const ViewOutcome outcome = detector.AddView(grey, mask, 0);
    CHECK_FALSE(outcome.added);
    CHECK_THAT(outcome.Reason(), Catch::Contains("2x9 px is under 3 px a side"));
  }
  SECTION("too few features: a uniform patch, and a patch with one edge") {
    cv::Mat mask(120, 160, CV_8U, cv::Scalar(0));
    mask(cv::Rect(40, 30, 50, 40)).setTo(255);
    const ViewOutcome uniform = detector.AddView(grey, mask, 0);
    CHECK_FALSE(uniform.added);
    CHECK_THAT(uniform.Reason(), Catch::Contains("pyramid level 0"));
    CHECK_THAT(uniform.Reason(), Catch::Contains("has 0 colour-gradient features under the mask, fewer than the 16 asked"));
    cv::Mat edge = grey.clone();
    cv::line(edge, {40, 50}, {90, 50}, cv::Scalar(250, 250, 250), 1);
    const ViewOutcome one_edge = detector.AddView(edge, mask, 0);
    CHECK_FALSE(one_edge.added);
    CHECK_THAT(one_edge.Reason(), Catch::Contains("colour-gradient features under the mask, fewer than"));
    CHECK(detector.view_count() == 0);
  }
  SECTION("wrong types are precondition violations") {
    CHECK_THROWS_AS(detector.AddView(cv::Mat(120, 160, CV_8U), cv::Mat(120, 160, CV_8U), 0), std::invalid_argument);
    CHECK_THROWS_AS(detector.AddView(grey, cv::Mat(10, 10, CV_8U), 0), std::invalid_argument);
  }
}

TEST_CASE("LineModDetector keeps at most max_views, replacing the oldest", "[detect]") {
  TestScene scene(Asset("textured_box"));
  const Intrinsics k = testing::TestIntrinsics(320, 240, 520.0);
  LineModDetectorOptions options;
  options.max_views = 2;
  LineModDetector detector(options);
  for (int view = 0; view < 3; ++view) {
    const TestView seen = scene.Render(ViewPose(0.7, {0.0, 0.0}, 0.6 * view), k, SensorModel{}, 1 + view);
    REQUIRE(detector.AddView(seen.frame.rgb, seen.visible_mask, view).added);
  }
  CHECK(detector.view_count() == 2);
  CHECK(detector.template_count() == 2 * static_cast<int>(options.template_scales.size()));
  // The newest view is found as itself; the first is gone.
  const TestView latest = scene.Render(ViewPose(0.7, {0.0, 0.0}, 1.2), k, SensorModel{}, 9);
  const std::vector<Detection> found =
      detector.Detect(latest.frame.rgb, cv::Rect(0, 0, k.width, k.height), BoxSize(MaskBox(latest.visible_mask)));
  REQUIRE_FALSE(found.empty());
  CHECK(found.front().view == 2);
  for (const Detection& detection : found) CHECK(detection.view != 0);
}

TEST_CASE("LineModDetectorOptions check their values and round-trip through JSON", "[detect]") {
  const LineModDetectorOptions defaults;
  const LineModDetectorOptions read = LineModDetectorOptions::FromJson(defaults.ToJson(), "test");
  CHECK(read.ToJson() == defaults.ToJson());
  CHECK_THROWS_AS(LineModDetectorOptions::FromJson({{"template_scales", nlohmann::json::array()}}, "test"), InputError);
  CHECK_THROWS_AS(LineModDetectorOptions::FromJson({{"min_similarity", 0.0}}, "test"), InputError);
  CHECK_THROWS_AS(LineModDetectorOptions::FromJson({{"no_such_key", 1}}, "test"), InputError);
}

}  // namespace rrbench
