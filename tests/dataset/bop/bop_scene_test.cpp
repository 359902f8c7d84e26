#include "dataset/bop/bop_scene.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::TemporaryDirectory;

constexpr int kWidth = 64;
constexpr int kHeight = 48;

Rigid3d RandomPose(Rng& rng) {
  return Rigid3d(rng.UniformRotation(), Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5),
                                                        rng.Uniform(0.3, 3.0)));
}

// Three images; objects 1, 5 and 7; image 2 has no ground truth for object 7 and image 4 none at all.
BopScene MakeScene(Rng& rng) {
  BopScene scene;
  for (int image_id : {0, 2, 4}) {
    CameraInfo camera;
    camera.intrinsics = Intrinsics::FromK(
        (Eigen::Matrix3d() << 50.5, 0, 31.7, 0, 51.25, 23.9, 0, 0, 1).finished(), kWidth, kHeight);
    camera.depth_scale = 0.1;
    camera.cam_from_world = RandomPose(rng);
    camera.extra["elev"] = 45;
    scene.cameras[image_id] = camera;
    if (image_id == 4) {
      scene.gt[image_id] = {};
      scene.gt_info[image_id] = {};
      continue;
    }
    for (int obj_id : {1, 5, 7}) {
      if (image_id == 2 && obj_id == 7) continue;
      GtPose pose;
      pose.obj_id = obj_id;
      pose.cam_from_obj = RandomPose(rng);
      scene.gt[image_id].push_back(pose);
      GtInfo info;
      info.bbox_obj = {1, 2, 30, 20};
      info.bbox_visib = {3, 4, 10, 12};
      info.px_count_all = 600;
      info.px_count_valid = 590;
      info.px_count_visib = 120;
      info.visib_fract = 0.2;
      scene.gt_info[image_id].push_back(info);
    }
  }
  return scene;
}

cv::Mat RandomImage(Rng& rng, int type) {
  cv::Mat image(kHeight, kWidth, type);
  if (type == CV_8UC3) {
    for (int r = 0; r < kHeight; ++r)
      for (int c = 0; c < kWidth; ++c)
        image.at<cv::Vec3b>(r, c) = cv::Vec3b(rng.UniformInt(0, 255), rng.UniformInt(0, 255), rng.UniformInt(0, 255));
  } else if (type == CV_8U) {
    for (int r = 0; r < kHeight; ++r)
      for (int c = 0; c < kWidth; ++c) image.at<uchar>(r, c) = rng.Uniform() < 0.3 ? 255 : 0;
  } else {
    for (int r = 0; r < kHeight; ++r)
      for (int c = 0; c < kWidth; ++c) image.at<float>(r, c) = rng.Uniform() < 0.1 ? 0.0f : static_cast<float>(rng.Uniform(0.2, 4.0));
  }
  return image;
}

