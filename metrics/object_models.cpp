#include "metrics/object_models.h"

#include "dataset/bop/bop_models.h"
#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/surface_sampling.h"

namespace rrbench::metrics {

void ModelPointOptions::Check() const {
  if (max_points < 1) throw InputError("", "max model points", "at least 1");
}

std::map<int, ObjectModel> LoadObjectModels(const std::filesystem::path& models_dir, const std::set<int>& obj_ids,
                                            const ModelPointOptions& options) {
  options.Check();
  const std::map<int, ModelInfo> infos = ReadModelsInfo(models_dir);
  std::map<int, ObjectModel> models;
  for (int obj_id : obj_ids) {
    const auto info = infos.find(obj_id);
    if (info == infos.end()) {
      throw InputError((models_dir / "models_info.json").string(), std::to_string(obj_id), "an entry for this obj_id");
    }
    const std::filesystem::path path = ModelPath(models_dir, obj_id);
    MeshLoadOptions as_stored;  // millimetres, each vertex exactly as the PLY holds it
    as_stored.scale_to_metres = 1.0;
    const Mesh mesh = LoadMesh(path, as_stored);
    if (!(info->second.diameter > 0.0)) {
      throw InputError((models_dir / "models_info.json").string(), std::to_string(obj_id) + ".diameter", "a diameter > 0");
    }
    const std::vector<Eigen::Vector3d> points_mm = SubsampleVertices(mesh.vertices, options.max_points, options.seed);
    std::vector<Eigen::Vector3d> points;
    points.reserve(points_mm.size());
    for (const Eigen::Vector3d& point : points_mm) points.push_back(point * 0.001);  // as LoadMesh scales
    const double diameter_mm = info->second.file_diameter_mm ? *info->second.file_diameter_mm : 1000.0 * info->second.diameter;
    models.emplace(obj_id, ObjectModel{ModelPoints(std::move(points)), info->second.diameter, ModelPoints(points_mm),
                                       diameter_mm});
  }
  return models;
}

}  // namespace rrbench::metrics
