#include "dataset/bop/bop_scene.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/file_rotation.h"
#include "dataset/core/decimal_id.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

int ParseImageId(const std::string& key, const std::string& file) {
  const std::optional<int> id = ParseDecimalId(key);  // digits only: std::stoi took " 1" and "+1"
  if (!id) throw InputError(file, key, "expected a non-negative integer image id as key");
  return *id;
}

Eigen::Matrix3d ReadRotation(const JsonReader& reader, int& projected) {
  const std::vector<double> values = reader.Numbers(9);
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 9; ++i) rotation(i / 3, i % 3) = values[i];
  const FileRotation checked = CheckFileRotation(rotation, reader.file(), reader.path());
  if (checked.projected) ++projected;
  return checked.rotation;
}

// A box [x, y, width, height] in pixels: four integers (an integer written as a float, 20.0, is
// one) in the int range.
std::array<int, 4> ReadBox(const JsonReader& reader) {
  const std::vector<double> values = reader.Numbers(4);
  std::array<int, 4> box{};
  for (int k = 0; k < 4; ++k) {
    if (values[k] != std::floor(values[k]) || values[k] < std::numeric_limits<int>::min() ||
        values[k] > std::numeric_limits<int>::max()) {
      reader.Fail("expected an array of 4 integers (pixels)");
    }
    box[k] = static_cast<int>(values[k]);
  }
  return box;
}

Eigen::Vector3d ReadMillimetres(const JsonReader& reader) {
  const std::vector<double> values = reader.Numbers(3);
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

Eigen::Vector3d ReadTranslationMm(const JsonReader& reader) { return ReadMillimetres(reader) / 1000.0; }

nlohmann::json RotationJson(const Eigen::Matrix3d& rotation) {
  nlohmann::json values = nlohmann::json::array();
  for (int i = 0; i < 9; ++i) values.push_back(rotation(i / 3, i % 3));
  return values;
}

nlohmann::json TranslationJsonMm(const Eigen::Vector3d& translation) {
  return nlohmann::json::array({translation.x() * 1000.0, translation.y() * 1000.0, translation.z() * 1000.0});
}

// bop_toolkit's layout: one image id per line, in numeric order, each entry compact.
void WritePerImageJson(const std::map<int, nlohmann::json>& entries, const fs::path& path) {
  std::string text = "{";
  bool first = true;
  for (const auto& [image_id, entry] : entries) {
    text += first ? "\n  " : ",\n  ";
    text += "\"" + std::to_string(image_id) + "\": " + entry.dump();
    first = false;
  }
  text += first ? "}\n" : "\n}\n";
  WriteFileAtomically(path, text);
}

// Image size of a scene without width/height in scene_camera.json: BOP keeps it in the
// dataset's camera*.json; failing that, the first colour or depth image tells.
bool FindImageSize(const fs::path& scene_dir, int first_image_id, int& width, int& height) {
  const fs::path dataset_dir = scene_dir.parent_path().parent_path();
  std::error_code error;
  if (!dataset_dir.empty() && fs::is_directory(dataset_dir, error)) {
    for (const auto& entry : fs::directory_iterator(dataset_dir, error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("camera", 0) != 0 || entry.path().extension() != ".json") continue;
      const nlohmann::json camera = ReadJsonFile(entry.path());
      if (camera.contains("width") && camera.contains("height")) {
        const JsonReader reader(camera, entry.path().string());
        width = reader["width"].Int();
        height = reader["height"].Int();
        return true;
      }
    }
  }
  for (const char* kind : {"rgb", "gray", "depth"}) {
    for (const char* extension : {".png", ".jpg", ".tif"}) {
      const fs::path path = BopImagePath(scene_dir, kind, first_image_id, -1, extension);
      if (!fs::exists(path, error)) continue;
      const cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
      if (image.empty()) throw InputError(path.string(), "", "expected a readable image");
      width = image.cols;
      height = image.rows;
      return true;
    }
  }
  return false;
}

void CheckSize(const cv::Mat& image, const fs::path& path, const Intrinsics* expected) {
  if (expected == nullptr || expected->width <= 0) return;
  if (image.cols != expected->width || image.rows != expected->height) {
    throw InputError(path.string(), "",
                     "expected an image of " + std::to_string(expected->width) + "x" +
                         std::to_string(expected->height) + " pixels (got " +
                         std::to_string(image.cols) + "x" + std::to_string(image.rows) + ")");
  }
}

fs::path FirstExisting(const fs::path& scene_dir, const std::string& kind, int image_id, int gt_index,
                       std::initializer_list<const char*> extensions) {
  std::error_code error;
  for (const char* extension : extensions) {
    const fs::path path = BopImagePath(scene_dir, kind, image_id, gt_index, extension);
    if (fs::exists(path, error)) return path;
  }
  throw InputError(BopImagePath(scene_dir, kind, image_id, gt_index, *extensions.begin()).string(), "",
                   "expected this image (missing)");
}

cv::Mat ReadExrDepth(const fs::path& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const int width = window.max.x - window.min.x + 1;
    const int height = window.max.y - window.min.y + 1;
    if (file.header().channels().findChannel("Z") == nullptr) {
      throw InputError(path.string(), "Z", "expected a float channel named Z");
    }
    cv::Mat values(height, width, CV_32F);
    Imf::FrameBuffer buffer;
    char* origin = reinterpret_cast<char*>(values.ptr<float>()) -
                   (window.min.x + window.min.y * width) * sizeof(float);
    buffer.insert("Z", Imf::Slice(Imf::FLOAT, origin, sizeof(float), sizeof(float) * width));
    file.setFrameBuffer(buffer);
    file.readPixels(window.min.y, window.max.y);
    return values;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& exception) {
    throw InputError(path.string(), "", std::string("expected a readable OpenEXR depth image (") + exception.what() + ")");
  }
}

}  // namespace

