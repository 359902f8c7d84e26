#include "dataset/scenarios/asset_spec.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <sstream>

#include "dataset/bop/bop_models.h"
#include "dataset/core/content_hash.h"
#include "dataset/core/input_error.h"
#include "dataset/core/rigid3.h"
#include "dataset/render/material.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d Rgb(int red, int green, int blue) { return Eigen::Vector3d(red, green, blue) / 255.0; }

const std::map<std::string, Eigen::Vector3d>& Palette() {
  static const std::map<std::string, Eigen::Vector3d> palette = {
      {"black", Rgb(28, 28, 30)},    {"blue", Rgb(30, 80, 200)},     {"purple", Rgb(115, 50, 165)},
      {"red", Rgb(205, 30, 30)},     {"teal", Rgb(0, 140, 140)},     {"yellow", Rgb(245, 205, 25)},
      {"white", Rgb(235, 235, 232)}, {"grey", Rgb(128, 128, 128)},   {"dark_grey", Rgb(45, 45, 50)},
      {"orange", Rgb(255, 110, 0)},  {"green", Rgb(60, 110, 70)},
  };
  return palette;
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

// "units": a unit name or metres per file unit.
void ReadUnits(const JsonReader& reader, AssetPart& part) {
  static const std::map<std::string, double> kUnits = {{"m", 1.0}, {"mm", 0.001}, {"cm", 0.01}, {"in", 0.0254}};
  const nlohmann::json& value = reader.value();
  if (value.is_string()) {
    const auto unit = kUnits.find(value.get<std::string>());
    if (unit == kUnits.end()) reader.Fail("expected m, mm, cm, in or a positive number of metres per file unit");
    part.load.scale_to_metres = unit->second;
    part.units = unit->first;
    return;
  }
  if (!value.is_number() || !std::isfinite(value.get<double>()) || !(value.get<double>() > 0.0)) {
    reader.Fail("expected m, mm, cm, in or a positive number of metres per file unit");
  }
  part.load.scale_to_metres = value.get<double>();
  std::ostringstream text;
  text.precision(17);
  text << part.load.scale_to_metres;
  part.units = text.str();
}

// The frame keys shared by the top level (defaults of every part) and each part.
void ReadPartFrame(const JsonReader& reader, AssetPart& part) {
  if (reader.Has("units") && reader.Has("scale_to_metres")) {
    reader["scale_to_metres"].Fail("expected either units or scale_to_metres, not both");
  }
  if (reader.Has("units")) ReadUnits(reader["units"], part);
  if (reader.Has("scale_to_metres")) ReadUnits(reader["scale_to_metres"], part);
  if (reader.Has("up_axis")) {
    const JsonReader up = reader["up_axis"];
    if (!up.value().is_string() || !IsUpAxisName(up.value().get<std::string>())) {
      up.Fail("expected +x, -x, +y, -y, +z or -z");
    }
    part.load.up_axis = up.value().get<std::string>();
    if (part.load.up_axis.size() == 1) part.load.up_axis = "+" + part.load.up_axis;
  }
  if (reader.Has("colour")) {
    const JsonReader colour = reader["colour"];
    Eigen::Vector3d rgb;
    if (!colour.value().is_string() || !AssetColour(colour.value().get<std::string>(), rgb)) {
      colour.Fail("expected a colour name: " + AssetColourNames());
    }
    part.colour = colour.value().get<std::string>();
  }
}

fs::path ExistingFile(const JsonReader& reader, const fs::path& base_dir) {
  const fs::path path = base_dir / reader.String();
  std::error_code error;
  if (!fs::is_regular_file(path, error)) reader.Fail("expected a mesh file (" + path.string() + " is missing)");
  return path;
}

// A BOP models folder: the folder itself or its models/ subfolder, holding models_info.json.
fs::path BopModelsFolder(const JsonReader& reader, const fs::path& base_dir) {
  const fs::path given = base_dir / reader.String();
  std::error_code error;
  for (const fs::path& folder : {given, given / "models"}) {
    if (fs::is_regular_file(folder / "models_info.json", error)) return folder;
  }
  reader.Fail("expected a BOP models folder holding models_info.json, or a dataset folder with models/ (" +
              given.string() + ")");
}

}  // namespace

bool AssetColour(const std::string& name, Eigen::Vector3d& rgb) {
  const auto found = Palette().find(name);
  if (found == Palette().end()) return false;
  rgb = found->second;
  return true;
}

std::string AssetColourNames() {
  std::vector<std::string> names;
  for (const auto& [name, rgb] : Palette()) names.push_back(name);
  return Join(names);
}

