// rrbench track: runs one tracker over every episode of a benchmark.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <thread>
#include <tuple>

#include "dataset/core/atomic_file.h"
#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/mesh_io.h"
#include "dataset/bop/results_io.h"
#include "tools/benchmark_source.h"
#include "tools/command.h"
#include "tools/progress_bar.h"
#include "tools/track_runner.h"
#include "tracker/factory/tracker_factory.h"

namespace rrbench::tools {
namespace {

using Clock = std::chrono::steady_clock;

struct EpisodeJob {
  std::filesystem::path scene_dir;
  std::filesystem::path annotation_scene_dir;  ///< where the first-frame visible mask is
  int scene_id = 0;
  EpisodeInfo episode;
  int frames = 0;
};

std::string ObjectName(int obj_id) {
  char name[16];
  std::snprintf(name, sizeof(name), "obj_%06d", obj_id);
  return name;
}

/// The results part of one episode in a sharded run: OUT/episodes/<scene_id>_<episode_id>.jsonl
/// (and .csv beside it, the BOP rows without their header).
std::filesystem::path EpisodePartPath(const std::filesystem::path& out, const EpisodeJob& job) {
  char name[40];
  std::snprintf(name, sizeof(name), "%06d_%06d.jsonl", job.scene_id, job.episode.episode_id);
  return out / "episodes" / name;
}

/// Writes one episode's part: the CSV rows first, then the JSONL, whose presence marks the part
/// complete (both atomic, so a killed shard leaves no part that looks complete).
void WriteEpisodePart(const std::vector<FrameResult>& results, const std::filesystem::path& jsonl) {
  std::filesystem::path csv = jsonl;
  csv.replace_extension(".csv");
  const std::filesystem::path staging = TemporarySiblingPath(csv);
  WriteBopResultsCsv(results, staging);
  std::string rows = ReadFileToString(staging);
  std::filesystem::remove(staging);
  rows.erase(0, rows.find('\n') + 1);  // the header, written once by the merge
  WriteFileAtomically(csv, rows);
  WriteResultsJsonl(results, jsonl);
}

/// Checks (or records) that the parts in OUT/episodes belong to this tracker config and
/// benchmark, so that shards of different runs never mix in one folder.
void ClaimEpisodeParts(const std::filesystem::path& out, const nlohmann::json& identity) {
  const std::filesystem::path path = out / "episodes" / "tracker.json";
  if (std::filesystem::exists(path)) {
    if (ReadJsonFile(path) != identity) {
      throw InputError(path.string(), "", "the tracker config and benchmark of this run, as every shard's (another run's "
                                          "shards are here: use another --out)");
    }
    return;
  }
  WriteJsonFile(identity, path);
}

/// Tracks one episode; the tracker sees the ground truth of the first frame only.
std::vector<FrameResult> TrackEpisode(const EpisodeJob& job, const ObjectModel& object,
                                      const TrackerFactory& factory, std::atomic<int64_t>& frames_done) {
  const BopScene scene = ReadBopScene(job.scene_dir);
  const EpisodeInfo& episode = job.episode;
  const std::string where = (job.scene_dir / "scene_gt.json").string();
  const auto gt = scene.gt.find(episode.first_image);
  if (gt == scene.gt.end() || episode.gt_index >= static_cast<int>(gt->second.size())) {
    throw InputError(where, std::to_string(episode.first_image), "a ground-truth pose for the episode's first image");
  }
  TrackerInit init;
  init.frame = ReadFrame(job.scene_dir, scene, episode.first_image);
  init.cam_from_obj = gt->second[episode.gt_index].cam_from_obj;
  init.visible_mask =
      ReadMask(job.annotation_scene_dir, episode.first_image, episode.gt_index, true, &init.frame.intrinsics);

  std::vector<FrameResult> results;
  const Clock::time_point start = Clock::now();
  std::unique_ptr<Tracker> tracker = factory.Make(object, init);
  FrameResult first;
  first.scene_id = job.scene_id;
  first.im_id = episode.first_image;
  first.obj_id = episode.obj_id;
  first.episode_id = episode.episode_id;
  first.cam_from_obj = init.cam_from_obj;
  first.score = 1.0;
  first.state = "initialised";
  first.time_s = std::chrono::duration<double>(Clock::now() - start).count();
  results.push_back(first);
  ++frames_done;
  for (const auto& [image_id, camera] : scene.cameras) {
    if (image_id <= episode.first_image || image_id > episode.last_image) continue;
    const Frame frame = ReadFrame(job.scene_dir, scene, image_id);
    const Clock::time_point frame_start = Clock::now();
    TrackResult tracked = tracker->Track(frame);
    FrameResult result;
    result.time_s = std::chrono::duration<double>(Clock::now() - frame_start).count();
    result.scene_id = job.scene_id;
    result.im_id = image_id;
    result.obj_id = episode.obj_id;
    result.episode_id = episode.episode_id;
    result.cam_from_obj = tracked.cam_from_obj;
    result.score = tracked.score;
    result.state = TrackStateName(tracked.state);
    result.module_ms = std::move(tracked.module_ms);
    result.signals = std::move(tracked.signals);
    results.push_back(std::move(result));
    ++frames_done;
  }
  return results;
}

/// Runs OpenCV on the calling thread while it lives. A tracker runs on one thread so that its
/// FPS is honest; OpenCV's own worker pool would add threads behind it, and it made RRTrack's
/// results depend on how parallel episodes were scheduled (the low bits of a pose, then whole
/// tracks).
class SingleThreadedOpenCv {
 public:
  SingleThreadedOpenCv() : previous_(cv::getNumThreads()) { cv::setNumThreads(1); }
  ~SingleThreadedOpenCv() { cv::setNumThreads(previous_); }
  SingleThreadedOpenCv(const SingleThreadedOpenCv&) = delete;
  SingleThreadedOpenCv& operator=(const SingleThreadedOpenCv&) = delete;

