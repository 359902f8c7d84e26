#include "dataset/engine/generator.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/primitive_meshes.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {
namespace fs = std::filesystem;

/// Two moving objects over a floor seen by a slowly moving camera, with a noisy ToF sensor.
SceneDescription SmallScene(int frames = 5) {
  SceneDescription d;
  d.meshes = {MakeBox({0.1, 0.08, 0.06}), MakeUvSphere(0.05, 16, 8), MakePlane(4, 4)};
  d.mesh_names = {"box", "sphere", "floor"};
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  SceneObject box{0, 5, checker, {}}, sphere{1, 2, Material{}, {}}, floor{2, 0, Material{}, {}};
  for (int i = 0; i < frames; ++i) {
    box.world_from_obj.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.3 * i),
                                    Eigen::Vector3d(-0.1 + 0.04 * i, 0, 0.03));
    sphere.world_from_obj.emplace_back(Eigen::Matrix3d::Identity(),
                                       Eigen::Vector3d(0.1, 0.05 - 0.03 * i, 0.05));
    // Camera 0.7 m above the floor looking down (its z along world -z), drifting along x.
    d.world_from_cam.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI),
                                  Eigen::Vector3d(0.01 * i, 0, 0.7));
  }
  floor.world_from_obj = {Rigid3d()};
  d.objects = {box, sphere, floor};
  d.intrinsics.fx = d.intrinsics.fy = 90;
  d.intrinsics.cx = 47.5;
  d.intrinsics.cy = 35.5;
  d.intrinsics.width = 96;
  d.intrinsics.height = 72;
  d.lighting_in_world.lights = {DirectionalLight{{0.3, 0.2, -1.0}, {0.8, 0.8, 0.8}}};
  d.sensor.kind = SensorModel::Kind::kTof;
  d.sensor.rgb.read_noise_sigma = 0.01;
  d.sensor.rgb.shot_noise_gain = 0.0005;
  d.seed = 42;
  d.first_image_id = 1;
  return d;
}

std::map<std::string, std::string> FolderBytes(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), folder).string()] = ReadFileToString(entry.path());
    }
  }
  return files;
}

TEST_CASE("The same description and seed give the same bytes", "[generator]") {
  testing::TemporaryDirectory a, b, c;
  const SceneDescription description = SmallScene();
  const GeneratorReport report = GenerateScene(description, a.path());
  CHECK(report.complete);
  CHECK(report.frames_rendered == 5);
  GeneratorOptions one_thread;
  one_thread.render_threads = 1;
  one_thread.queue_capacity = 1;
  GenerateScene(description, b.path(), one_thread);
  const auto bytes_a = FolderBytes(a.path());
  CHECK(bytes_a.size() == 3 + 5 * (2 + 2 * 2) + 5);  // JSON, images, frame records
  CHECK(bytes_a == FolderBytes(b.path()));
  SceneDescription other = description;
  other.seed = 43;
  GenerateScene(other, c.path());
  const auto bytes_c = FolderBytes(c.path());
  CHECK(bytes_c.at("depth/000001.png") != bytes_a.at("depth/000001.png"));
  CHECK(bytes_c.at("scene_gt.json") == bytes_a.at("scene_gt.json"));
}

