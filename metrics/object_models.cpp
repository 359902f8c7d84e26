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
    MeshLoadOptions load;
    load.scale_to_metres = 0.001;
    const Mesh mesh = LoadMesh(path, load);
    if (!(info->second.diameter > 0.0)) {
      throw InputError((models_dir / "models_info.json").string(), std::to_string(obj_id) + ".diameter", "a diameter > 0");
    }
    models.emplace(obj_id, ObjectModel{ModelPoints(SubsampleVertices(mesh.vertices, options.max_points, options.seed)),
                                       info->second.diameter});
  }
  return models;
}

}  // namespace rrbench::metrics
