#include "metrics/metrics_benchmark.h"

#include <chrono>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench::metrics {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::vector<Eigen::Vector3d> BoxSurface(Rng& rng, int count, const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const int axis = static_cast<int>(rng.UniformInt(0, 2));
    p[axis] = rng.Uniform() < 0.5 ? -1.0 : 1.0;
    points.push_back(p.cwiseProduct(half));
  }
  return points;
}

}  // namespace

void MetricsBenchmarkOptions::Check() const {
  if (frames < 1) throw InputError("", "--frames", "at least 1");
  if (points < 1) throw InputError("", "--points", "at least 1");
  if (threads < 0) throw InputError("", "--threads", "0 (all cores) or more");
}

MetricsBenchmarkResult RunMetricsBenchmark(const MetricsBenchmarkOptions& options) {
  options.Check();
  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);
  }
  MetricsBenchmarkResult result;
  result.frames = options.frames;
  result.points = options.points;
  result.threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));

  const Clock::time_point setup_start = Clock::now();
  Rng rng(options.seed);
  GroundTruth truth;
  truth.families = {"family_a", "family_b"};
  std::map<int, ObjectModel> models;
  for (int obj_id = 1; obj_id <= 4; ++obj_id) {
    const Eigen::Vector3d half(0.03 + 0.01 * obj_id, 0.05, 0.02 + 0.02 * obj_id);
    std::vector<Eigen::Vector3d> points = BoxSurface(rng, options.points, half);
    models.emplace(obj_id, ObjectModelFromMetres(points, 2.0 * half.norm()));
    truth.objects[obj_id] = ObjectInfo{"box" + std::to_string(obj_id), truth.families[(obj_id - 1) / 2]};
  }
  MatchedResults results;
  const int episode_length = 500;
  for (int start = 0, episode_id = 0; start < options.frames; start += episode_length, ++episode_id) {
    GtEpisode episode;
    episode.scene_id = 1;
    episode.info.episode_id = episode_id;
    episode.info.obj_id = 1 + episode_id % 4;
    episode.family = truth.objects[episode.info.obj_id].family;
    episode.info.first_image = 0;
    episode.info.last_image = std::min(episode_length, options.frames - start) - 1;
    for (int im = 0; im <= episode.info.last_image; ++im) {
      const Rigid3d gt(rng.UniformRotation(), Eigen::Vector3d(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.2, 0.2), rng.Uniform(0.5, 1.5)));
      episode.frames.push_back(GtFrame{im, gt, rng.Uniform(0.0, 1.0)});
      const double kind = rng.Uniform();
      if (kind >= 0.95) continue;  // missing
      double angle = 3.0, shift = 0.005;
      if (kind >= 0.9) angle = 180.0, shift = 0.5;
      else if (kind >= 0.8) angle = 30.0, shift = 0.05;
      const Eigen::Matrix3d delta = AxisAngleRotation(rng.UnitVector(), rng.Uniform(0, angle) * M_PI / 180.0);
      FrameResult estimate;
      estimate.scene_id = 1;
      estimate.im_id = im;
      estimate.obj_id = episode.info.obj_id;
      estimate.episode_id = episode_id;
      estimate.time_s = 0.018;
      estimate.cam_from_obj = Rigid3d(delta * gt.rotation, gt.translation + rng.Uniform(0, shift) * rng.UnitVector());
      results.by_frame.emplace(ResultKey{1, episode_id, im}, estimate);
      if (im % 50 == 25) {
        GtEvent event;
        event.scene_id = 1;
        event.family = episode.family;
        event.info.event_id = static_cast<int>(truth.events.size());
        event.info.obj_id = episode.info.obj_id;
        event.info.episode_id = episode_id;
        event.info.last_visible_image = im - 5;
        event.info.reappear_image = im;
        truth.events.push_back(event);
      }
    }
    truth.episodes.push_back(std::move(episode));
  }
  result.setup_seconds = Seconds(setup_start);

  const Clock::time_point error_start = Clock::now();
  const std::vector<FrameErrorRecord> records = ComputeFrameErrors(truth, models, results, ErrorOptions{});
  result.error_seconds = Seconds(error_start);
  const Clock::time_point score_start = Clock::now();
  result.scores = ComputeScores("synthetic", records, truth.families, truth.objects, truth.events, ScoreOptions{});
  result.score_seconds = Seconds(score_start);
  result.frames_per_second = options.frames / (result.error_seconds + result.score_seconds);
  return result;
}

}  // namespace rrbench::metrics
