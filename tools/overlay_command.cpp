// rrbench overlay: a method's estimated poses drawn on the frames of every episode.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "dataset/render/embree_scene.h"
#include "dataset/render/renderer.h"
#include "metrics/results_loading.h"
#include "tools/benchmark_source.h"
#include "tools/command.h"
#include "tools/progress_bar.h"

namespace rrbench::tools {
namespace {

namespace fs = std::filesystem;

struct OverlayOptions {
  std::string bench, results, out;
  int every = 1;        ///< draw every k-th image of an episode (the first and last always)
  int sheet_tiles = 12;  ///< tiles of the contact sheet
  int sheet_tile_width = 320;
  int max_episodes = 0;  ///< 0 = all
};

const cv::Scalar kEstimateColour(60, 220, 60);   // BGR green
const cv::Scalar kTruthColour(255, 160, 40);     // BGR light blue
const cv::Scalar kLostColour(40, 40, 230);       // BGR red

void WritePng(const cv::Mat& image, const fs::path& path) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError(path.string(), "", "an image OpenCV can encode as PNG");
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

/// The silhouette contour of the mesh at `cam_from_obj` (rendered alone) and its model box.
void DrawPose(cv::Mat& image, const Renderer& renderer, int mesh_index, const ModelInfo& info,
              const Rigid3d& cam_from_obj, const Intrinsics& intrinsics, const cv::Scalar& colour, int thickness) {
  const cv::Mat depth = renderer.RenderObjectDepth(mesh_index, cam_from_obj, intrinsics);
  cv::Mat mask = depth > 0.0f;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(image, contours, -1, colour, thickness, cv::LINE_AA);
  // The model's axis-aligned box (models_info.json min_*, size_*), its 12 edges.
  std::vector<cv::Point2d> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner = info.min + Eigen::Vector3d(k & 1 ? info.size.x() : 0.0, k & 2 ? info.size.y() : 0.0,
                                                              k & 4 ? info.size.z() : 0.0);
    const Eigen::Vector3d point_in_cam = cam_from_obj * corner;
    if (point_in_cam.z() <= 1e-3) return;  // behind the camera: no box
    const Eigen::Vector2d pixel = intrinsics.Project(point_in_cam);
    corners.emplace_back(pixel.x(), pixel.y());
  }
  for (int a = 0; a < 8; ++a) {
    for (int bit : {1, 2, 4}) {
      const int b = a | bit;
      if (b == a) continue;
      cv::line(image, corners[a], corners[b], colour, 1, cv::LINE_AA);
    }
  }
}

void DrawLabel(cv::Mat& image, const std::string& text, int line, const cv::Scalar& colour) {
  const double scale = std::max(0.4, image.cols / 1100.0);
  const int height = static_cast<int>(24 * scale) + 4;
  const cv::Point origin(6, 6 + height * (line + 1) - 6);
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

cv::Mat ContactSheet(const std::vector<cv::Mat>& tiles, int tile_width) {
  if (tiles.empty()) return {};
  const int columns = std::min<int>(4, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int tile_height = tiles[0].rows * tile_width / tiles[0].cols;
  cv::Mat sheet(rows * tile_height, columns * tile_width, CV_8UC3, cv::Scalar(30, 30, 30));
  for (size_t i = 0; i < tiles.size(); ++i) {
    cv::Mat tile;
    cv::resize(tiles[i], tile, cv::Size(tile_width, tile_height), 0, 0, cv::INTER_AREA);
    tile.copyTo(sheet(cv::Rect(static_cast<int>(i % columns) * tile_width, static_cast<int>(i / columns) * tile_height,
                               tile_width, tile_height)));
  }
  return sheet;
}

int RunOverlay(const OverlayOptions& options) {
  const fs::path out = options.out;
  EnsureWritableFolder(out);
  const BenchmarkSource source = OpenDerivingBenchmark(options.bench, out / "derived");
  const BenchmarkInfo info = ReadBenchmarkInfo(source.annotation_dir);
  const metrics::MethodResults loaded = metrics::LoadResults(options.results);
  // Results by (scene, obj, image); a result with an episode_id is kept under its episode too.
  std::map<std::tuple<int, int, int>, const FrameResult*> by_image;
  std::map<std::tuple<int, int, int>, const FrameResult*> by_episode;
  for (const FrameResult& result : loaded.results) {
    by_image[{result.scene_id, result.obj_id, result.im_id}] = &result;
    if (result.episode_id >= 0) by_episode[{result.scene_id, result.episode_id, result.im_id}] = &result;
  }
  const fs::path models_dir = source.data_dir / "models";
  const std::map<int, ModelInfo> model_infos = ReadModelsInfo(models_dir);
  EmbreeScene embree;
  std::map<int, int> mesh_of_obj;
  const Renderer renderer(embree, RendererOptions{1});

  struct Job {
    std::string family;
    int scene_id;
    EpisodeInfo episode;
  };
  std::vector<Job> jobs;
  int64_t frames_total = 0;
  for (const FamilyInfo& family : info.families) {
    for (int scene_id : family.scene_ids) {
      const SceneEpisodes episodes = ReadSceneEpisodes(source.annotation_dir / family.name / BopIdName(scene_id));
      for (const EpisodeInfo& episode : episodes.episodes) {
        if (options.max_episodes > 0 && static_cast<int>(jobs.size()) >= options.max_episodes) break;
        jobs.push_back({family.name, scene_id, episode});
        frames_total += (episode.last_image - episode.first_image) / options.every + 1;
      }
    }
  }
  for (const Job& job : jobs) {
    const int obj_id = job.episode.obj_id;
    if (mesh_of_obj.count(obj_id)) continue;
    if (!model_infos.count(obj_id)) {
      throw InputError((models_dir / "models_info.json").string(), std::to_string(obj_id), "an entry for every tracked object");
    }
    MeshLoadOptions load;
    load.scale_to_metres = 0.001;  // BOP models are in millimetres
    mesh_of_obj[obj_id] = embree.AddMesh(LoadMesh(ModelPath(models_dir, obj_id), load), ModelPath(models_dir, obj_id).string());
  }

  ProgressBar bar("overlay " + loaded.method);
  int64_t frames_done = 0;
  for (const Job& job : jobs) {
    const fs::path scene_dir = source.data_dir / job.family / BopIdName(job.scene_id);
    const BopScene scene = ReadBopScene(scene_dir);
    const EpisodeInfo& episode = job.episode;
    char folder[64];
    std::snprintf(folder, sizeof(folder), "scene%06d_obj%06d_episode%d", job.scene_id, episode.obj_id, episode.episode_id);
    const fs::path episode_out = out / job.family / folder;
    const ModelInfo& model = model_infos.at(episode.obj_id);
    const int mesh_index = mesh_of_obj.at(episode.obj_id);
    std::vector<int> images;
    for (int image_id = episode.first_image; image_id <= episode.last_image; ++image_id) {
      if (!scene.cameras.count(image_id)) continue;
      if ((image_id - episode.first_image) % options.every == 0 || image_id == episode.last_image) images.push_back(image_id);
    }
    std::vector<cv::Mat> drawn;
    for (int image_id : images) {
      const CameraInfo& camera = scene.cameras.at(image_id);
      cv::Mat image = ReadRgb(scene_dir, image_id, &camera.intrinsics);
      const auto gt = scene.gt.find(image_id);
      if (gt != scene.gt.end() && episode.gt_index < static_cast<int>(gt->second.size())) {
        DrawPose(image, renderer, mesh_index, model, gt->second[episode.gt_index].cam_from_obj, camera.intrinsics,
                 kTruthColour, 1);
      }
      auto found = by_episode.find({job.scene_id, episode.episode_id, image_id});
      const FrameResult* result = found != by_episode.end() ? found->second : nullptr;
      if (result == nullptr) {
        const auto any = by_image.find({job.scene_id, episode.obj_id, image_id});
        if (any != by_image.end() && any->second->episode_id < 0) result = any->second;
      }
      std::string state = result == nullptr ? "no result" : (result->state.empty() ? "-" : result->state);
      if (result != nullptr && result->cam_from_obj) {
        DrawPose(image, renderer, mesh_index, model, *result->cam_from_obj, camera.intrinsics, kEstimateColour, 2);
      } else if (result != nullptr) {
        state += " (no pose)";
      }
      char line[160];
      std::snprintf(line, sizeof(line), "%s  scene %d  image %d  obj %d", loaded.method.c_str(), job.scene_id, image_id,
                    episode.obj_id);
      DrawLabel(image, line, 0, cv::Scalar(255, 255, 255));
      if (result != nullptr) {
        std::snprintf(line, sizeof(line), "state %s  score %.2f", state.c_str(), result->score);
      } else {
        std::snprintf(line, sizeof(line), "state %s", state.c_str());
      }
      const bool lost = state.rfind("lost", 0) == 0 || state.rfind("recovering", 0) == 0 || result == nullptr ||
                        !result->cam_from_obj;
      DrawLabel(image, line, 1, lost ? kLostColour : kEstimateColour);
      DrawLabel(image, "green: estimate   blue: ground truth", 2, cv::Scalar(220, 220, 220));
      WritePng(image, episode_out / (BopIdName(image_id) + ".png"));
      drawn.push_back(image);
      ++frames_done;
      bar.Update(frames_done, frames_total, std::to_string(jobs.size()) + " episodes");
      // Keep only what the contact sheet needs in memory.
      if (static_cast<int>(drawn.size()) > 4 * options.sheet_tiles) {
        std::vector<cv::Mat> thinned;
        for (size_t i = 0; i < drawn.size(); i += 2) thinned.push_back(drawn[i]);
        drawn.swap(thinned);
      }
    }
    std::vector<cv::Mat> tiles;
    const int count = std::min<int>(options.sheet_tiles, static_cast<int>(drawn.size()));
    for (int k = 0; k < count; ++k) {
      const size_t index = count == 1 ? 0 : static_cast<size_t>(k) * (drawn.size() - 1) / (count - 1);
      tiles.push_back(drawn[index]);
    }
    if (!tiles.empty()) WritePng(ContactSheet(tiles, options.sheet_tile_width), episode_out / "contact_sheet.png");
  }
  bar.Finish();
  std::cerr << "rrbench: drew " << frames_done << " frames of " << jobs.size() << " episodes into " << out.string()
            << "\n";
  return 0;
}

}  // namespace

void AddOverlayCommand(CLI::App& app, Action& run) {
  auto options = std::make_shared<OverlayOptions>();
  CLI::App* command = app.add_subcommand(
      "overlay", "Draw a method's estimated poses (and the ground truth) on the frames of every episode");
  command->add_option("--bench", options->bench,
                      "benchmark folder, or a plain BOP dataset or split folder (episodes derived into OUT/derived)")
      ->required();
  command->add_option("--results", options->results,
                      "results as rrbench eval reads them: our JSONL, a BOP CSV, a folder holding one, or "
                      "FoundationPose ob_in_cam folders")
      ->required();
  command->add_option("--out", options->out, "folder for the PNGs")->required();
  command->add_option("--every", options->every, "draw every k-th image of an episode (first and last always)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--sheet-tiles", options->sheet_tiles, "frames on each episode's contact sheet")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_option("--sheet-tile-width", options->sheet_tile_width, "contact-sheet tile width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(32, 4096));
  command->add_option("--max-episodes", options->max_episodes, "draw only the first N episodes (0 = all)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command->footer(
      "Writes OUT/<family>/scene<S>_obj<O>_episode<E>/NNNNNN.png: the frame with the estimate's\n"
      "silhouette contour (rendered from the model) and 3D model box in green, the ground truth's in\n"
      "blue where it exists, and the method, image, tracker state and score written on it; and\n"
      "contact_sheet.png, evenly spaced frames of the episode. Files are written atomically.\n"
      "Example:\n"
      "  rrbench overlay --bench out/mini --results out/track/rrtrack/results.jsonl --out out/overlay/rrtrack --every 5");
  command->callback([&run, options] {
    run = [options] { return RunOverlay(*options); };
  });
}

}  // namespace rrbench::tools
