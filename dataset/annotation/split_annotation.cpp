#include "dataset/annotation/split_annotation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "dataset/annotation/scene_annotation.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "dataset/render/embree_scene.h"
#include "dataset/render/renderer.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

// A BOP scene folder: six digits, scene_camera.json and scene_gt.json.
bool IsSceneFolder(const fs::path& path, int& scene_id) {
  const std::string name = path.filename().string();
  if (name.size() != 6 || name.find_first_not_of("0123456789") != std::string::npos) return false;
  std::error_code error;
  if (!fs::is_regular_file(path / "scene_gt.json", error) || !fs::is_regular_file(path / "scene_camera.json", error)) {
    return false;
  }
  scene_id = std::stoi(name);
  return true;
}

std::vector<int> SceneIds(const fs::path& split_dir) {
  std::vector<int> ids;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(split_dir, error)) {
    int scene_id = 0;
    if (entry.is_directory(error) && IsSceneFolder(entry.path(), scene_id)) ids.push_back(scene_id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

fs::path Normalised(const fs::path& path) {
  fs::path normal = fs::absolute(path).lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();
  return normal;
}

/// One instance of one image as rendered from the ground truth and checked against the depth.
struct RenderedInstance {
  GtInfo info;  ///< with extra px_count_in_image
  cv::Mat mask_visib;
};

/// The ground-truth objects of one scene in an Embree scene, instance k for gt index k.
class SceneRendering {
 public:
  SceneRendering(const BopScene& scene, const fs::path& models_dir, std::map<int, Mesh>& meshes,
                 const SplitAnnotationOptions& options)
      : embree_(EmbreeSceneOptions{options.render_threads, true}), options_(options) {
    std::map<int, int> mesh_of_obj;
    size_t instances = 0;
    for (const auto& [image_id, poses] : scene.gt) instances = std::max(instances, poses.size());
    for (size_t k = 0; k < instances; ++k) {
      int obj_id = 0;
      for (const auto& [image_id, poses] : scene.gt) {
        if (k < poses.size()) {
          obj_id = poses[k].obj_id;
          break;
        }
      }
      if (!mesh_of_obj.count(obj_id)) {
        if (!meshes.count(obj_id)) {
          MeshLoadOptions load;
          load.scale_to_metres = 0.001;  // BOP models are in millimetres
          meshes.emplace(obj_id, LoadMesh(ModelPath(models_dir, obj_id), load));
        }
        mesh_of_obj[obj_id] = embree_.AddMesh(meshes.at(obj_id), ModelPath(models_dir, obj_id).string());
      }
      embree_.AddInstance(mesh_of_obj.at(obj_id), obj_id);
    }
    renderer_ = std::make_unique<Renderer>(embree_, RendererOptions{options.render_threads});
  }

  /// Every instance of `image_id`: the renderer's masks and GtInfo, then bop_toolkit's test
  /// against the measured depth (when the scene has a depth image): an object pixel is occluded
  /// where the measured distance is shorter by more than visibility_delta_m.
  std::vector<RenderedInstance> Render(const fs::path& scene_dir, const BopScene& scene, int image_id,
                                       bool& depth_checked) {
    const std::vector<GtPose>& poses = scene.gt.at(image_id);
    const CameraInfo& camera = scene.cameras.at(image_id);
    for (int k = 0; k < embree_.instance_count(); ++k) {
      const bool present = k < static_cast<int>(poses.size());
      embree_.SetVisible(k, present);
      if (present) embree_.SetPose(k, poses[k].cam_from_obj);
    }
    embree_.Commit();
    RenderOptions render;
    render.color = false;
    render.shadows = false;
    render.visibility_delta_m = options_.visibility_delta_m;
    const Intrinsics& intrinsics = camera.intrinsics;
    const RenderOutput output = renderer_->Render(intrinsics, Lighting{}, render);
    std::error_code error;
    cv::Mat measured;
    if (fs::exists(BopImagePath(scene_dir, "depth", image_id), error) ||
        fs::exists(BopImagePath(scene_dir, "depth", image_id, -1, ".exr"), error)) {
      measured = ReadDepth(scene_dir, image_id, camera.depth_scale, &intrinsics);
      depth_checked = true;
    }
    std::vector<RenderedInstance> instances(poses.size());
    for (RenderedInstance& instance : instances) {
      instance.mask_visib = cv::Mat(intrinsics.height, intrinsics.width, CV_8U, cv::Scalar(0));
      instance.info.extra["px_count_in_image"] = 0;
    }
    for (const ObjectRender& object : output.objects) {
      if (object.instance >= static_cast<int>(poses.size())) continue;
      RenderedInstance& instance = instances[object.instance];
      instance.info = object.info;
      instance.mask_visib = object.mask_visib.clone();
      instance.info.extra["px_count_in_image"] = object.px_count_in_image;
      if (measured.empty()) continue;
      int visib = 0, valid = 0;
      int min_x = intrinsics.width, min_y = intrinsics.height, max_x = -1, max_y = -1;
      for (int r = 0; r < intrinsics.height; ++r) {
        const uint8_t* amodal = object.mask.ptr<uint8_t>(r);
        uint8_t* visible = instance.mask_visib.ptr<uint8_t>(r);
        const float* depth_rendered = output.depth.ptr<float>(r);
        const float* depth_measured = measured.ptr<float>(r);
        for (int c = 0; c < intrinsics.width; ++c) {
          if (amodal[c] && depth_measured[c] > 0.0f) ++valid;
          if (!visible[c]) continue;
          if (depth_measured[c] > 0.0f) {
            const double x = (c - intrinsics.cx) / intrinsics.fx, y = (r - intrinsics.cy) / intrinsics.fy;
            const double difference =
                (static_cast<double>(depth_rendered[c]) - depth_measured[c]) * std::sqrt(1.0 + x * x + y * y);
            if (difference > options_.visibility_delta_m) {
              visible[c] = 0;
              continue;
            }
          }
          ++visib;
          min_x = std::min(min_x, c);
          min_y = std::min(min_y, r);
          max_x = std::max(max_x, c);
          max_y = std::max(max_y, r);
        }
      }
      GtInfo& info = instance.info;
      info.px_count_valid = valid;
      info.px_count_visib = visib;
      info.visib_fract = info.px_count_all > 0 ? static_cast<double>(visib) / info.px_count_all : 0.0;
      if (visib > 0) {
        info.bbox_visib = {min_x, min_y, max_x - min_x, max_y - min_y};  // bop_toolkit calc_2d_bbox
      } else {
        info.bbox_visib = {-1, -1, -1, -1};
        info.bbox_obj = {-1, -1, -1, -1};
      }
    }
    return instances;
  }

 private:
  EmbreeScene embree_;
  const SplitAnnotationOptions& options_;
  std::unique_ptr<Renderer> renderer_;
};

bool NeedsRendering(const BopScene& scene, int image_id) {
  const auto info = scene.gt_info.find(image_id);
  if (info == scene.gt_info.end()) return true;
  for (const GtInfo& entry : info->second) {
    if (!entry.extra.contains("px_count_in_image")) return true;
  }
  return false;
}

nlohmann::ordered_json RulesJson(const SplitAnnotationOptions& options) {
  const EventAnnotationOptions& events = options.events;
  return {{"lost_below", events.lost_below},
          {"visible_above", events.visible_above},
          {"min_pixels", events.min_pixels},
          {"min_lost_frames", events.min_lost_frames},
          {"well_visible_above", events.well_visible_above},
          {"well_visible_pixels", events.well_visible_pixels},
          {"well_visible_frames", events.well_visible_frames},
          {"out_of_view_share", events.out_of_view_share},
          {"frames_after_reappear", events.frames_after_reappear},
          {"visibility_delta_m", options.visibility_delta_m}};
}

}  // namespace

void SplitAnnotationOptions::Check(const std::string& source) const {
  events.Check(source);
  if (!(visibility_delta_m >= 0.0 && std::isfinite(visibility_delta_m))) {
    throw InputError(source, "visibility_delta_m", "expected a finite distance >= 0 in metres");
  }
  if (render_threads < 0) throw InputError(source, "render_threads", "expected a thread count >= 0");
}

BopSplitLayout FindBopSplits(const fs::path& path) {
  const fs::path folder = Normalised(path);
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw InputError(path.string(), "", "expected a benchmark folder (benchmark.json) or a BOP dataset or split folder");
  }
  BopSplitLayout layout;
  if (!SceneIds(folder).empty()) {
    layout.root = folder.parent_path();
    layout.splits = {folder.filename().string()};
  } else {
    layout.root = folder;
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
      if (entry.is_directory(error) && !SceneIds(entry.path()).empty()) names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    layout.splits = names;
  }
  if (layout.splits.empty()) {
    throw InputError(path.string(), "",
                     "expected a benchmark folder (benchmark.json) or a BOP dataset or split folder (scene folders "
                     "NNNNNN with scene_camera.json and scene_gt.json)");
  }
  if (!fs::is_regular_file(layout.root / "models" / "models_info.json", error)) {
    throw InputError((layout.root / "models" / "models_info.json").string(), "",
                     "expected the BOP dataset's models (models/models_info.json beside the split folders)");
  }
  std::map<int, std::string> split_of_scene;
  for (const std::string& split : layout.splits) {
    for (int scene_id : SceneIds(layout.root / split)) {
      const auto [it, inserted] = split_of_scene.emplace(scene_id, split);
      if (!inserted) {
        throw InputError((layout.root / split / BopIdName(scene_id)).string(), "",
                         "scene ids unique across the splits tracked together (also in split " + it->second +
                             "): pass one split folder as --bench");
      }
    }
  }
  return layout;
}

