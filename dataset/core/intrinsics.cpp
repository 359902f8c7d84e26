#include "dataset/core/intrinsics.h"

#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {

void Intrinsics::Check(const std::string& source, const std::string& field) const {
  if (!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy))) {
    throw InputError(source, field, "expected finite intrinsics");
  }
  if (!(fx > 0.0 && fy > 0.0)) {
    throw InputError(source, field, "expected positive focal lengths fx, fy (got " +
                                        std::to_string(fx) + ", " + std::to_string(fy) + ")");
  }
  if (width <= 0 || height <= 0) {
    throw InputError(source, "width/height",
                     "expected a positive image size (got " + std::to_string(width) + "x" +
                         std::to_string(height) + ")");
  }
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return K;
}

Intrinsics Intrinsics::FromK(const Eigen::Matrix3d& K, int width, int height,
                             const std::string& source, const std::string& field) {
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    throw InputError(source, field,
                     "expected a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1] without skew");
  }
  Intrinsics intrinsics;
  intrinsics.fx = K(0, 0);
  intrinsics.fy = K(1, 1);
  intrinsics.cx = K(0, 2);
  intrinsics.cy = K(1, 2);
  intrinsics.width = width;
  intrinsics.height = height;
  intrinsics.Check(source, field);
  return intrinsics;
}

Intrinsics Intrinsics::Scaled(double scale) const {
  // Pixel centres at integers: the continuous image point p maps to (p + 0.5) * s - 0.5.
  Intrinsics scaled;
  scaled.fx = fx * scale;
  scaled.fy = fy * scale;
  scaled.cx = (cx + 0.5) * scale - 0.5;
  scaled.cy = (cy + 0.5) * scale - 0.5;
  scaled.width = static_cast<int>(std::lround(width * scale));
  scaled.height = static_cast<int>(std::lround(height * scale));
  return scaled;
}

}  // namespace rrbench
