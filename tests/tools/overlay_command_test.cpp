// rrbench overlay: the estimate and the ground truth drawn where the object is.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dataset/bop/bop_scene.h"
#include "dataset/bop/results_io.h"
#include "support/run_command.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// Pixels of `image` within `tolerance` of the BGR colour, inside `box` and outside it.
std::pair<int, int> CountColour(const cv::Mat& image, const cv::Vec3b& colour, const cv::Rect& box, int tolerance = 12) {
  int inside = 0, outside = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b pixel = image.at<cv::Vec3b>(y, x);
      bool near = true;
      for (int c = 0; c < 3; ++c) near = near && std::abs(pixel[c] - colour[c]) <= tolerance;
      if (!near) continue;
      (box.contains({x, y}) ? inside : outside) += 1;
    }
  }
  return {inside, outside};
}

TEST_CASE("rrbench overlay draws the estimate and the ground truth on the object, every k-th frame and a sheet",
          "[overlay]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 7);
  const fs::path scene_dir = bench / "tiny" / "000001";
  const BopScene scene = ReadBopScene(scene_dir);
  // The ground truth as the estimate, except image 3: lost, no pose.
  std::vector<FrameResult> results;
  for (int image_id = 0; image_id < 7; ++image_id) {
    FrameResult result;
    result.scene_id = 1;
    result.im_id = image_id;
    result.obj_id = 1;
    result.episode_id = 0;
    result.score = 0.9;
    result.state = image_id == 3 ? "lost" : "tracking";
    if (image_id != 3) result.cam_from_obj = scene.gt.at(image_id).at(0).cam_from_obj;
    results.push_back(result);
  }
  WriteResultsJsonl(results, directory.path() / "results.jsonl");

  const fs::path out = directory.path() / "overlay";
  const testing::CommandOutput run = RunRrbench("overlay --bench " + Quote(bench) + " --results " +
                                                Quote(directory.path() / "results.jsonl") + " --out " + Quote(out) +
                                                " --every 3 --sheet-tiles 4 --sheet-tile-width 80");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const fs::path episode = out / "tiny" / "scene000001_obj000001_episode0";
  // Every third image from the first, and the last always.
  for (int image_id : {0, 3, 6}) CHECK(fs::exists(episode / (BopIdName(image_id) + ".png")));
  for (int image_id : {1, 2, 4, 5}) CHECK_FALSE(fs::exists(episode / (BopIdName(image_id) + ".png")));
  const cv::Mat sheet = cv::imread((episode / "contact_sheet.png").string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(sheet.empty());
  CHECK(sheet.cols == 3 * 80);  // three drawn frames, one row

  // The object's visible box (scene_gt_info), grown by the contour's width.
  const std::array<int, 4> bbox = scene.gt_info.at(0).at(0).bbox_visib;
  const cv::Rect object_box(bbox[0] - 4, bbox[1] - 4, bbox[2] + 8, bbox[3] + 8);
  const cv::Mat drawn = cv::imread((episode / "000000.png").string(), cv::IMREAD_COLOR);
  REQUIRE(drawn.size() == cv::Size(160, 120));
  // The tiny object is red on grey, so green and light blue come only from the drawing. The
  // estimate equals the truth here and is drawn over it: green on the object, little elsewhere
  // (the state label is green too).
  const auto [estimate_in, estimate_out] = CountColour(drawn, {60, 220, 60}, object_box);
  CHECK(estimate_in > 50);
  CHECK(estimate_out < estimate_in / 2);
  // The lost frame shows the ground truth and no estimate.
  const cv::Mat lost = cv::imread((episode / "000003.png").string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(lost.empty());
  CHECK(CountColour(lost, {60, 220, 60}, object_box).first < 5);
  CHECK(CountColour(lost, {255, 160, 40}, object_box).first > 20);
}

TEST_CASE("rrbench overlay names a missing results file and exits 2", "[overlay]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 3);
  const testing::CommandOutput run =
      RunRrbench("overlay --bench " + Quote(bench) + " --results " + Quote(directory.path() / "none.jsonl") +
                 " --out " + Quote(directory.path() / "overlay"));
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("none.jsonl") != std::string::npos);
  CHECK_FALSE(fs::exists(directory.path() / "overlay" / "tiny"));
}

}  // namespace
}  // namespace rrbench