BenchmarkInfo DeriveSplitAnnotation(const BopSplitLayout& layout, const fs::path& annotation_dir,
                                    const SplitAnnotationOptions& options) {
  options.Check("annotation options");
  const fs::path models_dir = layout.root / "models";
  const std::map<int, ModelInfo> model_infos = ReadModelsInfo(models_dir);

  struct SceneWork {
    std::string split;
    int scene_id = 0;
    fs::path scene_dir;
    BopScene scene;
  };
  std::vector<SceneWork> scenes;
  int to_render = 0;
  for (const std::string& split : layout.splits) {
    for (int scene_id : SceneIds(layout.root / split)) {
      SceneWork work{split, scene_id, layout.root / split / BopIdName(scene_id), {}};
      work.scene = ReadBopScene(work.scene_dir);
      for (const auto& [image_id, poses] : work.scene.gt) {
        for (size_t k = 0; k < poses.size(); ++k) {
          if (!model_infos.count(poses[k].obj_id)) {
            throw InputError((models_dir / "models_info.json").string(), std::to_string(poses[k].obj_id),
                             "an entry for every object of " + (work.scene_dir / "scene_gt.json").string());
          }
        }
        if (NeedsRendering(work.scene, image_id)) ++to_render;
      }
      scenes.push_back(std::move(work));
    }
  }

  BenchmarkInfo info;
  info.preset = layout.root.filename().string();
  std::map<int, Mesh> meshes;
  int rendered = 0, next_episode = 0, next_event = 0;
  nlohmann::ordered_json scene_records = nlohmann::ordered_json::array();
  for (SceneWork& work : scenes) {
    BopScene& scene = work.scene;
    const fs::path out_scene = annotation_dir / work.split / BopIdName(work.scene_id);
    std::unique_ptr<SceneRendering> rendering;
    auto renderer = [&]() -> SceneRendering& {
      if (!rendering) rendering = std::make_unique<SceneRendering>(scene, models_dir, meshes, options);
      return *rendering;
    };
    int images_read = 0, images_rendered = 0, in_image_rendered = 0;
    bool depth_checked = false;
    for (const auto& [image_id, poses] : scene.gt) {
      if (!NeedsRendering(scene, image_id)) {
        ++images_read;
        continue;
      }
      const std::vector<RenderedInstance> instances = renderer().Render(work.scene_dir, scene, image_id, depth_checked);
      const auto existing = scene.gt_info.find(image_id);
      if (existing == scene.gt_info.end()) {
        std::vector<GtInfo>& entries = scene.gt_info[image_id];
        for (const RenderedInstance& instance : instances) entries.push_back(instance.info);
        ++images_rendered;
      } else {
        for (size_t k = 0; k < instances.size(); ++k) {
          existing->second[k].extra["px_count_in_image"] = instances[k].info.extra["px_count_in_image"];
        }
        ++in_image_rendered;
      }
      ++rendered;
      if (options.progress) options.progress(rendered, to_render);
    }
    const SceneEpisodes episodes =
        AnnotateScene(scene, options.events, next_episode, next_event, (work.scene_dir / "scene_gt.json").string());
    int masks_copied = 0, masks_rendered = 0;
    for (const EpisodeInfo& episode : episodes.episodes) {
      std::error_code error;
      const fs::path source = BopImagePath(work.scene_dir, "mask_visib", episode.first_image, episode.gt_index);
      if (fs::exists(source, error)) {
        const cv::Mat mask = ReadMask(work.scene_dir, episode.first_image, episode.gt_index, true,
                                      &scene.cameras.at(episode.first_image).intrinsics);
        WriteMask(out_scene, episode.first_image, episode.gt_index, true, mask);
        ++masks_copied;
      } else {
        bool checked = false;
        const std::vector<RenderedInstance> instances =
            renderer().Render(work.scene_dir, scene, episode.first_image, checked);
        WriteMask(out_scene, episode.first_image, episode.gt_index, true, instances.at(episode.gt_index).mask_visib);
        ++masks_rendered;
      }
    }
    WriteGtInfoJson(scene.gt_info, out_scene / "scene_gt_info.json");
    WriteSceneEpisodes(episodes, out_scene);

    FamilyInfo* family = info.families.empty() || info.families.back().name != work.split ? nullptr : &info.families.back();
    if (family == nullptr) {
      info.families.push_back(FamilyInfo{});
      family = &info.families.back();
      family->name = work.split;
    }
    family->scene_ids.push_back(work.scene_id);
    ++family->videos;
    family->episodes += static_cast<int>(episodes.episodes.size());
    family->events += static_cast<int>(episodes.events.size());
    for (const EpisodeInfo& episode : episodes.episodes) {
      if (std::find(family->obj_ids.begin(), family->obj_ids.end(), episode.obj_id) == family->obj_ids.end()) {
        family->obj_ids.push_back(episode.obj_id);
      }
      if (!info.objects.count(episode.obj_id)) {
        char name[16];
        std::snprintf(name, sizeof(name), "obj_%06d", episode.obj_id);
        info.objects[episode.obj_id] = ObjectInfo{name, work.split};
      }
    }
    std::sort(family->obj_ids.begin(), family->obj_ids.end());
    scene_records.push_back({{"family", work.split},
                             {"scene_id", work.scene_id},
                             {"images", scene.gt.size()},
                             {"gt_info_read", images_read},
                             {"gt_info_rendered", images_rendered},
                             {"px_count_in_image_rendered", in_image_rendered},
                             {"depth_checked", depth_checked},
                             {"masks_copied", masks_copied},
                             {"masks_rendered", masks_rendered},
                             {"episodes", episodes.episodes.size()},
                             {"events", episodes.events.size()}});
  }
  nlohmann::ordered_json splits = layout.splits;
  info.extra["derived"] = nlohmann::json(nlohmann::ordered_json{{"source", layout.root.string()},
                                                                {"splits", splits},
                                                                {"rules", RulesJson(options)},
                                                                {"scenes", scene_records}});
  WriteBenchmarkInfo(info, annotation_dir);
  return info;
}

BenchmarkSource OpenBenchmark(const fs::path& bench, const fs::path& derived_dir, const SplitAnnotationOptions& options) {
  std::error_code error;
  if (fs::is_regular_file(bench / "benchmark.json", error)) return BenchmarkSource{bench, bench, false};
  const BopSplitLayout layout = FindBopSplits(bench);
  DeriveSplitAnnotation(layout, derived_dir, options);
  return BenchmarkSource{layout.root, derived_dir, true};
}

}  // namespace rrbench
