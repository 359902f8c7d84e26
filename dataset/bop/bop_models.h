#pragma once

#include <filesystem>
#include <map>

#include "dataset/core/model_info.h"

namespace rrbench {

/// `models_dir`/obj_NNNNNN.ply.
std::filesystem::path ModelPath(const std::filesystem::path& models_dir, int obj_id);

/// Reads `models_dir`/models_info.json (diameter, min_*, size_*, symmetries in millimetres) into
/// metres. Throws InputError naming the file and key path for a missing file or field, a wrong
/// type, or a discrete symmetry whose rotation is not orthonormal.
std::map<int, ModelInfo> ReadModelsInfo(const std::filesystem::path& models_dir);

/// Writes models_info.json atomically, in millimetres.
void WriteModelsInfo(const std::map<int, ModelInfo>& infos, const std::filesystem::path& models_dir);

}  // namespace rrbench