AssetSpec PlainAssetSpec(const fs::path& mesh, const MeshLoadOptions& load) {
  load.Check();
  AssetSpec spec;
  AssetPart part;
  part.mesh = mesh;
  part.load = load;
  std::ostringstream units;
  units.precision(17);
  units << load.scale_to_metres;
  part.units = load.scale_to_metres == 1.0 ? "m" : units.str();
  if (part.load.up_axis.size() == 1) part.load.up_axis = "+" + part.load.up_axis;
  spec.parts.push_back(part);
  spec.source = mesh.string() + " (no sidecar: " + part.units + ", " + part.load.up_axis + " up)";
  return spec;
}

AssetSpec ParseAssetSpec(const JsonReader& entry, const fs::path& base_dir, const fs::path& default_mesh) {
  entry.ExpectObject();
  entry.RejectUnknownKeys({"mesh", "parts", "bop_models", "obj_id", "units", "scale_to_metres", "up_axis", "colour",
                           "yaw_deg", "origin"});
  AssetSpec spec;
  spec.source = entry.path().empty() ? entry.file() : entry.file() + ": " + entry.path();
  const int forms = entry.Has("mesh") + entry.Has("parts") + entry.Has("bop_models");
  if (forms > 1 || (forms == 0 && default_mesh.empty())) {
    entry.Fail("expected exactly one of mesh, parts or bop_models");
  }
  if (entry.Has("obj_id") && !entry.Has("bop_models")) entry["obj_id"].Fail("expected obj_id only with bop_models");

  AssetPart defaults;  // the top-level frame keys, over which each part reads its own
  if (entry.Has("bop_models")) {  // BOP models are in millimetres
    defaults.load.scale_to_metres = 0.001;
    defaults.units = "mm";
  }
  defaults.load.up_axis = "+z";
  ReadPartFrame(entry, defaults);
  if (entry.Has("parts") && entry.Has("colour")) entry["colour"].Fail("expected a colour per part, not for the whole");

  if (entry.Has("parts")) {
    const JsonReader parts = entry["parts"];
    parts.ExpectArray();
    if (parts.Size() == 0) parts.Fail("expected at least one part");
    for (size_t i = 0; i < parts.Size(); ++i) {
      const JsonReader item = parts[i];
      item.ExpectObject();
      item.RejectUnknownKeys({"mesh", "units", "scale_to_metres", "up_axis", "colour", "translation", "rotation_deg"});
      AssetPart part = defaults;
      part.mesh = ExistingFile(item["mesh"], base_dir);
      ReadPartFrame(item, part);
      if (item.Has("translation")) {
        const std::vector<double> t = item["translation"].Numbers(3);
        part.translation = Eigen::Vector3d(t[0], t[1], t[2]);
      }
      if (item.Has("rotation_deg")) {
        const std::vector<double> r = item["rotation_deg"].Numbers(3);
        part.rotation_deg = Eigen::Vector3d(r[0], r[1], r[2]);
      }
      spec.parts.push_back(part);
    }
  } else if (entry.Has("bop_models")) {
    spec.bop_models = BopModelsFolder(entry["bop_models"], base_dir);
    if (!entry.Has("obj_id")) entry.Fail("expected obj_id with bop_models");
    spec.obj_id = entry["obj_id"].Int();
    const std::map<int, ModelInfo> models = ReadModelsInfo(spec.bop_models);
    if (models.count(spec.obj_id) == 0) {
      std::vector<std::string> ids;
      for (const auto& [obj_id, info] : models) ids.push_back(std::to_string(obj_id));
      entry["obj_id"].Fail("expected an obj_id of " + (spec.bop_models / "models_info.json").string() + " (" +
                           Join(ids) + ")");
    }
    AssetPart part = defaults;
    part.mesh = ModelPath(spec.bop_models, spec.obj_id);
    std::error_code error;
    if (!fs::is_regular_file(part.mesh, error)) {
      entry["obj_id"].Fail("expected the model file " + part.mesh.string() + " (missing)");
    }
    spec.parts.push_back(part);
  } else {
    AssetPart part = defaults;
    part.mesh = entry.Has("mesh") ? ExistingFile(entry["mesh"], base_dir) : default_mesh;
    spec.parts.push_back(part);
  }

  if (entry.Has("yaw_deg")) spec.yaw_deg = entry["yaw_deg"].Number();
  if (entry.Has("origin")) {
    const JsonReader origin = entry["origin"];
    spec.origin = origin.value().is_string() ? origin.value().get<std::string>() : "";
    if (spec.origin != "authored" && spec.origin != "bbox_center" && spec.origin != "bbox_bottom") {
      origin.Fail("expected authored, bbox_center or bbox_bottom");
    }
  }
  return spec;
}

