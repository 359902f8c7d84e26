#include "tracker/detect/depth_proposals.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

Intrinsics Camera() {
  Intrinsics k;
  k.fx = k.fy = 500.0;
  k.cx = 319.5;
  k.cy = 239.5;
  k.width = 640;
  k.height = 480;
  return k;
}

/// A depth image of a floor 0.5 m below the camera (no depth above the horizon), a 0.2 m
/// square standing on it 2 m away at image column `object_column` (its bottom touching the
/// floor), and a 3 m wide wall 4 m away on the left.
cv::Mat Scene(const Intrinsics& k, double object_column) {
  cv::Mat depth(k.height, k.width, CV_32F, cv::Scalar(0.0f));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      float z = 0.0f;
      if (v > k.cy) z = static_cast<float>(0.5 * k.fy / (v - k.cy));
      const double x_wall = (u - k.cx) * 4.0 / k.fx, y_wall = (v - k.cy) * 4.0 / k.fy;
      if (x_wall > -3.5 && x_wall < -0.5 && y_wall > -1.0 && y_wall < 0.5 && (z == 0.0f || z > 4.0f)) z = 4.0f;
      const double x_object = (u - object_column) * 2.0 / k.fx, y_object = (v - k.cy) * 2.0 / k.fy;
      if (std::abs(x_object) < 0.1 && y_object > 0.3 && y_object <= 0.5) z = 2.0f;
      depth.at<float>(v, u) = z;
    }
  }
  return depth;
}

cv::Rect ObjectBox(const Intrinsics& k, double object_column) {
  const int left = static_cast<int>(std::ceil(object_column - 0.1 * k.fx / 2.0));
  const int top = static_cast<int>(std::ceil(k.cy + 0.3 * k.fy / 2.0));
  return cv::Rect(left, top, static_cast<int>(0.2 * k.fx / 2.0), static_cast<int>(0.2 * k.fy / 2.0));
}

double Iou(const cv::Rect& a, const cv::Rect& b) {
  const double overlap = (a & b).area();
  return overlap / (a.area() + b.area() - overlap);
}

TEST_CASE("depth proposals find an object standing on the floor, not the floor or the wall",
          "[tracker][detect][depth_proposals]") {
  const Intrinsics k = Camera();
  const cv::Mat depth = Scene(k, 420.0);
  const std::vector<DepthProposal> proposals = ProposeFromDepth(depth, k, 0.25);
  REQUIRE(!proposals.empty());
  const cv::Rect truth = ObjectBox(k, 420.0);
  CHECK(Iou(proposals.front().box, truth) > 0.8);
  CHECK(proposals.front().depth == Approx(2.0).margin(0.01));
  CHECK(proposals.front().extent == Approx(std::sqrt(2.0) * 0.2 / 0.25).epsilon(0.1));
  CHECK(proposals.front().mask.size() == proposals.front().box.size());
  CHECK(proposals.front().pixels > 0.9 * truth.area());
  for (const DepthProposal& proposal : proposals) {
    CHECK(proposal.box.x > 260);  // nothing on the wall, which ends at column 257
    CHECK(proposal.box.width < 200);
  }
}

TEST_CASE("depth proposals keep only object-sized surfaces and are deterministic", "[tracker][detect][depth_proposals]") {
  const Intrinsics k = Camera();
  const cv::Mat depth = Scene(k, 420.0);
  // For a 2 m object the 0.2 m square is far too small; for a 2 cm one far too large.
  for (const DepthProposal& proposal : ProposeFromDepth(depth, k, 2.0)) {
    CHECK(Iou(proposal.box, ObjectBox(k, 420.0)) < 0.5);
  }
  for (const DepthProposal& proposal : ProposeFromDepth(depth, k, 0.02)) {
    CHECK(Iou(proposal.box, ObjectBox(k, 420.0)) < 0.5);
  }
  const std::vector<DepthProposal> first = ProposeFromDepth(depth, k, 0.25), second = ProposeFromDepth(depth, k, 0.25);
  REQUIRE(first.size() == second.size());
  for (size_t i = 0; i < first.size(); ++i) CHECK(first[i].box == second[i].box);
  CHECK(ProposeFromDepth(cv::Mat(), k, 0.25).empty());
  CHECK(ProposeFromDepth(cv::Mat::zeros(k.height, k.width, CV_32F), k, 0.25).empty());
}

TEST_CASE("depth proposal options are checked", "[tracker][detect][depth_proposals]") {
  DepthProposalOptions options;
  CHECK_NOTHROW(options.Check());
  options.cell_px = 0;
  CHECK_THROWS_AS(options.Check(), InputError);
  options = DepthProposalOptions();
  options.min_extent = 2.0;
  CHECK_THROWS_AS(options.Check(), InputError);
  CHECK_THROWS_AS(DepthProposalOptions::FromJson({{"cell_size", 2}}, "cfg"), InputError);
  CHECK(DepthProposalOptions::FromJson({{"cell_px", 4}}, "cfg").cell_px == 4);
  CHECK(DepthProposalOptions::FromJson(DepthProposalOptions().ToJson(), "cfg").ToJson() == DepthProposalOptions().ToJson());
  CHECK_THROWS_AS(ProposeFromDepth(cv::Mat::zeros(4, 4, CV_32F), Camera(), 0.0), InputError);
}

}  // namespace
}  // namespace rrbench
