#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/core/frame.h"
#include "dataset/core/intrinsics.h"
#include "dataset/core/mesh.h"
#include "dataset/core/rigid3.h"
#include "tracker/core/viewpoint_compensation.h"

namespace rrbench {

/// Parameters of the global descriptor and the offline bank. A query and the bank it is
/// compared with must use the same descriptor parameters (crop_size to normal_weight).
struct TemplateBankOptions {
  /// Side of the square, scale-normalised crop the descriptor sees; a multiple of 8 (the
  /// silhouette and relief pools are 8 x 8 cells, the orientation histograms 4 x 4 cells).
  int crop_size = 32;
  /// Context added on each side of the mask's bounding square, as a fraction of its side.
  double crop_padding = 0.1;
  /// Descriptor block weights (each block is L2-normalised first); at least one is > 0.
  double silhouette_weight = 1.0;  ///< mask coverage, 8 x 8 cells
  double contour_weight = 1.0;     ///< silhouette gradient orientations, 8 bins, 4 x 4 cells
  double relief_weight = 0.7;      ///< depth relief about the median, 8 x 8 cells
  double normal_weight = 1.0;      ///< depth-normal orientations, 8 bins + frontal, 4 x 4 cells

  int offline_n_divides = 2;   ///< geodesic sphere of the offline templates' viewing directions
  int offline_inplane_steps = 12;  ///< in-plane rotations per direction (30 degrees apart)
  /// Side in pixels of the square depth image each offline template is rendered at; the
  /// object's bounding sphere fills 60% of it.
  int template_size = 96;

  int online_capacity = 64;    ///< online anchors kept; the oldest is replaced when full
  /// An online anchor closer than this (radians, rotation angle) to an existing one replaces it.
  double online_min_rotation_gap = 10.0 * 3.14159265358979323846 / 180.0;

