#pragma once

#include <filesystem>
#include <string>

#include "dataset/core/mesh.h"

namespace rrbench {

/// How to bring a mesh file into rrbench's object frame (metres, +z up).
struct MeshLoadOptions {
  /// Metres per file unit: 1 for metres, 0.001 for millimetres (BOP models).
  double scale_to_metres = 1.0;
  /// The file's up axis: "+z" (kept), "+y" (as glTF and many OBJ exports; rotated to +z up),
  /// "+x", "-x", "-y", "-z"; "x", "y", "z" mean the + axes.
  std::string up_axis = "z";

  /// Throws InputError unless scale_to_metres is finite and positive and up_axis is known.
  void Check() const;
  /// obj_from_file, the proper rotation applied after scaling (x_in_obj = R * s * x_in_file): it
  /// takes the up axis to +z; +y: +90 deg about x, -y: -90 deg about x, +x: -90 deg about y,
  /// -x: +90 deg about y, -z: 180 deg about x.
  Eigen::Matrix3d ObjFromFile() const;
};

/// True for the up-axis names MeshLoadOptions accepts.
bool IsUpAxisName(const std::string& up_axis);

/// Loads a mesh: PLY with rrbench's own reader (it keeps the vertex list exactly as in the file,
/// which BOP's model points require; assimp's importer reorders and duplicates vertices), and
/// every other format (OBJ, STL, glTF/GLB, DAE, ...) through assimp, merging all meshes of the
/// file. Reads per-vertex colours, normals (computed when absent), UVs and a diffuse texture
/// image when the file names one. Throws InputError naming the file for anything unreadable,
/// including a mesh without triangles or with non-finite vertices.
///
/// Vertices are scaled by `scale_to_metres` and then rotated from the file's up axis to +z;
/// normals read from the file are rotated too. When assimp merges parts, file normals are kept
/// only if every part has them (else all are computed), a part without vertex colours takes its
/// material's diffuse colour if another part has colours, and at most one diffuse texture (a file
/// relative to the model, or embedded) is allowed.
Mesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

/// Writes `mesh` as a binary little-endian PLY in BOP's layout, atomically: vertices in
/// millimetres (`x y z nx ny nz red green blue`, plus `texture_u texture_v` with UVs), faces as
/// `vertex_indices`, and a `comment TextureFile NAME` line when `texture_file` is not empty
/// (the caller writes that image beside the PLY).
void WritePly(const Mesh& mesh, const std::filesystem::path& path,
              const std::string& texture_file = "");

}  // namespace rrbench