std::string BopIdName(int id) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", id);
  return name;
}

fs::path BopImagePath(const fs::path& scene_dir, const std::string& kind, int image_id, int gt_index,
                      const std::string& extension) {
  char name[32];
  if (gt_index >= 0) {
    std::snprintf(name, sizeof(name), "%06d_%06d", image_id, gt_index);
  } else {
    std::snprintf(name, sizeof(name), "%06d", image_id);
  }
  return scene_dir / kind / (std::string(name) + extension);
}

std::map<int, std::vector<GtInfo>> ReadGtInfoJson(const fs::path& info_path,
                                                  const std::map<int, std::vector<GtPose>>& gt) {
  std::map<int, std::vector<GtInfo>> gt_info;
  const nlohmann::json infos = ReadJsonFile(info_path);
  const JsonReader info_root(infos, info_path.string());
  info_root.ExpectObject();
  for (const auto& item : infos.items()) {
    const int image_id = ParseImageId(item.key(), info_path.string());
    const JsonReader list = info_root[item.key()];
    const auto gt_it = gt.find(image_id);
    const size_t expected = gt_it == gt.end() ? 0 : gt_it->second.size();
    if (list.Size() != expected) {
      list.Fail("expected " + std::to_string(expected) + " entries, one per scene_gt.json entry");
    }
    std::vector<GtInfo>& entries = gt_info[image_id];
    for (size_t i = 0; i < list.Size(); ++i) {
      const JsonReader entry = list[i];
      GtInfo info;
      info.bbox_obj = ReadBox(entry["bbox_obj"]);
      info.bbox_visib = ReadBox(entry["bbox_visib"]);
      info.px_count_all = entry["px_count_all"].Int();
      info.px_count_valid = entry["px_count_valid"].Int();
      info.px_count_visib = entry["px_count_visib"].Int();
      info.visib_fract = entry["visib_fract"].Number();
      info.extra = UnknownMembers(entry.value(), {"bbox_obj", "bbox_visib", "px_count_all", "px_count_valid",
                                                  "px_count_visib", "visib_fract"});
      entries.push_back(info);
    }
  }
  return gt_info;
}

