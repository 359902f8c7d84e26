#include "dataset/bop/bop_models.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "dataset/core/atomic_file.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/core/decimal_id.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
namespace {

constexpr double kMillimetresPerMetre = 1000.0;

const char* const kKnownKeys[] = {"diameter", "min_x",  "min_y",  "min_z",
                                  "size_x",   "size_y", "size_z", "symmetries_discrete",
                                  "symmetries_continuous"};

std::string TypeName(const nlohmann::json& value) { return value.type_name(); }

double ReadNumber(const nlohmann::json& value, const std::string& file, const std::string& key) {
  if (!value.is_number()) {
    throw InputError(file, key, "expected a number, got " + TypeName(value));
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(file, key, "expected a finite number");
  return number;
}

const nlohmann::json& Field(const nlohmann::json& object, const char* name,
                            const std::string& file, const std::string& prefix) {
  const auto found = object.find(name);
  if (found == object.end()) throw InputError(file, prefix + "." + name, "expected this field");
  return *found;
}

Eigen::Vector3d ReadVector3(const nlohmann::json& value, const std::string& file,
                            const std::string& key) {
  if (!value.is_array() || value.size() != 3) {
    throw InputError(file, key, "expected an array of 3 numbers");
  }
  Eigen::Vector3d vector;
  for (int k = 0; k < 3; ++k) {
    vector[k] = ReadNumber(value[k], file, key + "[" + std::to_string(k) + "]");
  }
  return vector;
}

int ParseObjectId(const std::string& key, const std::string& file) {
  const std::string field = "\"" + key + "\"";
  const std::optional<int> id = ParseDecimalId(key);
  if (!id) throw InputError(file, field, "expected an object id (a non-negative integer) as key");
  return *id;
}

ModelInfo ReadEntry(const nlohmann::json& entry, const std::string& file,
                    const std::string& prefix) {
  if (!entry.is_object()) throw InputError(file, prefix, "expected an object");
  for (const auto& item : entry.items()) {
    bool known = false;
    for (const char* name : kKnownKeys) known = known || item.key() == name;
    if (!known) {
      throw InputError(file, prefix + "." + item.key(),
                       "expected one of diameter, min_x, min_y, min_z, size_x, size_y, size_z, "
                       "symmetries_discrete, symmetries_continuous");
    }
  }
  ModelInfo info;
  info.file_diameter_mm = ReadNumber(Field(entry, "diameter", file, prefix), file, prefix + ".diameter");
  info.diameter = *info.file_diameter_mm / kMillimetresPerMetre;
  if (info.diameter < 0.0) throw InputError(file, prefix + ".diameter", "expected >= 0");
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string min_name = std::string("min_") + axes[k];
    const std::string size_name = std::string("size_") + axes[k];
    info.min[k] = ReadNumber(Field(entry, min_name.c_str(), file, prefix), file,
                             prefix + "." + min_name) /
                  kMillimetresPerMetre;
    info.size[k] = ReadNumber(Field(entry, size_name.c_str(), file, prefix), file,
                              prefix + "." + size_name) /
                   kMillimetresPerMetre;
    if (info.size[k] < 0.0) throw InputError(file, prefix + "." + size_name, "expected >= 0");
  }

  if (const auto found = entry.find("symmetries_discrete"); found != entry.end()) {
    const std::string key = prefix + ".symmetries_discrete";
    if (!found->is_array()) throw InputError(file, key, "expected an array of 4x4 matrices");
    for (size_t i = 0; i < found->size(); ++i) {
      const std::string item_key = key + "[" + std::to_string(i) + "]";
      const nlohmann::json& values = (*found)[i];
      if (!values.is_array() || values.size() != 16) {
        throw InputError(file, item_key, "expected 16 numbers (a row-major 4x4 matrix)");
      }
      Eigen::Matrix4d matrix;
      for (int k = 0; k < 16; ++k) {
        matrix(k / 4, k % 4) =
            ReadNumber(values[k], file, item_key + "[" + std::to_string(k) + "]");
      }
      if ((matrix.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() >
          kRotationFileTolerance) {
        throw InputError(file, item_key, "expected the last row 0 0 0 1");
      }
      const Rigid3d obj_from_obj(matrix.topLeftCorner<3, 3>(),
                                 matrix.topRightCorner<3, 1>() / kMillimetresPerMetre);
      if (!IsRotation(obj_from_obj.rotation, kRotationFileTolerance)) {
        throw InputError(file, item_key,
                         "expected an orthonormal rotation with determinant +1 (tolerance 1e-4) "
                         "in the upper-left 3x3");
      }
      info.symmetries_discrete.push_back(obj_from_obj);
    }
  }

  if (const auto found = entry.find("symmetries_continuous"); found != entry.end()) {
    const std::string key = prefix + ".symmetries_continuous";
    if (!found->is_array()) throw InputError(file, key, "expected an array of {axis, offset}");
    for (size_t i = 0; i < found->size(); ++i) {
      const std::string item_key = key + "[" + std::to_string(i) + "]";
      const nlohmann::json& item = (*found)[i];
      if (!item.is_object()) throw InputError(file, item_key, "expected {\"axis\", \"offset\"}");
      for (const auto& field : item.items()) {
        if (field.key() != "axis" && field.key() != "offset") {
          throw InputError(file, item_key + "." + field.key(), "expected only axis and offset");
        }
      }
      ContinuousSymmetry symmetry;
      symmetry.axis = ReadVector3(Field(item, "axis", file, item_key), file, item_key + ".axis");
      const double norm = symmetry.axis.norm();
      if (!(norm > 1e-9)) throw InputError(file, item_key + ".axis", "expected a non-zero axis");
      symmetry.axis /= norm;
      symmetry.offset = ReadVector3(Field(item, "offset", file, item_key), file,
                                    item_key + ".offset") /
                        kMillimetresPerMetre;
      info.symmetries_continuous.push_back(symmetry);
    }
  }
  return info;
}

}  // namespace

std::filesystem::path ModelPath(const std::filesystem::path& models_dir, int obj_id) {
  if (obj_id < 0) {
    throw InputError("", "obj_id", "expected a non-negative object id, got " + std::to_string(obj_id));
  }
  char name[32];
  std::snprintf(name, sizeof(name), "obj_%06d.ply", obj_id);
  return models_dir / name;
}

std::map<int, ModelInfo> ReadModelsInfo(const std::filesystem::path& models_dir) {
  const std::filesystem::path path = models_dir / "models_info.json";
  const std::string file = path.string();
  const nlohmann::json root = ReadJsonFile(path);
  if (!root.is_object()) {
    throw InputError(file, "", "expected an object keyed by object id, got " + TypeName(root));
  }
  std::map<int, ModelInfo> infos;
  for (const auto& item : root.items()) {
    const int obj_id = ParseObjectId(item.key(), file);
    if (infos.count(obj_id) != 0) {
      throw InputError(file, "\"" + item.key() + "\"", "expected each object id once");
    }
    infos[obj_id] = ReadEntry(item.value(), file, "\"" + item.key() + "\"");
  }
  return infos;
}

void WriteModelsInfo(const std::map<int, ModelInfo>& infos,
                     const std::filesystem::path& models_dir) {
  // ordered_json keeps ids in numeric order and each entry's keys in BOP's order.
  nlohmann::ordered_json root = nlohmann::ordered_json::object();
  for (const auto& [obj_id, info] : infos) {
    nlohmann::ordered_json entry;
    entry["diameter"] = info.diameter * kMillimetresPerMetre;
    entry["min_x"] = info.min.x() * kMillimetresPerMetre;
    entry["min_y"] = info.min.y() * kMillimetresPerMetre;
    entry["min_z"] = info.min.z() * kMillimetresPerMetre;
    entry["size_x"] = info.size.x() * kMillimetresPerMetre;
    entry["size_y"] = info.size.y() * kMillimetresPerMetre;
    entry["size_z"] = info.size.z() * kMillimetresPerMetre;
    if (!info.symmetries_discrete.empty()) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const Rigid3d& obj_from_obj : info.symmetries_discrete) {
        Eigen::Matrix4d matrix = obj_from_obj.ToMatrix();
        matrix.topRightCorner<3, 1>() *= kMillimetresPerMetre;
        nlohmann::ordered_json values = nlohmann::ordered_json::array();
        for (int k = 0; k < 16; ++k) values.push_back(matrix(k / 4, k % 4));
        list.push_back(values);
      }
      entry["symmetries_discrete"] = list;
    }
    if (!info.symmetries_continuous.empty()) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const ContinuousSymmetry& symmetry : info.symmetries_continuous) {
        const Eigen::Vector3d offset = symmetry.offset * kMillimetresPerMetre;
        list.push_back({{"axis", {symmetry.axis.x(), symmetry.axis.y(), symmetry.axis.z()}},
                        {"offset", {offset.x(), offset.y(), offset.z()}}});
      }
      entry["symmetries_continuous"] = list;
    }
    root[std::to_string(obj_id)] = entry;
  }
  WriteFileAtomically(models_dir / "models_info.json", root.dump(2) + "\n");
}

}  // namespace rrbench
