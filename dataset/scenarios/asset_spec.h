#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/core/json_io.h"
#include "dataset/core/mesh.h"
#include "dataset/core/mesh_io.h"

namespace rrbench {

/// One mesh file of an asset, and where it goes in the asset's frame.
struct AssetPart {
  std::filesystem::path mesh;  ///< the file (any format LoadMesh reads)
  MeshLoadOptions load;        ///< its units (metres per file unit) and up axis
  std::string units = "m";     ///< the units as written ("m", "mm", "cm", "in" or a number), for the record
  std::string colour;          ///< a colour name (AssetColourNames) painting the part; "" keeps the file's
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   ///< metres, in the asset frame before yaw
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  ///< about x, then y, then z (R = Rz Ry Rx)
};

/// A mesh-file asset that carries its own frame: a scenario script's "assets" entry, a sidecar
/// NAME.asset.json or an entry of assets.json in an `--assets` folder (docs/scenarios.md,
/// "Replacing an asset by a real mesh"). Every vertex of part p goes to the asset frame as
///   x = shift + Rz(yaw) * (R_p * (R_up_p * s_p * x_file) + t_p)
/// where `shift` is set by `origin`: "authored" (0), "bbox_center" (the bounding box centred on
/// the origin) or "bbox_bottom" (centred over the origin in x and y, its bottom on z = 0).
struct AssetSpec {
  std::vector<AssetPart> parts;  ///< at least one
  double yaw_deg = 0.0;          ///< turn about +z after the parts are placed
  std::string origin = "authored";
  std::filesystem::path bop_models;  ///< the BOP models folder, when the asset is obj_id of one
  int obj_id = 0;                    ///< with bop_models; parts[0] is its obj_NNNNNN.ply
  std::string source;  ///< the file and key of the entry, named by every error about it
};

/// Reads one asset entry (the same keys wherever it is written):
/// - the geometry, exactly one of "mesh" (a file), "parts" (an array of {"mesh", "units",
///   "up_axis", "colour", "translation", "rotation_deg"}), or "bop_models" (a BOP models folder,
///   or a dataset folder holding models/) with "obj_id"; `default_mesh`, when not empty, is the
///   mesh when none of them is given (a sidecar next to its mesh);
/// - "units": "m", "mm", "cm", "in" or a positive number of metres per file unit (default "m",
///   "mm" for a BOP model; "scale_to_metres" is the number form, kept for older scripts);
///   "up_axis": +x, -x, +y, -y, +z, -z (x, y, z mean +; default +z); at the top they are the
///   default of every part;
/// - "colour" (single mesh: painted with a named colour), "yaw_deg", "origin".
/// Paths are relative to `base_dir`. Throws InputError naming the file and key path, with what
/// was expected, for an unknown key, a bad value, a missing file or an obj_id that the folder's
/// models_info.json lacks.
AssetSpec ParseAssetSpec(const JsonReader& entry, const std::filesystem::path& base_dir,
                         const std::filesystem::path& default_mesh = {});

/// A spec for `mesh` alone, loaded with `load` (a file in an `--assets` folder without sidecar).
AssetSpec PlainAssetSpec(const std::filesystem::path& mesh, const MeshLoadOptions& load);

/// A loaded asset mesh and the record of where it came from, for benchmark.json's "assets".
struct LoadedAssetMesh {
  Mesh mesh;  ///< metres, asset frame
  /// {"source": "files", "spec", "parts": [{"file", "fnv1a", "scale_to_metres", "up_axis",
  /// "colour", "translation", "rotation_deg"}], "yaw_deg", "origin", "origin_shift_m", "size_m",
  /// and "bop_models", "obj_id" for a BOP model}.
  nlohmann::json record;
};

/// Loads every part of `spec` and puts them into the asset frame as ParseAssetSpec says. One
/// part keeps its texture; when there are several, a part's texture is sampled into per-vertex
/// colours at its vertices (a mesh holds one texture), and a part without colours next to parts
/// with them takes the default material's grey. A part with a `colour` is painted with it
/// (texture dropped). Throws InputError naming the file for anything unreadable.
LoadedAssetMesh LoadAssetSpec(const AssetSpec& spec);

/// The colour names a part may be painted with: the six Dingo chassis colours (black, blue,
/// purple, red, teal, yellow, as the procedural dingo_* assets) and white, grey, dark_grey,
/// orange, green. Returns false for an unknown name.
bool AssetColour(const std::string& name, Eigen::Vector3d& rgb);
std::string AssetColourNames();

}  // namespace rrbench
