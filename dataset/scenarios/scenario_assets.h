#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dataset/render/material.h"
#include "dataset/scenarios/asset_spec.h"
#include "dataset/core/mesh.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// A mesh with the appearance it is rendered with.
struct Asset {
  std::string name;
  Mesh mesh;          ///< metres, object frame (see each asset's frame below)
  Material material;
};

/// The procedural assets of the three scenario families, built to real dimensions, each with its
/// own appearance (docs/scenarios.md lists names, sizes and sources):
/// - YCB objects of the paper's Franka table, resting on z = 0 with their centre over the origin:
///   foam_brick, cracker_box, sugar_box, tomato_soup_can, mustard_bottle, tuna_fish_can,
///   gelatin_box, potted_meat_can;
/// - quadcopters quad1, quad2 (different size, arm layout, colours), centred, rotors up (+z),
///   nose along +x;
/// - Dingo robots dingo_black, dingo_blue, dingo_purple, dingo_red, dingo_teal, dingo_yellow,
///   wheels on z = 0, front along +x;
/// - ring_gate (a torus in the x-z plane, the opening facing +y, bottom of its post on z = 0);
/// - table (top surface at z = 0, legs below), factory_floor, lab_floor (planes at z = 0).
/// Asset names are resolved, in this order, against: a spec added by AddSpec (a scenario
/// script's "assets" entry); the `assets_dir` folder's specs (an entry of DIR/assets.json, or a
/// sidecar DIR/NAME.asset.json, both read by ParseAssetSpec); a file NAME.ply/.obj/.glb/.gltf/.stl/
/// .dae in `assets_dir` (extensions tried in that order, loaded with `file_options`); the
/// procedural asset (for the Panda's parts, PandaPartNames, the part of MakePandaLinks or
/// MakePandaFinger; a file replacing one is in its robot-description frame,
/// PandaAssetFromDescription). A file's own colours or texture are kept, with the default Material. Names
/// that are not procedural may also come from files. docs/scenarios.md says exactly how.
class AssetLibrary {
 public:
  /// `assets_dir` (`rrbench generate --assets`), when given, must be an existing folder; its
  /// assets.json and *.asset.json sidecars are read now. Throws InputError naming the folder or
  /// the sidecar (file, key, expected) otherwise, and for a name given by both, a sidecar with no
  /// mesh, or a BOP models folder given as the folder itself without an assets.json name map.
  explicit AssetLibrary(std::filesystem::path assets_dir = {}, MeshLoadOptions file_options = {});

  /// The asset called `name`, built (or loaded) once and cached. Throws InputError naming
  /// `source` (a scenario file and key path) for an unknown name, listing the known ones; and,
  /// for a file that replaces a procedural asset, naming the asset, both sizes and the units key
  /// when its bounding-box diagonal is more than kSizeFactor times larger or smaller than the
  /// procedural asset's (a model in millimetres read as metres is 1000 times too large); and for
  /// a file replacing a Panda part, naming the part, when the mesh does not come within 0.1 m of
  /// its link frame's origin (the mesh is then in the part's frame, PandaAssetFromDescription).
  const Asset& Get(const std::string& name, const std::string& source = "");

  /// How far (as a factor either way) a replacing mesh's bounding-box diagonal may be from the
  /// procedural asset's.
  static constexpr double kSizeFactor = 5.0;

  /// Makes `name` load from `spec` (a scenario script's "assets" entry); it takes precedence
  /// over assets_dir and the procedural asset. Throws InputError naming `source` when `name` is
  /// already bound to another entry or was already built.
  void AddSpec(const std::string& name, const AssetSpec& spec, const std::string& source = "");

  /// Every procedural asset name.
  static std::vector<std::string> ProceduralNames();

  /// Call once every video is planned. Throws InputError when something given was ignored:
  /// - assets_dir is given, assets were asked for and none came from it (its files and sidecars
  ///   are named after none of them), listing the names asked for: a folder of meshes that
  ///   replaces nothing is a mistake, not a choice (unused files beside used ones are allowed:
  ///   one folder may serve several presets);
  /// - a spec added by AddSpec (a script entry) names an asset the benchmark never uses,
  ///   saying which names it uses (and, for a panda_ name that is not a Panda part, which are).
  void CheckNothingIgnored() const;

