#include "dataset/core/texture_image.h"

#include <opencv2/imgcodecs.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {

cv::Mat ReadTextureImage(const std::filesystem::path& texture_path, const std::string& model_file) {
  const std::string field = "texture " + texture_path.string();
  std::error_code error;
  // Checked first so that OpenCV does not log its own warning for a missing file.
  if (!std::filesystem::is_regular_file(texture_path, error)) {
    throw InputError(model_file, field, "expected an existing image file");
  }
  cv::Mat texture;
  try {
    texture = cv::imread(texture_path.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    texture.release();
  }
  if (texture.empty()) throw InputError(model_file, field, "expected a readable image file");
  return texture;
}

}  // namespace rrbench