void WriteGtInfoJson(const std::map<int, std::vector<GtInfo>>& gt_info, const fs::path& info_path) {
  std::map<int, nlohmann::json> infos;
  for (const auto& [image_id, entries] : gt_info) {
    nlohmann::json list = nlohmann::json::array();
    for (const GtInfo& info : entries) {
      nlohmann::json entry = info.extra;
      entry["bbox_obj"] = info.bbox_obj;
      entry["bbox_visib"] = info.bbox_visib;
      entry["px_count_all"] = info.px_count_all;
      entry["px_count_valid"] = info.px_count_valid;
      entry["px_count_visib"] = info.px_count_visib;
      entry["visib_fract"] = info.visib_fract;
      list.push_back(entry);
    }
    infos[image_id] = list;
  }
  WritePerImageJson(infos, info_path);
}

BopScene ReadBopScene(const fs::path& scene_dir) {
  BopScene scene;
  const fs::path camera_path = scene_dir / "scene_camera.json";
  const nlohmann::json cameras = ReadJsonFile(camera_path);
  const JsonReader camera_root(cameras, camera_path.string());
  camera_root.ExpectObject();
  bool size_missing = false;
  for (const auto& item : cameras.items()) {
    const int image_id = ParseImageId(item.key(), camera_path.string());
    const JsonReader entry = camera_root[item.key()];
    CameraInfo camera;
    const std::vector<double> k = entry["cam_K"].Numbers(9);
    Eigen::Matrix3d K;
    for (int i = 0; i < 9; ++i) K(i / 3, i % 3) = k[i];
    int width = 0, height = 0;
    if (entry.Has("width") || entry.Has("height")) {
      width = entry["width"].Int();
      height = entry["height"].Int();
    } else {
      size_missing = true;
    }
    camera.intrinsics = Intrinsics::FromK(K, std::max(width, 1), std::max(height, 1),
                                          camera_path.string(), entry["cam_K"].path());
    camera.intrinsics.width = width;
    camera.intrinsics.height = height;
    camera.depth_scale = entry.Has("depth_scale") ? entry["depth_scale"].Number() : 1.0;
    if (!(camera.depth_scale > 0.0)) entry["depth_scale"].Fail("expected a positive number");
    if (entry.Has("cam_R_w2c") || entry.Has("cam_t_w2c")) {
      camera.cam_from_world =
          Rigid3d(ReadRotation(entry["cam_R_w2c"], scene.rotations_projected), ReadTranslationMm(entry["cam_t_w2c"]));
    }
    camera.extra = UnknownMembers(item.value(), {"cam_K", "depth_scale", "cam_R_w2c", "cam_t_w2c", "width", "height"});
    scene.cameras[image_id] = camera;
  }
  if (size_missing && !scene.cameras.empty()) {
    int width = 0, height = 0;
    if (!FindImageSize(scene_dir, scene.cameras.begin()->first, width, height)) {
      throw InputError(camera_path.string(), "width/height",
                       "expected width and height, a camera.json of the dataset, or images to take the size from");
    }
    for (auto& [image_id, camera] : scene.cameras) {
      if (camera.intrinsics.width == 0) {
        camera.intrinsics.width = width;
        camera.intrinsics.height = height;
      }
    }
  }
  for (auto& [image_id, camera] : scene.cameras) camera.intrinsics.Check(camera_path.string(), std::to_string(image_id));

  const fs::path gt_path = scene_dir / "scene_gt.json";
  const nlohmann::json gts = ReadJsonFile(gt_path);
  const JsonReader gt_root(gts, gt_path.string());
  gt_root.ExpectObject();
  for (const auto& item : gts.items()) {
    const int image_id = ParseImageId(item.key(), gt_path.string());
    if (scene.cameras.count(image_id) == 0) {
      throw InputError(gt_path.string(), item.key(), "expected an image id that scene_camera.json also lists");
    }
    const JsonReader list = gt_root[item.key()];
    std::vector<GtPose>& poses = scene.gt[image_id];
    for (size_t i = 0; i < list.Size(); ++i) {
      const JsonReader entry = list[i];
      GtPose pose;
      pose.obj_id = entry["obj_id"].Int();
      pose.file_translation_mm = ReadMillimetres(entry["cam_t_m2c"]);
      pose.cam_from_obj =
          Rigid3d(ReadRotation(entry["cam_R_m2c"], scene.rotations_projected), *pose.file_translation_mm / 1000.0);
      pose.extra = UnknownMembers(entry.value(), {"obj_id", "cam_R_m2c", "cam_t_m2c"});
      poses.push_back(pose);
    }
  }

  const fs::path info_path = scene_dir / "scene_gt_info.json";
  std::error_code error;
  if (fs::exists(info_path, error)) scene.gt_info = ReadGtInfoJson(info_path, scene.gt);
  return scene;
}

