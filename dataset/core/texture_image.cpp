#include "dataset/core/texture_image.h"

#include <opencv2/imgcodecs.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {

namespace {

// The file name without the spaces and tabs around it.
std::filesystem::path Trimmed(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const size_t first = name.find_first_not_of(" \t");
  const size_t last = name.find_last_not_of(" \t");
  if (first == std::string::npos) return path;
  return path.parent_path() / name.substr(first, last - first + 1);
}

}  // namespace

cv::Mat ReadTextureImage(const std::filesystem::path& named_path, const std::string& model_file) {
  const std::string field = "texture " + named_path.string();
  std::error_code error;
  std::filesystem::path texture_path = named_path;
  if (!std::filesystem::is_regular_file(texture_path, error)) texture_path = Trimmed(named_path);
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