 private:
  int previous_;
};

/// OUT/config.json: the resolved tracker config and what the run covered.
/// `annotation` is where episodes and first-frame masks came from: the bench itself, or the
/// annotation derived from a plain BOP split.
void WriteTrackConfig(const std::filesystem::path& out, const TrackerFactory& factory, const BenchmarkSource& source,
                      int jobs, size_t episodes, size_t frames) {
  WriteJsonFile({{"tracker", factory.resolved_config()},
                 {"bench", std::filesystem::absolute(source.data_dir).string()},
                 {"annotation", std::filesystem::absolute(source.annotation_dir).string()},
                 {"jobs", jobs},
                 {"episodes", episodes},
                 {"frames", frames}},
                out / "config.json");
}

/// `rrbench track --merge`: the parts of every episode, in the results' order, joined into the
/// files one unsharded run writes. Parts are joined as text, so no number is re-read and
/// re-printed.
TrackSummary MergeEpisodeParts(const TrackOptions& options, const std::vector<EpisodeJob>& jobs,
                               const TrackerFactory& factory, const BenchmarkSource& source) {
  const std::filesystem::path out = options.out;
  std::vector<std::string> missing;
  for (const EpisodeJob& job : jobs) {
    if (!std::filesystem::exists(EpisodePartPath(out, job))) missing.push_back(EpisodePartPath(out, job).stem().string());
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    throw InputError((out / "episodes").string(), "--merge",
                     "a part of every episode, written by its shard (" + std::to_string(missing.size()) + " of " +
                         std::to_string(jobs.size()) + " missing: " + list + "; rerun their shards)");
  }
  std::string jsonl, csv = "scene_id,im_id,obj_id,score,R,t,time\n";
  size_t frames = 0;
  double tracked_seconds = 0.0;
  int64_t tracked_frames = 0;
  for (const EpisodeJob& job : jobs) {
    const std::filesystem::path part = EpisodePartPath(out, job);
    jsonl += ReadFileToString(part);
    std::filesystem::path rows = part;
    csv += ReadFileToString(rows.replace_extension(".csv"));
    for (const FrameResult& result : ReadResultsJsonl(part)) {
      ++frames;
      if (result.state != "initialised") {
        tracked_seconds += result.time_s;
        ++tracked_frames;
      }
    }
  }
  WriteFileAtomically(out / "results.jsonl", jsonl);
  WriteFileAtomically(out / "results_bop.csv", csv);
  WriteTrackConfig(out, factory, source, options.jobs, jobs.size(), frames);
  TrackSummary summary;
  summary.episodes = static_cast<int>(jobs.size());
  summary.frames = static_cast<int64_t>(frames);
  summary.fps = tracked_seconds > 0.0 ? tracked_frames / tracked_seconds : 0.0;
  summary.results_path = out / "results.jsonl";
  std::cerr << "rrbench: merged " << jobs.size() << " episodes, " << frames << " frames of " << factory.type()
            << " into " << out.string() << "\n";
  return summary;
}

}  // namespace

TrackSummary TrackBenchmark(const TrackOptions& options) {
  const SingleThreadedOpenCv single_threaded_opencv;
  nlohmann::json config = {{"type", options.tracker}};
  std::string source = "--tracker";
  if (!options.config.empty()) {
    config = ReadJsonFile(options.config);
    source = options.config;
    if (!config.is_object()) throw InputError(source, "", "a JSON object of tracker options");
    if (!config.contains("type")) config["type"] = options.tracker;
    if (config["type"] != options.tracker) {
      throw InputError(source, "type", "\"" + options.tracker + "\" as given by --tracker");
    }
  }
  const std::filesystem::path out = options.out;
  const std::filesystem::path cache = options.cache.empty() ? out / "viewpoint_models" : std::filesystem::path(options.cache);
  // The options are checked first (the factory touches no file), so a bad config leaves no
  // --out folder behind; then, before any work, a location that cannot be written is one line.
  const TrackerFactory factory(config, source, cache);
  EnsureWritableFolder(out);

  const BenchmarkSource bench_source = OpenDerivingBenchmark(options.bench, out / "derived");
  const std::filesystem::path bench = bench_source.data_dir;
  const BenchmarkInfo info = ReadBenchmarkInfo(bench_source.annotation_dir);
  const std::map<int, ModelInfo> model_infos = ReadModelsInfo(bench / "models");
  std::vector<EpisodeJob> jobs;
  for (const FamilyInfo& family : info.families) {
    for (int scene_id : family.scene_ids) {
      const std::filesystem::path scene_dir = bench / family.name / BopIdName(scene_id);
      const std::filesystem::path annotation_scene_dir = bench_source.annotation_dir / family.name / BopIdName(scene_id);
      const SceneEpisodes episodes = ReadSceneEpisodes(annotation_scene_dir);
      for (const EpisodeInfo& episode : episodes.episodes) {
        jobs.push_back({scene_dir, annotation_scene_dir, scene_id, episode, episode.last_image - episode.first_image + 1});
      }
    }
  }
  // The results' order, so that a merge of per-episode parts reads as one run's files.
  std::stable_sort(jobs.begin(), jobs.end(), [](const EpisodeJob& a, const EpisodeJob& b) {
    return std::tie(a.scene_id, a.episode.obj_id, a.episode.episode_id) <
           std::tie(b.scene_id, b.episode.obj_id, b.episode.episode_id);
  });
  const bool sharded = options.shard.has_value() || options.merge;
  const Shard shard = options.shard.value_or(Shard{});
  if (sharded) {
    shard.Check();
    ClaimEpisodeParts(out, {{"tracker", factory.resolved_config()}, {"bench", std::filesystem::absolute(bench).string()}});
  }
  if (options.merge) return MergeEpisodeParts(options, jobs, factory, bench_source);
  // This run's episodes: all of them, or this shard's less those already complete.
  std::vector<double> costs;
  for (const EpisodeJob& job : jobs) costs.push_back(job.frames);
  std::vector<size_t> pending;
  for (size_t i : UnitsOfShard(costs, shard)) {
    if (!(sharded && std::filesystem::exists(EpisodePartPath(out, jobs[i])))) pending.push_back(i);
  }
  std::map<int, ObjectModel> objects;
  for (size_t index : pending) {
    const EpisodeInfo& episode = jobs[index].episode;
    if (objects.count(episode.obj_id)) continue;
    const auto model_info = model_infos.find(episode.obj_id);
    if (model_info == model_infos.end()) {
      throw InputError((bench / "models" / "models_info.json").string(), std::to_string(episode.obj_id),
                       "an entry for every tracked object");
    }
    ObjectModel object;
    MeshLoadOptions load;
    load.scale_to_metres = 0.001;  // BOP models are in millimetres
    object.mesh = LoadMesh(ModelPath(bench / "models", episode.obj_id), load);
    object.info = model_info->second;
    object.name = ObjectName(episode.obj_id);
    objects.emplace(episode.obj_id, std::move(object));
  }
  // Viewpoint models first (built or loaded once per object), so episode timings are honest.
  std::cerr << "rrbench: preparing viewpoint models of " << objects.size() << " objects\n";
  for (const auto& [obj_id, object] : objects) factory.ViewpointModelFor(object);

  int64_t frames_total = 0;
  for (size_t index : pending) frames_total += jobs[index].frames;
  std::atomic<int64_t> frames_done{0};
  std::atomic<size_t> next{0};
  std::vector<std::vector<FrameResult>> per_episode(jobs.size());
  std::mutex error_mutex;
  std::exception_ptr error;
  std::atomic<int> workers_finished{0};
  auto worker = [&] {
    for (size_t slot = next++; slot < pending.size(); slot = next++) {
      const size_t index = pending[slot];
      try {
        per_episode[index] = TrackEpisode(jobs[index], objects.at(jobs[index].episode.obj_id), factory, frames_done);
        if (sharded) WriteEpisodePart(per_episode[index], EpisodePartPath(out, jobs[index]));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = pending.size();
      }
    }
    ++workers_finished;
  };
  ProgressBar bar("track " + factory.type());
  std::vector<std::thread> threads;
  const int thread_count = std::min<int>(options.jobs, std::max<size_t>(pending.size(), 1));
  for (int t = 0; t < thread_count; ++t) threads.emplace_back(worker);
  while (workers_finished.load() < thread_count) {
    bar.Update(frames_done.load(), frames_total, std::to_string(pending.size()) + " episodes");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& thread : threads) thread.join();
  bar.Update(frames_done.load(), frames_total, std::to_string(pending.size()) + " episodes");
  bar.Finish();
  if (error) std::rethrow_exception(error);
  if (sharded) {
    TrackSummary summary;
    summary.episodes = static_cast<int>(pending.size());
    std::cerr << "rrbench: shard " << shard.ToString() << " tracked " << pending.size() << " episodes with "
              << factory.type() << " into " << (out / "episodes").string()
              << "; after every shard: rrbench track ... --merge\n";
    return summary;
  }

  std::vector<FrameResult> results;
  double tracked_seconds = 0.0;
  int64_t tracked_frames = 0;
  for (auto& episode_results : per_episode) {
    for (FrameResult& r : episode_results) {
      if (r.state != "initialised") {
        tracked_seconds += r.time_s;
        ++tracked_frames;
      }
      results.push_back(std::move(r));
    }
  }
  std::sort(results.begin(), results.end(), [](const FrameResult& a, const FrameResult& b) {
    return std::tie(a.scene_id, a.obj_id, a.episode_id, a.im_id) < std::tie(b.scene_id, b.obj_id, b.episode_id, b.im_id);
  });
  WriteResultsJsonl(results, out / "results.jsonl");
  WriteBopResultsCsv(results, out / "results_bop.csv");
  WriteTrackConfig(out, factory, bench_source, options.jobs, jobs.size(), results.size());
  TrackSummary summary;
  summary.episodes = static_cast<int>(jobs.size());
  summary.frames = static_cast<int64_t>(results.size());
  summary.fps = tracked_seconds > 0.0 ? tracked_frames / tracked_seconds : 0.0;
  summary.results_path = out / "results.jsonl";
  std::cerr << "rrbench: tracked " << jobs.size() << " episodes, " << results.size() << " frames with "
            << factory.type() << " at " << static_cast<int>(summary.fps + 0.5)
            << " FPS single-threaded tracker time into " << out.string() << "\n";
  return summary;
}

void AddTrackCommand(CLI::App& app, Action& run) {
  auto options = std::make_shared<TrackOptions>();
  CLI::App* command = app.add_subcommand(
      "track", "Run a tracker over every episode of a benchmark and write its results");
  command->add_option("--bench", options->bench,
                      "benchmark folder (rrbench generate --out), or a plain BOP dataset or split folder "
                      "(its episodes derived into OUT/derived)")
      ->required();
  command->add_option("--tracker", options->tracker,
                      "tracker type: " + [] {
                        std::string joined;
                        for (const std::string& t : TrackerFactory::KnownTypes()) joined += (joined.empty() ? "" : ", ") + t;
                        return joined;
                      }())
      ->required();
  command->add_option("--config", options->config, "JSON file of tracker options (its \"type\" must match --tracker)");
  command->add_option("--out", options->out, "results folder to write")->required();
  command->add_option("--cache", options->cache, "viewpoint-model cache folder (default OUT/viewpoint_models)");
  command->add_option("--jobs", options->jobs, "episodes tracked at once; each tracker runs on one thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  auto shard = std::make_shared<std::string>();
  command->add_option("--shard", *shard,
                      "K/N: track only shard K (0-based) of N, a partition of the episodes by frame count, "
                      "into OUT/episodes/; a rerun resumes (docs/cluster.md)");
  command->add_flag("--merge", options->merge,
                    "join the shards' OUT/episodes/ into the results files: track nothing, fail naming missing episodes")
      ->excludes("--shard");
  command->footer(
      "Examples:\n"
      "  rrbench track --bench out/mini --tracker poseonly --out out/mini_poseonly\n"
      "  rrbench track --bench out/mini --tracker rrtrack --out out/r --shard 1/4   # and 0/4, 2/4, 3/4\n"
      "  rrbench track --bench out/mini --tracker rrtrack --out out/r --merge\n"
      "  rrbench track --bench out/mini --tracker poseonly --config my_refiner.json --out out/r --jobs 2\n"
      "Writes OUT/results.jsonl (per frame: pose, state, score, per-module ms, signals),\n"
      "OUT/results_bop.csv (BOP results format) and OUT/config.json (the resolved config).\n"
      "A plain BOP split (scene folders with scene_camera.json and scene_gt.json, models/ beside\n"
      "the split) gets its episodes, events, visibility and first-frame masks derived into\n"
      "OUT/derived (docs/real_data.md); `rrbench eval --bench` the same split derives the same.");
  command->callback([&run, options, shard] {
    run = [options, shard] {
      if (!shard->empty()) options->shard = ParseShard(*shard);
      return TrackBenchmark(*options).frames >= 0 ? 0 : 1;
    };
  });
}

}  // namespace rrbench::tools