  /// Throws InputError naming `source` and the key for a value out of range.
  void Check(const std::string& source = "template_bank") const;
  /// Every parameter, under the keys FromJson reads.
  nlohmann::json ToJson() const;
  /// Defaults overridden by the members of `json`; throws InputError naming `source` for a
  /// non-object, an unknown key, a value of the wrong type or one that fails Check.
  static TemplateBankOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A global descriptor of a masked observation (stands in for DINOv2's CLS token): computed on
/// a square crop around the mask, scale-normalised to crop_size, from geometry only (the
/// silhouette and the depth relief inside it) so that rendered templates and real frames are
/// comparable; L2-normalised, compared by cosine similarity (a dot product).
using Descriptor = Eigen::VectorXf;

/// Number of values of a non-empty descriptor: 400 (64 silhouette + 128 contour + 64 relief
/// + 144 normal values; the cell grids are fixed, crop_size sets the resolution they pool).
int DescriptorSize(const TemplateBankOptions& options);

/// The descriptor of the observation selected by `mask` (CV_8U, nonzero = object, the size
/// of `intrinsics`) in `depth` (CV_32F metres along the optical axis, 0 = no measurement,
/// same size; may be empty: the depth blocks are then zero).
///
/// The crop is the mask's bounding square about its box centre, padded by crop_padding on
/// each side, resampled to crop_size^2 (mask coverage and mean measured depth per crop pixel).
/// Blocks, each L2-normalised then scaled by its weight, the whole vector L2-normalised:
///  - silhouette: mean coverage in 8 x 8 cells;
///  - contour: coverage-gradient orientations (8 bins over 360 degrees, magnitude-weighted,
///    linear between bins) in 4 x 4 cells;
///  - depth normals: (n_x, n_y) direction in 8 bins weighted by its length, plus a frontal bin
///    weighted by |n_z|, in 4 x 4 cells (LINEMOD-like);
///  - relief: depth along the compensated axis (below) minus its median over the mask, in
///    units of the crop's metric side, averaged over the crop pixels of 8 x 8 cells (unused
///    ones count 0); a block of little relief is not blown up to unit length (a norm floor).
/// The depth blocks use crop pixels wholly inside the mask with at least half their samples
/// measured, no farther from the median than half the crop side, on the local surface (3 x 3
/// median), seen within 66 degrees of facing: sensors lose or corrupt the rest (edges, grazing
/// faces), renders do not. Points are expressed in the frame ViewpointCompensation turns onto
/// the ray through the crop centre, so an object off the optical axis describes like the same
/// view of it on the axis. The intrinsics give that ray and the crop's metric size.
///
/// An empty mask gives an empty descriptor. Deterministic; about 0.06 ms on one core.
/// Throws std::invalid_argument for images of the wrong type or size.
Descriptor ComputeDescriptor(const cv::Mat& mask, const cv::Mat& depth,
                             const Intrinsics& intrinsics, const TemplateBankOptions& options);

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
/// cosine similarity. A default-constructed bank is an empty online bank.
class TemplateBank {
 public:
  explicit TemplateBank(const TemplateBankOptions& options = {}) : options_(options) {}

  /// The offline bank: `mesh` rendered alone (depth and silhouette) at every viewing direction
  /// of the geodesic sphere and in-plane rotation. The mesh's bounding-box centre
  /// (center_in_obj()) sits on the optical axis of a template camera of its own:
  /// template_size square pixels, principal point at the image centre, at 8 bounding radii
  /// from the centre, with the focal length at which the bounding sphere fills 60% of the
  /// image; `intrinsics` (which must pass Intrinsics::Check) only gives its aspect fy / fx.
  /// Entry `d * offline_inplane_steps + s` is direction d of GeodesicSphere(offline_n_divides)
  /// turned by s * 360 / offline_inplane_steps degrees about the optical axis (the image
  /// turns clockwise on screen, as x goes to y); its rotation is cam_from_obj's. Each
  /// direction is rendered once and its in-plane copies are rotated images of it, which is
  /// exact for a pinhole camera. A view in which the object covers no pixel (a flat model seen
  /// edge-on) is left out, so the layout holds for every model that shows pixels from every
  /// direction (any closed mesh). Single-threaded, deterministic. Throws InputError when
  /// the options fail Check or the mesh fails Mesh::Check.
  static TemplateBank BuildOffline(const Mesh& mesh, const Intrinsics& intrinsics,
                                   const TemplateBankOptions& options);

  /// Adds an online anchor: the descriptor of a verified observation and its pose's rotation
  /// *with viewpoint compensation undone* (the rotation as if the object sat on the optical
  /// axis). An anchor within online_min_rotation_gap of an existing one (the nearest, lowest
  /// index on ties; object symmetries are not considered) replaces it in place; when the
  /// bank is full the oldest anchor (least recently added or replaced) is replaced in place.
  /// Preconditions (std::invalid_argument): a non-empty descriptor of the bank's size and a
  /// rotation (IsRotation); std::logic_error on an offline bank.
  void AddAnchor(const Descriptor& descriptor, const Eigen::Matrix3d& centred_rotation);

  /// The `k` most similar entries, most similar first (ties by index): a brute-force scan of
  /// dot products. Empty for an empty query or k <= 0; all entries when k >= size().
  /// Precondition (std::invalid_argument): a non-empty query has the bank's descriptor size.
  std::vector<TemplateMatch> TopK(const Descriptor& query, int k) const;

  size_t size() const { return rotations_.size(); }
  const TemplateBankOptions& options() const { return options_; }
  /// Entry `index` (0 <= index < size()).
  const Descriptor& descriptor(int index) const { return descriptors_[index]; }
  const Eigen::Matrix3d& rotation(int index) const { return rotations_[index]; }
  /// Whether BuildOffline made this bank (AddAnchor then refuses).
  bool is_offline() const { return offline_; }
  /// Offline bank: the mesh point (bounding-box centre, object frame, metres) the templates put
  /// on the optical axis; recovery puts it on the ray through the mask centre. Zero online.
  const Eigen::Vector3d& center_in_obj() const { return center_in_obj_; }

 private:
  TemplateBankOptions options_;
  std::vector<Descriptor> descriptors_;
  std::vector<Eigen::Matrix3d> rotations_;
  std::vector<long> ages_;
  long clock_ = 0;
  bool offline_ = false;
  Eigen::Vector3d center_in_obj_ = Eigen::Vector3d::Zero();
};

}  // namespace rrbench