void RequireSamePose(const Rigid3d& a, const Rigid3d& b) {
  REQUIRE((a.rotation - b.rotation).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE((a.translation - b.translation).cwiseAbs().maxCoeff() < 1e-9);
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST_CASE("A scene written and read back is identical", "[bop_scene]") {
  TemporaryDirectory temporary;
  const fs::path scene_dir = temporary.path() / "000001";
  Rng rng(21);
  const BopScene scene = MakeScene(rng);
  WriteBopSceneJson(scene, scene_dir);
  std::map<int, cv::Mat> rgbs, depths, masks;
  for (const auto& [image_id, poses] : scene.gt) {
    rgbs[image_id] = RandomImage(rng, CV_8UC3);
    depths[image_id] = RandomImage(rng, CV_32F);
    masks[image_id] = RandomImage(rng, CV_8U);
    WriteRgb(scene_dir, image_id, rgbs[image_id]);
    WriteDepth(scene_dir, image_id, depths[image_id], scene.cameras.at(image_id).depth_scale);
    for (size_t i = 0; i < poses.size(); ++i) {
      WriteMask(scene_dir, image_id, static_cast<int>(i), false, masks[image_id]);
      WriteMask(scene_dir, image_id, static_cast<int>(i), true, masks[image_id]);
    }
  }

  const BopScene back = ReadBopScene(scene_dir);
  REQUIRE(back.cameras.size() == scene.cameras.size());
  REQUIRE(back.gt.size() == scene.gt.size());
  REQUIRE(back.gt_info.size() == scene.gt_info.size());
  for (const auto& [image_id, camera] : scene.cameras) {
    const CameraInfo& read = back.cameras.at(image_id);
    CHECK(read.intrinsics.K() == camera.intrinsics.K());
    CHECK(read.intrinsics.width == kWidth);
    CHECK(read.intrinsics.height == kHeight);
    CHECK(read.depth_scale == camera.depth_scale);
    REQUIRE(read.cam_from_world.has_value());
    RequireSamePose(*read.cam_from_world, *camera.cam_from_world);
    CHECK(read.extra == camera.extra);
  }
  for (const auto& [image_id, poses] : scene.gt) {
    const std::vector<GtPose>& read = back.gt.at(image_id);
    REQUIRE(read.size() == poses.size());
    for (size_t i = 0; i < poses.size(); ++i) {
      CHECK(read[i].obj_id == poses[i].obj_id);
      RequireSamePose(read[i].cam_from_obj, poses[i].cam_from_obj);
      const GtInfo& info = back.gt_info.at(image_id)[i];
      CHECK(info.bbox_obj == scene.gt_info.at(image_id)[i].bbox_obj);
      CHECK(info.bbox_visib == scene.gt_info.at(image_id)[i].bbox_visib);
      CHECK(info.px_count_valid == 590);
      CHECK(info.visib_fract == 0.2);
      const cv::Mat expected_mask = masks.at(image_id);
      CHECK(SameImage(ReadMask(scene_dir, image_id, static_cast<int>(i), false), expected_mask));
      CHECK(SameImage(ReadMask(scene_dir, image_id, static_cast<int>(i), true), expected_mask));
    }
    const Intrinsics& intrinsics = back.cameras.at(image_id).intrinsics;
    CHECK(SameImage(ReadRgb(scene_dir, image_id, &intrinsics), rgbs.at(image_id)));
    const double depth_scale = back.cameras.at(image_id).depth_scale;
    const cv::Mat depth = ReadDepth(scene_dir, image_id, depth_scale, &intrinsics);
    CHECK(SameImage(DepthToUint16(depth, depth_scale), DepthToUint16(depths.at(image_id), depth_scale)));
  }
  // Writing what was read gives the same files, byte for byte.
  const fs::path again = temporary.path() / "again";
  WriteBopSceneJson(back, again);
  for (const char* name : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json"}) {
    std::ifstream a(scene_dir / name), b(again / name);
    const std::string text_a((std::istreambuf_iterator<char>(a)), {}), text_b((std::istreambuf_iterator<char>(b)), {});
    CHECK(text_a == text_b);
  }
}

TEST_CASE("Depth round trips through OpenEXR", "[bop_scene]") {
  TemporaryDirectory temporary;
  Rng rng(22);
  const cv::Mat depth = RandomImage(rng, CV_32F);
  WriteDepth(temporary.path(), 3, depth, 1.0, DepthFormat::kExr32);
  REQUIRE(fs::exists(temporary.path() / "depth" / "000003.exr"));
  const cv::Mat back = ReadDepth(temporary.path(), 3, 1.0);
  REQUIRE(back.size() == depth.size());
  CHECK(cv::norm(back, depth, cv::NORM_INF) < 1e-6);
}

TEST_CASE("Depth that does not fit uint16 is refused", "[bop_scene]") {
  cv::Mat depth(2, 2, CV_32F, cv::Scalar(7.0f));
  CHECK_NOTHROW(DepthToUint16(depth, 1.0));
  CHECK_THROWS_AS(DepthToUint16(depth, 0.1), InputError);
  depth.at<float>(0, 0) = -1.0f;
  CHECK_THROWS_AS(DepthToUint16(depth, 1.0), InputError);
}

// Writes a valid scene folder with one image and returns its path.
fs::path WriteValidScene(const fs::path& root) {
  Rng rng(23);
  BopScene scene = MakeScene(rng);
  scene.cameras.erase(2);
  scene.cameras.erase(4);
  scene.gt.erase(2);
  scene.gt.erase(4);
  scene.gt_info.erase(2);
  scene.gt_info.erase(4);
  const fs::path scene_dir = root / "000000";
  WriteBopSceneJson(scene, scene_dir);
  WriteRgb(scene_dir, 0, RandomImage(rng, CV_8UC3));
  WriteDepth(scene_dir, 0, RandomImage(rng, CV_32F), 0.1);
  return scene_dir;
}

void Overwrite(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("A broken scene folder gets an error naming the file and the field", "[bop_scene]") {
  TemporaryDirectory temporary;
  const fs::path scene_dir = WriteValidScene(temporary.path());
  REQUIRE_NOTHROW(ReadBopScene(scene_dir));
  const std::string gt_text = [&] {
    std::ifstream stream(scene_dir / "scene_gt.json");
    return std::string((std::istreambuf_iterator<char>(stream)), {});
  }();

  SECTION("missing scene_gt.json") {
    fs::remove(scene_dir / "scene_gt.json");
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt.json") && Catch::Contains("missing"));
  }
  SECTION("malformed JSON") {
    Overwrite(scene_dir / "scene_gt.json", gt_text.substr(0, gt_text.size() / 2));
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt.json") && Catch::Contains("valid JSON"));
  }
  SECTION("a gt entry without cam_t_m2c") {
    nlohmann::json gt = nlohmann::json::parse(gt_text);
    gt["0"][1].erase("cam_t_m2c");
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt.json") && Catch::Contains("0[1].cam_t_m2c") &&
                            Catch::Contains("missing"));
  }
  SECTION("a matrix that is clearly not a rotation") {
    nlohmann::json gt = nlohmann::json::parse(gt_text);
    gt["0"][0]["cam_R_m2c"][0] = gt["0"][0]["cam_R_m2c"][0].get<double>() + 0.3;
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt.json") && Catch::Contains("0[0].cam_R_m2c") &&
                            Catch::Contains("orthonormal") && Catch::Contains("projected"));
  }
  SECTION("a near-rotation (few decimals) is projected onto the nearest rotation and counted") {
    CHECK(ReadBopScene(scene_dir).rotations_projected == 0);
    nlohmann::json gt = nlohmann::json::parse(gt_text);
    const double written = gt["0"][0]["cam_R_m2c"][0].get<double>() + 0.01;
    gt["0"][0]["cam_R_m2c"][0] = written;
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    const BopScene scene = ReadBopScene(scene_dir);
    CHECK(scene.rotations_projected == 1);
    const Eigen::Matrix3d& rotation = scene.gt.at(0)[0].cam_from_obj.rotation;
    CHECK(IsRotation(rotation, 1e-12));
    CHECK(rotation(0, 0) == Approx(written).margin(0.01));
  }
  SECTION("a depth PNG of the wrong size") {
    cv::imwrite((scene_dir / "depth" / "000000.png").string(), cv::Mat(10, 10, CV_16U, cv::Scalar(1000)));
    const BopScene scene = ReadBopScene(scene_dir);
    const std::string message = ErrorOf([&] { ReadDepth(scene_dir, 0, 0.1, &scene.cameras.at(0).intrinsics); });
    CHECK_THAT(message, Catch::Contains("000000.png") && Catch::Contains("64x48") && Catch::Contains("10x10"));
  }
  SECTION("a missing image") {
    fs::remove(scene_dir / "rgb" / "000000.png");
    const std::string message = ErrorOf([&] { ReadRgb(scene_dir, 0); });
    CHECK_THAT(message, Catch::Contains("rgb/000000.png") && Catch::Contains("missing"));
  }
  SECTION("an image that is not an image") {
    Overwrite(scene_dir / "rgb" / "000000.png", "not a png");
    const std::string message = ErrorOf([&] { ReadRgb(scene_dir, 0); });
    CHECK_THAT(message, Catch::Contains("rgb/000000.png") && Catch::Contains("readable"));
  }
  SECTION("an image id that is not a number") {
    nlohmann::json gt = nlohmann::json::parse(gt_text);
    gt["zero"] = gt["0"];
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt.json") && Catch::Contains("zero"));
  }
  // Issue 16: std::stoi took " 0" and "+0" as image 0 (and "0 " failed only for its tail).
  SECTION("an image id with a sign or a space") {
    for (const std::string key : {" 0", "+0", "0 ", "-0", ""}) {
      nlohmann::json gt = nlohmann::json::parse(gt_text);
      gt[key] = gt["0"];
      gt.erase("0");
      Overwrite(scene_dir / "scene_gt.json", gt.dump());
      const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
      CHECK_THAT(message, Catch::Contains("scene_gt.json: " + (key.empty() ? "" : key + ": ") +
                                          "expected a non-negative integer image id as key"));
    }
  }
  SECTION("scene_gt_info.json with the wrong number of entries") {
    nlohmann::json info = nlohmann::json::parse(std::ifstream(scene_dir / "scene_gt_info.json"));
    info["0"].erase(0);
    Overwrite(scene_dir / "scene_gt_info.json", info.dump());
    const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
    CHECK_THAT(message, Catch::Contains("scene_gt_info.json") && Catch::Contains("one per scene_gt.json entry"));
  }
  // Issue 16 (docs/fuzzing.md): a box value out of the int range was cast to int, which is
  // undefined behaviour (UBSan: float-cast-overflow); a fraction was silently truncated.
  SECTION("scene_gt_info.json with a box value that is no integer pixel count") {
    nlohmann::json info = nlohmann::json::parse(std::ifstream(scene_dir / "scene_gt_info.json"));
    for (const double value : {1e300, -3e9, 2.5}) {
      info["0"][1]["bbox_visib"][2] = value;
      Overwrite(scene_dir / "scene_gt_info.json", info.dump());
      const std::string message = ErrorOf([&] { ReadBopScene(scene_dir); });
      CHECK_THAT(message, Catch::Contains("scene_gt_info.json") && Catch::Contains("0[1].bbox_visib") &&
                              Catch::Contains("integers"));
    }
    info["0"][1]["bbox_visib"][2] = 10.0;  // an integer written as a float is one
    Overwrite(scene_dir / "scene_gt_info.json", info.dump());
    CHECK(ReadBopScene(scene_dir).gt_info.at(0)[1].bbox_visib[2] == 10);
  }
}

TEST_CASE("A BOP scene without width and height takes the size from the dataset or the images", "[bop_scene]") {
  TemporaryDirectory temporary;
  const fs::path scene_dir = WriteValidScene(temporary.path() / "test");
  nlohmann::json cameras = nlohmann::json::parse(std::ifstream(scene_dir / "scene_camera.json"));
  cameras["0"].erase("width");
  cameras["0"].erase("height");
  Overwrite(scene_dir / "scene_camera.json", cameras.dump());
  CHECK(ReadBopScene(scene_dir).cameras.at(0).intrinsics.width == kWidth);  // from rgb/000000.png
  Overwrite(temporary.path() / "camera.json", R"({"cx": 1, "cy": 1, "fx": 1, "fy": 1, "width": 640, "height": 480})");
  CHECK(ReadBopScene(scene_dir).cameras.at(0).intrinsics.width == 640);    // from the dataset's camera.json
}

}  // namespace
}  // namespace rrbench
