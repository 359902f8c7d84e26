#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace rrbench {

/// Reads the texture image a model file names as an 8-bit 3-channel BGR image (cv::imread's
/// IMREAD_COLOR: grey images are expanded, alpha dropped, 16-bit images reduced to 8 bits).
/// A name with spaces or tabs around it that names no file is read without them, as material
/// files are often written (the YCB objects' .mtl files end `map_Kd texture_map.jpg `).
/// Throws InputError naming `model_file` and `texture_path` when the image is missing or cannot
/// be decoded.
cv::Mat ReadTextureImage(const std::filesystem::path& texture_path, const std::string& model_file);

}  // namespace rrbench
