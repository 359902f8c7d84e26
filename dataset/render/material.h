#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace rrbench {

/// A procedural solid texture, evaluated at the object-frame point (metres) of a surface hit,
/// so it needs no UVs and looks the same at every resolution.
struct ProceduralTexture {
  enum class Kind {
    kNone,     ///< no procedural pattern
    kChecker,  ///< 3D checkerboard of cubes of edge `period`
    kStripes,  ///< stripes across `axis` (0 x, 1 y, 2 z) of width period / 2
    kLabel,    ///< a label band around the z axis: |z - label_centre_z| < label_height / 2,
               ///< filled with rows of pseudo-text blocks (a deterministic hash pattern)
  };
  Kind kind = Kind::kNone;
  Eigen::Vector3d color_a = {0.9, 0.9, 0.9};  ///< RGB in [0, 1]
  Eigen::Vector3d color_b = {0.1, 0.1, 0.1};  ///< RGB in [0, 1]
  double period = 0.02;                       ///< metres
  int axis = 2;                               ///< stripes only
  double label_centre_z = 0.0;                ///< label only, metres
  double label_height = 0.05;                 ///< label only, metres
  uint32_t pattern_seed = 1;                  ///< label only: which pseudo-text

  /// The RGB albedo of the pattern at `point_in_obj`, or `base` where the pattern leaves it
  /// (outside a label band, or kind kNone).
  Eigen::Vector3d Evaluate(const Eigen::Vector3d& point_in_obj, const Eigen::Vector3d& base) const;
};

/// Surface appearance of one object instance: where its albedo comes from and how it shines.
///
/// Albedo, in order of precedence: the mesh texture through UVs (when `use_mesh_texture` and the
/// mesh has one), the procedural pattern (when not kNone), the mesh's per-vertex colours (when
/// `use_vertex_colors` and present), else `albedo`. Shading is Lambert + Blinn-Phong.
struct Material {
  Eigen::Vector3d albedo = {0.7, 0.7, 0.7};  ///< RGB in [0, 1]
  bool use_vertex_colors = true;
  bool use_mesh_texture = true;
  ProceduralTexture procedural;
  double specular = 0.2;    ///< Blinn-Phong weight in [0, 1]
  double shininess = 32.0;  ///< Blinn-Phong exponent, > 0

  /// Throws InputError naming `source` for colours outside [0, 1], a negative specular weight or
  /// a non-positive shininess or period.
  void Check(const std::string& source) const;
};

/// Reads an image file to use as a mesh texture (8-bit BGR, alpha dropped, grey expanded).
/// Throws InputError naming the path when the file is missing or cannot be decoded.
cv::Mat LoadTexture(const std::filesystem::path& path);

/// Bilinear lookup of an 8-bit BGR texture at `uv` (v = 0 at the bottom row, wrapping
/// repeat), returned as RGB in [0, 1].
Eigen::Vector3d SampleTexture(const cv::Mat& texture, const Eigen::Vector2d& uv);

}  // namespace rrbench