LoadedAssetMesh LoadAssetSpec(const AssetSpec& spec) {
  if (spec.parts.empty()) throw InputError(spec.source, "", "expected at least one mesh part");
  std::vector<Mesh> meshes;
  nlohmann::json parts = nlohmann::json::array();
  bool any_colours = false;
  for (const AssetPart& part : spec.parts) {
    Mesh mesh = LoadMesh(part.mesh, part.load);
    const double to_radians = M_PI / 180.0;
    const Eigen::Matrix3d rotation = AxisAngleRotation(Eigen::Vector3d::UnitZ(), part.rotation_deg.z() * to_radians) *
                                     AxisAngleRotation(Eigen::Vector3d::UnitY(), part.rotation_deg.y() * to_radians) *
                                     AxisAngleRotation(Eigen::Vector3d::UnitX(), part.rotation_deg.x() * to_radians);
    mesh = TransformedMesh(mesh, rotation, part.translation);
    Eigen::Vector3d rgb;
    if (!part.colour.empty() && AssetColour(part.colour, rgb)) {
      mesh.colors.assign(mesh.vertices.size(), rgb);
      mesh.texture.release();
      mesh.uvs.clear();
    } else if (spec.parts.size() > 1 && !mesh.texture.empty()) {
      mesh.colors.resize(mesh.vertices.size());
      for (size_t i = 0; i < mesh.vertices.size(); ++i) mesh.colors[i] = SampleTexture(mesh.texture, mesh.uvs[i]);
      mesh.texture.release();
      mesh.uvs.clear();
    }
    any_colours = any_colours || !mesh.colors.empty();
    meshes.push_back(std::move(mesh));
    parts.push_back({{"file", part.mesh.string()},
                     {"fnv1a", FileContentHash(part.mesh)},
                     {"units", part.units},
                     {"scale_to_metres", part.load.scale_to_metres},
                     {"up_axis", part.load.up_axis},
                     {"colour", part.colour},
                     {"translation", {part.translation.x(), part.translation.y(), part.translation.z()}},
                     {"rotation_deg", {part.rotation_deg.x(), part.rotation_deg.y(), part.rotation_deg.z()}}});
  }

  Mesh merged;
  if (meshes.size() == 1) {
    merged = std::move(meshes.front());
  } else {
    const Eigen::Vector3d grey = Material().albedo;
    for (Mesh& mesh : meshes) {
      if (any_colours && mesh.colors.empty()) mesh.colors.assign(mesh.vertices.size(), grey);
      const int offset = static_cast<int>(merged.vertices.size());
      merged.vertices.insert(merged.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
      merged.normals.insert(merged.normals.end(), mesh.normals.begin(), mesh.normals.end());
      merged.colors.insert(merged.colors.end(), mesh.colors.begin(), mesh.colors.end());
      for (const Eigen::Vector3i& triangle : mesh.triangles) {
        merged.triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
      }
    }
  }

  const Eigen::Matrix3d yaw = AxisAngleRotation(Eigen::Vector3d::UnitZ(), spec.yaw_deg * M_PI / 180.0);
  merged = TransformedMesh(merged, yaw, Eigen::Vector3d::Zero());
  const Eigen::AlignedBox3d box = BoundingBox(merged.vertices);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (spec.origin == "bbox_center") shift = -box.center();
  if (spec.origin == "bbox_bottom") shift = -Eigen::Vector3d(box.center().x(), box.center().y(), box.min().z());
  for (Eigen::Vector3d& vertex : merged.vertices) vertex += shift;
  merged.Check(spec.source);

  LoadedAssetMesh loaded;
  loaded.mesh = std::move(merged);
  const Eigen::Vector3d size = box.sizes();
  loaded.record["source"] = "files";
  loaded.record["spec"] = spec.source;
  if (!spec.bop_models.empty()) {
    loaded.record["bop_models"] = spec.bop_models.string();
    loaded.record["obj_id"] = spec.obj_id;
  }
  loaded.record["parts"] = parts;
  loaded.record["yaw_deg"] = spec.yaw_deg;
  loaded.record["origin"] = spec.origin;
  loaded.record["origin_shift_m"] = {shift.x(), shift.y(), shift.z()};
  loaded.record["size_m"] = {size.x(), size.y(), size.z()};
  return loaded;
}

}  // namespace rrbench