// FNV-1a over the names and bytes of every written file but the frame records (which carry the
// signature, and with it the record version): the rendered bytes only.
std::string RenderedDigest(const fs::path& folder) {
  uint64_t hash = 0xCBF29CE484222325ULL;
  auto add = [&hash](const std::string& text) {
    for (const char c : text) hash = (hash ^ static_cast<uint8_t>(c)) * 0x100000001B3ULL;
  };
  for (const auto& [name, bytes] : FolderBytes(folder)) {
    if (name.rfind(".rrbench_frames", 0) == 0) continue;
    add(name);
    add(bytes);
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

TEST_CASE("Golden digest: the tiny scene's bytes change only with the record version", "[generator][golden]") {
  // Resuming trusts frame records of the same signature, and the signature holds the record
  // version, not the renderer: rendered bytes that change without a version bump would let a
  // resumed run mix old and new frames. tests/data/generator_golden.json keeps the digest of
  // SmallScene(2) beside the version it was rendered at. RRBENCH_UPDATE_FIXTURES=1 records a new
  // digest, but only together with a new version.
  testing::TemporaryDirectory dir;
  GenerateScene(SmallScene(2), dir.path());
  const std::string digest = RenderedDigest(dir.path());
  const fs::path golden_path = RRBENCH_TEST_DATA_DIR "/generator_golden.json";
  nlohmann::json golden = nlohmann::json::parse(ReadFileToString(golden_path));
  const int recorded_version = golden.at("record_version").get<int>();
  // Embree picks its kernels by the CPU's vector width, and its last float bits may differ between
  // them, so a digest is kept per kind of CPU; one without a recorded digest is only reported.
  const std::string cpu = __builtin_cpu_supports("avx512f") ? "avx512" : __builtin_cpu_supports("avx2") ? "avx2" : "sse";
  const nlohmann::json& digests = golden.at("digests");
  if (std::getenv("RRBENCH_UPDATE_FIXTURES") != nullptr &&
      (recorded_version != GeneratorRecordVersion() || !digests.contains(cpu))) {
    if (recorded_version != GeneratorRecordVersion()) golden["digests"] = nlohmann::json::object();
    golden["record_version"] = GeneratorRecordVersion();
    golden["digests"][cpu] = digest;
    WriteFileAtomically(golden_path, golden.dump(2) + "\n");
    return;
  }
  INFO("rendered digest " << digest << " on " << cpu << " at record version " << GeneratorRecordVersion());
  if (recorded_version != GeneratorRecordVersion()) {
    INFO("kRecordVersion changed: run this test with RRBENCH_UPDATE_FIXTURES=1 to record its digest");
    CHECK(recorded_version == GeneratorRecordVersion());
  } else if (!digests.contains(cpu)) {
    WARN("no golden digest recorded for a " << cpu << " CPU: run this test with RRBENCH_UPDATE_FIXTURES=1 to add "
         << digest);
  } else {
    INFO("the rendered bytes changed: bump kRecordVersion (dataset/engine/generator.cpp), then run this "
         "test with RRBENCH_UPDATE_FIXTURES=1");
    CHECK(digest == digests.at(cpu).get<std::string>());
  }
}

TEST_CASE("An interrupted run, resumed, equals an uninterrupted one", "[generator]") {
  testing::TemporaryDirectory whole, pieces;
  const SceneDescription description = SmallScene();
  GenerateScene(description, whole.path());

  GeneratorOptions stop_early;
  stop_early.max_new_frames = 3;
  const GeneratorReport first = GenerateScene(description, pieces.path(), stop_early);
  CHECK_FALSE(first.complete);
  CHECK(first.frames_rendered == 3);
  CHECK_FALSE(fs::exists(pieces.path() / "scene_gt.json"));
  // As if killed while writing frame 3: its record and a mask are gone, a temporary is left.
  fs::remove(pieces.path() / ".rrbench_frames" / "000003.json");
  fs::remove(pieces.path() / "mask" / "000003_000001.png");
  WriteFileAtomically(pieces.path() / "rgb" / "000004.png", "partial");
  fs::rename(pieces.path() / "rgb" / "000004.png", pieces.path() / "rgb" / ".000004.png.tmp.1.1");

  const GeneratorReport second = GenerateScene(description, pieces.path());
  CHECK(second.complete);
  CHECK(second.frames_skipped == 2);
  CHECK(second.frames_rendered == 3);
  CHECK(FolderBytes(pieces.path()) == FolderBytes(whole.path()));

  const GeneratorReport third = GenerateScene(description, pieces.path());
  CHECK(third.frames_rendered == 0);
  CHECK(third.frames_skipped == 5);
  CHECK(FolderBytes(pieces.path()) == FolderBytes(whole.path()));

  SceneDescription changed = description;
  changed.sensor.tof.axial_sigma_base = 0.003;  // another signature: every frame again
  CHECK(GenerateScene(changed, pieces.path()).frames_rendered == 5);
}

// Issue 16 (docs/fuzzing.md): frame records were parsed with nlohmann directly, without
// ReadJsonFile's nesting limit. A record nested deeper than any rrbench file is a damaged record
// now: its frame is rendered again, as for any record that does not read.
TEST_CASE("A frame record nested deeper than any rrbench file is rendered again", "[generator]") {
  testing::TemporaryDirectory whole, resumed;
  const SceneDescription description = SmallScene(2);
  GenerateScene(description, whole.path());
  GenerateScene(description, resumed.path());
  const fs::path record = resumed.path() / ".rrbench_frames" / "000002.json";
  nlohmann::json json = nlohmann::json::parse(ReadFileToString(record));
  json["x"] = nlohmann::json::parse(std::string(300, '[') + std::string(300, ']'));
  WriteFileAtomically(record, json.dump());
  const GeneratorReport report = GenerateScene(description, resumed.path());
  CHECK(report.frames_skipped == 1);
  CHECK(report.frames_rendered == 1);
  CHECK(FolderBytes(resumed.path()) == FolderBytes(whole.path()));
}

TEST_CASE("The written scene reads back with its ground truth", "[generator]") {
  testing::TemporaryDirectory folder;
  SceneDescription description = SmallScene(3);
  description.sensor.kind = SensorModel::Kind::kPerfect;
  GenerateScene(description, folder.path());
  const BopScene scene = ReadBopScene(folder.path());
  REQUIRE(scene.gt.size() == 3);
  REQUIRE(scene.gt_info.size() == 3);
  for (const auto& [image_id, poses] : scene.gt) {
    REQUIRE(poses.size() == 2);
    CHECK(poses[0].obj_id == 5);
    CHECK(poses[1].obj_id == 2);
    const int frame = image_id - description.first_image_id;
    const Rigid3d expected = description.world_from_cam[frame].Inverse() *
                             description.objects[0].world_from_obj[frame];
    CHECK((poses[0].cam_from_obj.translation - expected.translation).norm() < 1e-9);
    const CameraInfo& camera = scene.cameras.at(image_id);
    const cv::Mat depth = ReadDepth(folder.path(), image_id, camera.depth_scale);
    for (size_t gt = 0; gt < poses.size(); ++gt) {
      const GtInfo& info = scene.gt_info.at(image_id)[gt];
      const cv::Mat mask = ReadMask(folder.path(), image_id, static_cast<int>(gt), false);
      const cv::Mat visib = ReadMask(folder.path(), image_id, static_cast<int>(gt), true);
      CHECK(cv::countNonZero(visib) == info.px_count_visib);
      CHECK(cv::countNonZero(visib & ~mask) == 0);
      CHECK(info.px_count_visib > 0);
      CHECK(info.visib_fract == Approx(static_cast<double>(info.px_count_visib) / info.px_count_all));
      // Perfect depth: every amodal pixel has a measurement (the floor behind at worst).
      CHECK(info.px_count_valid == cv::countNonZero(mask));
      CHECK(cv::countNonZero(depth) == depth.rows * depth.cols);
    }
  }
}

TEST_CASE("Motion blur and rolling shutter change only the colour image", "[generator]") {
  testing::TemporaryDirectory sharp, blurred;
  SceneDescription description = SmallScene(3);
  description.sensor = SensorModel();
  GenerateScene(description, sharp.path());
  description.sensor.rgb.exposure_s = 0.02;
  description.sensor.rgb.motion_blur_samples = 4;
  description.sensor.rgb.rolling_shutter_row_s = 1e-4;
  description.sensor.rgb.rolling_shutter_bands = 8;
  GenerateScene(description, blurred.path());
  const auto a = FolderBytes(sharp.path()), b = FolderBytes(blurred.path());
  CHECK(a.at("depth/000002.png") == b.at("depth/000002.png"));
  CHECK(a.at("scene_gt_info.json") == b.at("scene_gt_info.json"));
  CHECK(a.at("rgb/000002.png") != b.at("rgb/000002.png"));
}

TEST_CASE("A bad scene description is an InputError before anything is written", "[generator]") {
  testing::TemporaryDirectory folder;
  SceneDescription zero_focal = SmallScene(2);
  zero_focal.intrinsics.fx = 0;
  CHECK_THROWS_AS(GenerateScene(zero_focal, folder.path() / "a"), InputError);
  SceneDescription no_triangles = SmallScene(2);
  no_triangles.meshes[0].triangles.clear();
  CHECK_THROWS_AS(GenerateScene(no_triangles, folder.path() / "b"), InputError);
  SceneDescription nan_vertex = SmallScene(2);
  nan_vertex.meshes[1].vertices[0].x() = std::nan("");
  CHECK_THROWS_AS(GenerateScene(nan_vertex, folder.path() / "c"), InputError);
  SceneDescription wrong_poses = SmallScene(2);
  wrong_poses.objects[0].world_from_obj.pop_back();
  wrong_poses.objects[0].world_from_obj.push_back(Rigid3d());
  wrong_poses.objects[0].world_from_obj.push_back(Rigid3d());
  CHECK_THROWS_AS(GenerateScene(wrong_poses, folder.path() / "d"), InputError);
  CHECK(fs::is_empty(folder.path()));
}

TEST_CASE("InterpolatePose is exact at frames and halfway between them", "[generator]") {
  const std::vector<Rigid3d> poses = {
      Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 0}),
      Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.4), {1, 2, 3})};
  const Rigid3d half = InterpolatePose(poses, 10.0, 0.05);
  CHECK((half.translation - Eigen::Vector3d(0.5, 1, 1.5)).norm() < 1e-12);
  CHECK(RotationAngle(half.rotation, AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.2)) < 1e-9);
  CHECK((InterpolatePose(poses, 10.0, 0.1).translation - poses[1].translation).norm() == 0.0);
  CHECK((InterpolatePose(poses, 10.0, 5.0).translation - poses[1].translation).norm() == 0.0);
}

}  // namespace
}  // namespace rrbench