void WriteBopSceneJson(const BopScene& scene, const fs::path& scene_dir) {
  std::map<int, nlohmann::json> cameras;
  for (const auto& [image_id, camera] : scene.cameras) {
    nlohmann::json entry = camera.extra;
    nlohmann::json k = nlohmann::json::array();
    const Eigen::Matrix3d K = camera.intrinsics.K();
    for (int i = 0; i < 9; ++i) k.push_back(K(i / 3, i % 3));
    entry["cam_K"] = k;
    entry["depth_scale"] = camera.depth_scale;
    entry["width"] = camera.intrinsics.width;
    entry["height"] = camera.intrinsics.height;
    if (camera.cam_from_world) {
      entry["cam_R_w2c"] = RotationJson(camera.cam_from_world->rotation);
      entry["cam_t_w2c"] = TranslationJsonMm(camera.cam_from_world->translation);
    }
    cameras[image_id] = entry;
  }
  std::map<int, nlohmann::json> gts;
  for (const auto& [image_id, poses] : scene.gt) {
    nlohmann::json list = nlohmann::json::array();
    for (const GtPose& pose : poses) {
      nlohmann::json entry = pose.extra;
      entry["obj_id"] = pose.obj_id;
      entry["cam_R_m2c"] = RotationJson(pose.cam_from_obj.rotation);
      entry["cam_t_m2c"] = TranslationJsonMm(pose.cam_from_obj.translation);
      list.push_back(entry);
    }
    gts[image_id] = list;
  }
  WritePerImageJson(cameras, scene_dir / "scene_camera.json");
  WritePerImageJson(gts, scene_dir / "scene_gt.json");
  if (!scene.gt_info.empty()) WriteGtInfoJson(scene.gt_info, scene_dir / "scene_gt_info.json");
}

cv::Mat ReadRgb(const fs::path& scene_dir, int image_id, const Intrinsics* expected) {
  // BOP's grey-scale datasets (ITODD) keep their images in gray/; they are read as BGR with
  // three equal channels.
  std::error_code error;
  const bool gray = !fs::exists(BopImagePath(scene_dir, "rgb", image_id, -1, ".png"), error) &&
                    !fs::exists(BopImagePath(scene_dir, "rgb", image_id, -1, ".jpg"), error) &&
                    (fs::exists(BopImagePath(scene_dir, "gray", image_id, -1, ".png"), error) ||
                     fs::exists(BopImagePath(scene_dir, "gray", image_id, -1, ".tif"), error));
  const fs::path path = gray ? FirstExisting(scene_dir, "gray", image_id, -1, {".png", ".tif"})
                             : FirstExisting(scene_dir, "rgb", image_id, -1, {".png", ".jpg"});
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(path.string(), "", "expected a readable colour image");
  CheckSize(image, path, expected);
  return image;
}

cv::Mat ReadDepth(const fs::path& scene_dir, int image_id, double depth_scale, const Intrinsics* expected) {
  const fs::path path = FirstExisting(scene_dir, "depth", image_id, -1, {".png", ".exr", ".tif"});
  cv::Mat depth;
  if (path.extension() == ".exr") {
    depth = ReadExrDepth(path);
  } else {
    const cv::Mat raw = cv::imread(path.string(), cv::IMREAD_ANYDEPTH);
    if (raw.empty()) throw InputError(path.string(), "", "expected a readable 16-bit depth image");
    if (raw.type() != CV_16U) throw InputError(path.string(), "", "expected a single-channel 16-bit depth image");
    raw.convertTo(depth, CV_32F);
  }
  CheckSize(depth, path, expected);
  depth *= depth_scale / 1000.0;
  return depth;
}

