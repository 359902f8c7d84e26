#include "dataset/render/material.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

uint32_t HashCell(int64_t a, int64_t b, uint32_t seed) {
  uint64_t h = static_cast<uint64_t>(a) * 0x9E3779B97F4A7C15ULL ^
               (static_cast<uint64_t>(b) + 0x632BE59BD9B4E019ULL) * 0xC2B2AE3D27D4EB4FULL ^ seed;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDULL;
  h ^= h >> 33;
  return static_cast<uint32_t>(h);
}

/// floor(x) as an integer without a libm call (the build targets baseline x86-64, where
/// std::floor is a function call; it was a tenth of the shading time).
int64_t FloorToInt(double x) {
  const int64_t truncated = static_cast<int64_t>(x);
  return truncated - (x < static_cast<double>(truncated) ? 1 : 0);
}

bool InUnitRange(const Eigen::Vector3d& color) {
  return color.allFinite() && color.minCoeff() >= 0.0 && color.maxCoeff() <= 1.0;
}

}  // namespace

Eigen::Vector3d ProceduralTexture::Evaluate(const Eigen::Vector3d& point_in_obj,
                                            const Eigen::Vector3d& base) const {
  switch (kind) {
    case Kind::kNone:
      return base;
    case Kind::kChecker: {
      const double inverse = 1.0 / period;
      const int64_t parity = FloorToInt(point_in_obj.x() * inverse) +
                             FloorToInt(point_in_obj.y() * inverse) +
                             FloorToInt(point_in_obj.z() * inverse);
      return (parity & 1) ? color_b : color_a;
    }
    case Kind::kStripes: {
      const int64_t band = FloorToInt(2.0 * point_in_obj[axis] / period);
      return (band & 1) ? color_b : color_a;
    }
    case Kind::kLabel: {
      const double dz = point_in_obj.z() - label_centre_z;
      if (std::abs(dz) >= 0.5 * label_height) return base;
      // Rows of "characters": cells of period/2 along the circumference and height, a third of
      // the rows left blank as line spacing, about half of the cells inked.
      const double cell = 0.5 * period;
      const double circumference_coord =
          std::atan2(point_in_obj.y(), point_in_obj.x()) *
          std::max(std::hypot(point_in_obj.x(), point_in_obj.y()), 1e-6);
      const int64_t column = static_cast<int64_t>(std::floor(circumference_coord / cell));
      const int64_t row = static_cast<int64_t>(std::floor((dz + 0.5 * label_height) / cell));
      if (row % 3 == 2) return color_a;
      return (HashCell(column, row, pattern_seed) & 1) ? color_b : color_a;
    }
  }
  return base;
}

void Material::Check(const std::string& source) const {
  if (!InUnitRange(albedo)) throw InputError(source, "albedo", "expected RGB values in [0, 1]");
  if (!InUnitRange(procedural.color_a) || !InUnitRange(procedural.color_b)) {
    throw InputError(source, "texture colours", "expected RGB values in [0, 1]");
  }
  if (!(specular >= 0.0 && specular <= 1.0)) {
    throw InputError(source, "specular", "expected a weight in [0, 1]");
  }
  if (!(shininess > 0.0 && std::isfinite(shininess))) {
    throw InputError(source, "shininess", "expected a positive exponent");
  }
  if (procedural.kind != ProceduralTexture::Kind::kNone &&
      !(procedural.period > 0.0 && std::isfinite(procedural.period))) {
    throw InputError(source, "period", "expected a positive texture period in metres");
  }
  if (procedural.axis < 0 || procedural.axis > 2) {
    throw InputError(source, "axis", "expected 0, 1 or 2");
  }
}

cv::Mat LoadTexture(const std::filesystem::path& path) {
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) {
    throw InputError(path.string(), "", "expected a readable texture image (PNG, JPEG, ...)");
  }
  return image;
}

Eigen::Vector3d SampleTexture(const cv::Mat& texture, const Eigen::Vector2d& uv) {
  const int width = texture.cols, height = texture.rows;
  const double x = (uv.x() - std::floor(uv.x())) * width - 0.5;
  const double y = (1.0 - (uv.y() - std::floor(uv.y()))) * height - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto texel = [&](int column, int row) {
    column = ((column % width) + width) % width;
    row = std::min(std::max(row, 0), height - 1);
    const cv::Vec3b& bgr = texture.at<cv::Vec3b>(row, column);
    return Eigen::Vector3d(bgr[2], bgr[1], bgr[0]);
  };
  const Eigen::Vector3d value = (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
                                fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
  return value / 255.0;
}

}  // namespace rrbench
