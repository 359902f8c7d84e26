#pragma once

#include <filesystem>

#include "dataset/core/mesh.h"

namespace rrbench {

/// Reads a PLY file (`ascii`, `binary_little_endian` or `binary_big_endian`) as it is: file
/// units, file axes, and the vertex list exactly in the file's order and count (BOP's model
/// points). Reads vertex properties `x y z`, `nx ny nz`, `red green blue` (integer types scaled
/// to [0, 1] by the type's maximum, float types taken as they are; `alpha` ignored) and UVs named
/// `texture_u texture_v`, `s t` or `u v`; faces from the list `vertex_indices` or `vertex_index`,
/// polygons fan-triangulated; other elements and properties are skipped. A
/// `comment TextureFile NAME` line loads NAME, relative to the file's folder, as an 8-bit BGR
/// texture. Normals stay empty when the file has none. Throws InputError naming the file and the
/// element, record or property at fault for anything malformed, truncated or out of range.
Mesh ReadPly(const std::filesystem::path& path);

}  // namespace rrbench