  /// What every asset used so far came from, by name: {"source": "procedural"} or the
  /// LoadedAssetMesh record of its files (file, FNV-1a hash, units, up axis, yaw, origin).
  nlohmann::json Records() const;

 private:
  struct Binding {
    AssetSpec spec;
    bool from_dir = false;  ///< found in assets_dir (counts as the folder used)
  };
  void ReadAssetsDir();

  std::filesystem::path assets_dir_;
  MeshLoadOptions file_options_;
  std::map<std::string, Binding> specs_;      ///< script entries
  std::map<std::string, Binding> dir_specs_;  ///< the folder's sidecars and assets.json
  std::map<std::string, Asset> cache_;
  std::map<std::string, nlohmann::json> records_;
  std::set<std::string> asked_;  ///< every name Get was called with
  int loaded_from_dir_ = 0;      ///< assets loaded from assets_dir
};

/// A procedural asset by name (no file lookup). Throws InputError for an unknown name.
Asset MakeProceduralAsset(const std::string& name, const std::string& source = "");

/// A box obstacle of edge lengths `size` (metres, x y z) standing on z = 0 and centred over the
/// origin (factory crates, walls), named "obstacle_box", with a colour drawn by `seed` from an
/// industrial palette and horizontal stripes (a kStripes material). The same seed gives the same
/// asset. Throws std::invalid_argument unless every edge is finite and positive.
Asset MakeObstacleBox(const Eigen::Vector3d& size, uint64_t seed);

/// Meshes of the Franka Emika Panda in its link frames (dataset/panda_kinematics.h): entry i
/// (0..7) is rigid with PandaKinematics::LinkFrames()[i] — "panda_link1".."panda_link7" and
/// "panda_hand" (the flange with the Franka Hand body, z = 0.005-0.0584 m along the flange axis)
/// — and entry 8 "panda_link0", the base, in the base frame. Each link spans from its frame's
/// origin to the next one's, so at any joint angles the parts placed by LinkFrames() touch.
/// Plausible sizes (radius 0.055 m), white with dark joint rings; per-vertex colours.
std::vector<Asset> MakePandaLinks();
/// The Panda's parts a mesh file may replace through AssetLibrary (a script's assets entry, a
/// sidecar or assets.json entry, or a file NAME.ext in --assets): panda_link0 ... panda_link7,
/// panda_hand and panda_finger. AssetLibrary::Get of one of them gives the procedural part of
/// MakePandaLinks / MakePandaFinger when no file replaces it.
const std::vector<std::string>& PandaPartNames();

/// For a Panda part, `asset_from_description`: where a vertex of a replacing mesh, given in the
/// frame of the link of Franka's robot description (franka_description's URDF: panda_link0-7,
/// panda_hand, panda_leftfinger), goes in the part's own frame above. Identity for the links
/// (their URDF frames are LinkFrames(q)[i - 1], and panda_link0 the base); Rz(-45 deg) for
/// panda_hand (the URDF's hand frame is the flange turned -45 deg about z); a shift of -0.045 m
/// along z for panda_finger (the URDF's finger frame lies 0.045 m behind the tool centre point).
/// Returns false for a name that is not a Panda part.
bool PandaAssetFromDescription(const std::string& name, Rigid3d& asset_from_description);

/// One finger of the Franka Hand, "panda_finger", in the tool-centre-point frame of a closed
/// hand (PandaKinematics::ToolCentrePoint): a pad 0.02 (x) by 0.018 (y) by 0.045 (z) m, inner face
/// on y = 0, reaching to y = +0.018, tip on z = 0, back to z = -0.045 where the hand body ends.
/// With the hand open by w per finger, one finger is this mesh at tcp * (0, w, 0) and the other
/// this mesh turned by pi about z at tcp * (0, -w, 0).
Asset MakePandaFinger();

}  // namespace rrbench