Frame ReadFrame(const std::filesystem::path& scene_dir, const BopScene& scene, int image_id) {
  const CameraInfo& camera = scene.cameras.at(image_id);
  Frame frame;
  frame.image_id = image_id;
  frame.intrinsics = camera.intrinsics;
  frame.rgb = ReadRgb(scene_dir, image_id, &camera.intrinsics);
  frame.depth = ReadDepth(scene_dir, image_id, camera.depth_scale, &camera.intrinsics);
  return frame;
}

cv::Mat ReadMask(const fs::path& scene_dir, int image_id, int gt_index, bool visible, const Intrinsics* expected) {
  const fs::path path = FirstExisting(scene_dir, visible ? "mask_visib" : "mask", image_id, gt_index, {".png"});
  const cv::Mat mask = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (mask.empty()) throw InputError(path.string(), "", "expected a readable 8-bit mask image");
  CheckSize(mask, path, expected);
  return mask;
}

void WriteRgb(const fs::path& scene_dir, int image_id, const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) throw InputError(BopImagePath(scene_dir, "rgb", image_id).string(), "", "expected an 8-bit BGR image to write");
  WriteImageAtomically(BopImagePath(scene_dir, "rgb", image_id), rgb);
}

cv::Mat DepthToUint16(const cv::Mat& depth, double depth_scale) {
  cv::Mat values(depth.size(), CV_16U);
  const double factor = 1000.0 / depth_scale;
  for (int row = 0; row < depth.rows; ++row) {
    const float* in = depth.ptr<float>(row);
    uint16_t* out = values.ptr<uint16_t>(row);
    for (int col = 0; col < depth.cols; ++col) {
      const double value = std::round(static_cast<double>(in[col]) * factor);
      if (!(value >= 0.0 && value <= 65535.0)) {
        throw InputError("", "depth", "expected depth within the uint16 range at depth_scale " +
                                          std::to_string(depth_scale) + " (got " + std::to_string(in[col]) + " m)");
      }
      out[col] = static_cast<uint16_t>(value);
    }
  }
  return values;
}

void WriteDepth(const fs::path& scene_dir, int image_id, const cv::Mat& depth, double depth_scale, DepthFormat format) {
  if (depth.type() != CV_32F) throw InputError(BopImagePath(scene_dir, "depth", image_id).string(), "", "expected a float depth image to write");
  if (format == DepthFormat::kPng16) {
    WriteImageAtomically(BopImagePath(scene_dir, "depth", image_id), DepthToUint16(depth, depth_scale));
    return;
  }
  const fs::path path = BopImagePath(scene_dir, "depth", image_id, -1, ".exr");
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  cv::Mat values;
  depth.convertTo(values, CV_32F, 1000.0 / depth_scale);
  values = values.isContinuous() ? values : values.clone();
  const fs::path temporary = TemporarySiblingPath(path);
  try {
    Imf::Header header(values.cols, values.rows);
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::OutputFile file(temporary.c_str(), header);
    Imf::FrameBuffer buffer;
    buffer.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.ptr<float>()), sizeof(float),
                                  sizeof(float) * values.cols));
    file.setFrameBuffer(buffer);
    file.writePixels(values.rows);
  } catch (const std::exception& exception) {
    fs::remove(temporary, error);
    throw InputError(path.string(), "", std::string("cannot write the OpenEXR depth image (") + exception.what() + ")");
  }
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);
    throw InputError(path.string(), "", "cannot move the finished file into place");
  }
}

void WriteMask(const fs::path& scene_dir, int image_id, int gt_index, bool visible, const cv::Mat& mask) {
  const fs::path path = BopImagePath(scene_dir, visible ? "mask_visib" : "mask", image_id, gt_index);
  if (mask.type() != CV_8U) throw InputError(path.string(), "", "expected an 8-bit single-channel mask to write");
  cv::Mat binary;
  cv::compare(mask, 0, binary, cv::CMP_NE);
  WriteImageAtomically(path, binary);
}

}  // namespace rrbench
