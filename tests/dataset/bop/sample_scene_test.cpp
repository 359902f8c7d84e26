// tests/data/sample_scene is a small hand-made BOP scene folder (with episodes.json) that the demo
// and the command-line tests read. This test checks it still reads as documented; with
// RRBENCH_UPDATE_FIXTURES=1 in the environment it writes the folder anew first.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

const fs::path kSampleScene = fs::path(RRBENCH_TEST_DATA_DIR) / "sample_scene";
constexpr int kFrames = 6;

// Two 4 cm objects 0.5 m in front of a 80x60 camera; object 2 moves right and is hidden in
// frames 2 and 3 (a full occlusion from frame 1 to frame 4).
void WriteSampleScene() {
  fs::remove_all(kSampleScene);
  const Intrinsics intrinsics =
      Intrinsics::FromK((Eigen::Matrix3d() << 80, 0, 39.5, 0, 80, 29.5, 0, 0, 1).finished(), 80, 60);
  BopScene scene;
  for (int image_id = 0; image_id < kFrames; ++image_id) {
    CameraInfo camera;
    camera.intrinsics = intrinsics;
    camera.depth_scale = 1.0;
    scene.cameras[image_id] = camera;
    cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(90, 90, 90));
    cv::Mat depth(60, 80, CV_32F, cv::Scalar(1.0f));
    const bool hidden = image_id == 2 || image_id == 3;
    for (int gt_index = 0; gt_index < 2; ++gt_index) {
      GtPose pose;
      pose.obj_id = gt_index + 1;
      pose.cam_from_obj.translation = Eigen::Vector3d(gt_index == 0 ? -0.1 : -0.05 + 0.03 * image_id, 0.0, 0.5);
      scene.gt[image_id].push_back(pose);
      const Eigen::Vector2d centre = intrinsics.Project(pose.cam_from_obj.translation);
      const cv::Rect box(static_cast<int>(centre.x()) - 3, static_cast<int>(centre.y()) - 3, 7, 7);
      cv::Mat amodal = cv::Mat::zeros(60, 80, CV_8U);
      cv::rectangle(amodal, box, 255, cv::FILLED);
      cv::Mat visible = hidden && gt_index == 1 ? cv::Mat::zeros(60, 80, CV_8U) : amodal.clone();
      rgb.setTo(gt_index == 0 ? cv::Scalar(40, 40, 200) : cv::Scalar(200, 120, 30), visible);
      depth.setTo(0.48f, visible);
      WriteMask(kSampleScene, image_id, gt_index, false, amodal);
      WriteMask(kSampleScene, image_id, gt_index, true, visible);
      GtInfo info;
      info.bbox_obj = {box.x, box.y, box.width, box.height};
      info.px_count_all = cv::countNonZero(amodal);
      info.px_count_valid = info.px_count_all;
      info.px_count_visib = cv::countNonZero(visible);
      info.bbox_visib = info.px_count_visib ? info.bbox_obj : std::array<int, 4>{-1, -1, -1, -1};
      info.visib_fract = static_cast<double>(info.px_count_visib) / info.px_count_all;
      scene.gt_info[image_id].push_back(info);
    }
    if (hidden) cv::rectangle(rgb, cv::Rect(30, 15, 30, 30), cv::Scalar(20, 160, 20), cv::FILLED);
    WriteRgb(kSampleScene, image_id, rgb);
    WriteDepth(kSampleScene, image_id, depth, 1.0);
  }
  WriteBopSceneJson(scene, kSampleScene);
  SceneEpisodes episodes;
  episodes.episodes = {{0, 1, 0, 0, kFrames - 1}, {1, 2, 1, 0, kFrames - 1}};
  LostReappearEvent event;
  event.event_id = 0;
  event.obj_id = 2;
  event.gt_index = 1;
  event.episode_id = 1;
  event.last_visible_image = 1;
  event.reappear_image = 4;
  event.kind = EventKind::kFullOcclusion;
  episodes.events.push_back(event);
  WriteSceneEpisodes(episodes, kSampleScene);
}

TEST_CASE("The sample scene fixture reads as documented", "[fixture]") {
  if (std::getenv("RRBENCH_UPDATE_FIXTURES") != nullptr) WriteSampleScene();
  const BopScene scene = ReadBopScene(kSampleScene);
  REQUIRE(scene.cameras.size() == kFrames);
  REQUIRE(scene.gt.at(0).size() == 2);
  CHECK(scene.gt_info.at(2)[1].visib_fract == 0.0);
  CHECK(scene.gt_info.at(1)[1].visib_fract == 1.0);
  const SceneEpisodes episodes = ReadSceneEpisodes(kSampleScene);
  REQUIRE(episodes.events.size() == 1);
  CHECK(episodes.events[0].reappear_image == 4);
  for (int image_id = 0; image_id < kFrames; ++image_id) {
    const Intrinsics& intrinsics = scene.cameras.at(image_id).intrinsics;
    CHECK(ReadRgb(kSampleScene, image_id, &intrinsics).cols == 80);
    CHECK(cv::countNonZero(ReadMask(kSampleScene, image_id, 1, true, &intrinsics)) ==
          scene.gt_info.at(image_id)[1].px_count_visib);
  }
}

}  // namespace
}  // namespace rrbench
