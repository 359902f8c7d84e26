#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/frame.h"
#include "dataset/intrinsics.h"
#include "dataset/mesh.h"
#include "dataset/rigid3.h"

namespace rrbench {

/// Parameters of the global descriptor and the offline bank.
struct TemplateBankOptions {
  int crop_size = 32;          ///< side of the square, scale-normalised crop the descriptor sees
  int offline_n_divides = 2;   ///< geodesic sphere of the offline templates' viewing directions
  int offline_inplane_steps = 12;  ///< in-plane rotations per direction (30 degrees apart)
  int online_capacity = 64;    ///< online anchors kept; the oldest is replaced when full
  /// An online anchor closer than this (radians, rotation angle) to an existing one replaces it.
  double online_min_rotation_gap = 10.0 * 3.14159265358979323846 / 180.0;

  void Check(const std::string& source = "template_bank") const;
  nlohmann::json ToJson() const;
  static TemplateBankOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A global descriptor of a masked observation (stands in for DINOv2's CLS token): computed on
/// a square crop around the mask, scale-normalised to crop_size, from geometry first (the
/// silhouette and the depth relief inside it) so that rendered templates and real frames are
/// comparable; L2-normalised, compared by cosine similarity (a dot product).
using Descriptor = Eigen::VectorXf;

/// `mask` (CV_8U, frame size) selects the observation; `depth` is CV_32F metres (may be empty:
/// the depth part is then zero). An empty mask gives an empty descriptor.
Descriptor ComputeDescriptor(const cv::Mat& mask, const cv::Mat& depth,
                             const TemplateBankOptions& options);

/// A retrieved pose hypothesis.
struct TemplateMatch {
  int index = -1;           ///< in its bank
  double similarity = 0.0;  ///< cosine similarity with the query
  /// The template's rotation, camera from object, for a camera looking straight at the object
  /// (offline), or the anchor's observed rotation (online). Recovery places it at the
  /// observed mask (translation from the mask centre and depth, viewpoint-compensated).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// A bank of (descriptor, rotation) pairs (the paper's B_off and B_on, Eq. 8), searched by
/// cosine similarity.
class TemplateBank {
 public:
  explicit TemplateBank(const TemplateBankOptions& options = {}) : options_(options) {}

  /// The offline bank: `mesh` rendered alone (depth and silhouette) at every viewing direction
  /// of the geodesic sphere and in-plane rotation, centred on the optical axis at a distance
  /// where it fills the crop, with camera `intrinsics` (for its focal length).
  static TemplateBank BuildOffline(const Mesh& mesh, const Intrinsics& intrinsics,
                                   const TemplateBankOptions& options);

  /// Adds an online anchor: the descriptor of a verified observation and its pose's rotation
  /// *with viewpoint compensation undone* (the rotation as if the object sat on the optical
  /// axis). An anchor within online_min_rotation_gap of an existing one replaces it; beyond
  /// capacity the oldest is dropped.
  void AddAnchor(const Descriptor& descriptor, const Eigen::Matrix3d& centred_rotation);

  /// The `k` most similar entries, most similar first (ties by index).
  std::vector<TemplateMatch> TopK(const Descriptor& query, int k) const;

  size_t size() const { return rotations_.size(); }
  const TemplateBankOptions& options() const { return options_; }

 private:
  TemplateBankOptions options_;
  std::vector<Descriptor> descriptors_;
  std::vector<Eigen::Matrix3d> rotations_;
  std::vector<long> ages_;
  long clock_ = 0;
};

/// The rotation that turns the optical axis (0, 0, 1) onto the viewing ray through `pixel`:
/// an object seen at `pixel` with camera rotation R looks like an object on the axis with
/// rotation ViewpointCompensation(...)^T * R. Recovery uses it both ways (paper: "viewpoint
/// compensation is applied to the offline hypotheses").
Eigen::Matrix3d ViewpointCompensation(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel);

}  // namespace rrbench
