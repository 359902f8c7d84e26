#pragma once

#include <Eigen/Core>
#include <string>

namespace rrbench {

/// A pinhole camera in OpenCV's frame (x right, y down, z forward), without distortion or skew.
///
/// Pixel-centre convention (BOP and OpenCV): the centre of the pixel in column `c` and row `r`
/// sits at image coordinates (u, v) = (c, r). The pixel covers [c - 0.5, c + 0.5) x
/// [r - 0.5, r + 0.5), so the pixel that contains image point (u, v) is
/// (floor(u + 0.5), floor(v + 0.5)). A renderer casts the ray of pixel (c, r) through (c, r).
struct Intrinsics {
  double fx = 0.0;  ///< focal length in pixels along x
  double fy = 0.0;  ///< focal length in pixels along y
  double cx = 0.0;  ///< principal point, image coordinates
  double cy = 0.0;
  int width = 0;    ///< image size in pixels
  int height = 0;

  /// Throws InputError (naming `source` and `field`) unless fx, fy > 0, all values finite
  /// and width, height > 0.
  void Check(const std::string& source = "", const std::string& field = "cam_K") const;

  /// The 3x3 matrix K = [fx 0 cx; 0 fy cy; 0 0 1].
  Eigen::Matrix3d K() const;
  /// From K; throws InputError when K has skew or a last row other than (0, 0, 1).
  static Intrinsics FromK(const Eigen::Matrix3d& K, int width, int height,
                          const std::string& source = "", const std::string& field = "cam_K");

  /// Image coordinates of a camera-frame point with z > 0 (precondition, not checked).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_cam) const {
    return {fx * point_in_cam.x() / point_in_cam.z() + cx,
            fy * point_in_cam.y() / point_in_cam.z() + cy};
  }
  /// The camera-frame point at image coordinates `pixel` whose z equals `depth` (metres).
  Eigen::Vector3d BackProject(const Eigen::Vector2d& pixel, double depth) const {
    return {(pixel.x() - cx) * depth / fx, (pixel.y() - cy) * depth / fy, depth};
  }
  /// True when image point (u, v) lies on a pixel of the image (see the convention above).
  bool Contains(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 &&
           pixel.y() < height - 0.5;
  }
  /// Intrinsics of the same camera at `scale` times the resolution (pixel centres kept aligned).
  Intrinsics Scaled(double scale) const;
};

}  // namespace rrbench
