#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/core/frame.h"
#include "dataset/core/gt_info.h"
#include "dataset/core/intrinsics.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// One image's entry of scene_camera.json, in metres (BOP stores millimetres).
struct CameraInfo {
  Intrinsics intrinsics;            ///< width and height from the entry, camera*.json or the images
  double depth_scale = 1.0;         ///< depth image value * depth_scale = millimetres
  std::optional<Rigid3d> cam_from_world;  ///< from cam_R_w2c, cam_t_w2c when present
  nlohmann::json extra = nlohmann::json::object();  ///< other keys, kept for writing back
};

/// One object instance's entry of scene_gt.json. Its gt index is its position in the image's list.
struct GtPose {
  int obj_id = 0;
  Rigid3d cam_from_obj;  ///< metres
  /// cam_t_m2c exactly as scene_gt.json writes it (millimetres), set by ReadBopScene: the
  /// evaluation measures distances in the files' millimetres, as bop_toolkit does, and the
  /// metres of `cam_from_obj` cannot give these numbers back bit for bit.
  std::optional<Eigen::Vector3d> file_translation_mm;
  nlohmann::json extra = nlohmann::json::object();
};

// GtInfo, one entry of scene_gt_info.json, is in dataset/core/gt_info.h (the renderer makes it).

/// The JSON files of a BOP scene folder (images are read on demand).
///
/// Image ids are the keys of the maps. scene_gt_info.json is optional: `gt_info` is empty when the
/// file is absent, and otherwise has, for each image, one entry per entry of `gt`.
struct BopScene {
  std::map<int, CameraInfo> cameras;
  std::map<int, std::vector<GtPose>> gt;
  std::map<int, std::vector<GtInfo>> gt_info;
  /// Near-rotations of scene_gt.json and scene_camera.json that ReadBopScene projected onto the
  /// nearest rotation (CheckFileRotation).
  int rotations_projected = 0;
};

/// How depth images are stored.
enum class DepthFormat {
  kPng16,  ///< depth/NNNNNN.png, uint16, value * depth_scale = mm (BOP)
  kExr32,  ///< depth/NNNNNN.exr, one float32 channel "Z", value * depth_scale = mm (rrbench option)
};

/// Tolerance on |R^T R - I| (max entry) and |det R - 1| for the symmetries of models_info.json.
constexpr double kRotationFileTolerance = 1e-4;

/// Reads scene_camera.json, scene_gt.json and (if present) scene_gt_info.json of `scene_dir`.
/// Throws InputError naming the file and the key path for a missing file, malformed JSON, a
/// missing or ill-typed field, or a matrix that is clearly not a rotation; near-rotations are
/// projected and counted in `rotations_projected` (dataset/core/file_rotation.h).
BopScene ReadBopScene(const std::filesystem::path& scene_dir);

/// Reads a scene_gt_info.json at `info_path` whose image lists must have one entry per entry of
/// the same image in `gt` (scene_gt.json). Throws InputError naming the file and key path.
std::map<int, std::vector<GtInfo>> ReadGtInfoJson(const std::filesystem::path& info_path,
                                                  const std::map<int, std::vector<GtPose>>& gt);

/// Writes a scene_gt_info.json atomically (one image id per line, as bop_toolkit writes it).
void WriteGtInfoJson(const std::map<int, std::vector<GtInfo>>& gt_info, const std::filesystem::path& info_path);

/// Writes the scene's JSON files atomically (gt_info only when it is not empty). Poses are
/// written in millimetres with round-trip precision.
void WriteBopSceneJson(const BopScene& scene, const std::filesystem::path& scene_dir);

/// An id in six digits ("000042"), as BOP names scene folders and image files.
std::string BopIdName(int id);

/// Path of an image of a scene: kind is "rgb", "depth", "mask" or "mask_visib"; `gt_index` only
/// for masks. `extension` includes the dot.
std::filesystem::path BopImagePath(const std::filesystem::path& scene_dir, const std::string& kind,
                                   int image_id, int gt_index = -1,
                                   const std::string& extension = ".png");

/// The colour image (8-bit BGR) of an image id, from rgb/NNNNNN.png or .jpg, or, when rgb/ has
/// neither, from gray/NNNNNN.png or .tif (BOP's grey-scale datasets; three equal channels). When `expected`
/// has a size, the image must have it. Throws InputError for a missing or unreadable image or a
/// wrong size.
cv::Mat ReadRgb(const std::filesystem::path& scene_dir, int image_id,
                const Intrinsics* expected = nullptr);

/// Depth in metres (CV_32F, 0 where there is no measurement) from depth/NNNNNN.png (uint16) or
/// .exr, scaled by `depth_scale`. Same checks as ReadRgb.
cv::Mat ReadDepth(const std::filesystem::path& scene_dir, int image_id, double depth_scale,
                  const Intrinsics* expected = nullptr);

/// The RGB-D frame of `image_id` as a tracker sees it: its camera from scene_camera.json (which
/// must hold the image), colour and depth read and checked against that camera's size.
Frame ReadFrame(const std::filesystem::path& scene_dir, const BopScene& scene, int image_id);

/// A mask (CV_8U, 0 or 255) from mask/ (amodal, `visible` false) or mask_visib/.
cv::Mat ReadMask(const std::filesystem::path& scene_dir, int image_id, int gt_index, bool visible,
                 const Intrinsics* expected = nullptr);

/// Writers, each atomic. `rgb` is 8-bit BGR; `depth` CV_32F metres (0 = none); masks CV_8U, any
/// non-zero value is written as 255. Depth beyond the uint16 range at this depth_scale throws.
void WriteRgb(const std::filesystem::path& scene_dir, int image_id, const cv::Mat& rgb);
void WriteDepth(const std::filesystem::path& scene_dir, int image_id, const cv::Mat& depth,
                double depth_scale, DepthFormat format = DepthFormat::kPng16);
void WriteMask(const std::filesystem::path& scene_dir, int image_id, int gt_index, bool visible,
               const cv::Mat& mask);

/// The depth image of `depth` (metres) as the uint16 values written to PNG at `depth_scale`
/// (rounded to nearest); throws InputError when a value does not fit.
cv::Mat DepthToUint16(const cv::Mat& depth, double depth_scale);

}  // namespace rrbench
