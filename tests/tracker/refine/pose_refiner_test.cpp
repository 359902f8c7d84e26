#include "tracker/refine/pose_refiner.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>

#include "dataset/core/random.h"
#include "dataset/core/surface_sampling.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

using testing::TestAsset;

/// Errors of an estimate against the ground truth, as the acceptance criteria judge them.
struct PoseErrors {
  double translation = 0.0;  // metres, object origin
  double rotation = 0.0;     // radians, modulo the asset's symmetry (0 for a sphere)
  double add = 0.0;          // ADD, or ADD-S for a symmetric asset, metres
};

/// ADD-S over a finite point set has a floor of about half the point spacing (millimetres on
/// these assets), too coarse for a 1 mm criterion. Symmetric assets are therefore judged by the
/// stricter ADD under the best symmetry transform: the cylinder over rotations about its axis
/// every 0.25 degree, the sphere by its centre (its whole rotation group is a symmetry).
PoseErrors Errors(const TestAsset& asset, const std::vector<Eigen::Vector3d>& points,
                  const Rigid3d& estimate, const Rigid3d& truth) {
  PoseErrors errors;
  errors.translation = (estimate.translation - truth.translation).norm();
  auto add = [&](const Rigid3d& reference) {
    double sum = 0.0;
    for (const Eigen::Vector3d& p : points) sum += (estimate * p - reference * p).norm();
    return sum / points.size();
  };
  switch (asset.symmetry) {
    case TestAsset::Symmetry::kNone:
      errors.rotation = RotationAngle(estimate.rotation, truth.rotation);
      errors.add = add(truth);
      break;
    case TestAsset::Symmetry::kAxisZ: {
      const double cosine = estimate.rotation.col(2).dot(truth.rotation.col(2));
      errors.rotation = std::acos(std::clamp(cosine, -1.0, 1.0));
      errors.add = 1e9;
      for (const Rigid3d& symmetry : SymmetryTransformations(asset.info, 0.25 * M_PI / 180.0)) {
        errors.add = std::min(errors.add, add(truth * symmetry));
      }
      break;
    }
    case TestAsset::Symmetry::kFull:
      errors.rotation = 0.0;
      errors.add = errors.translation;
      break;
  }
  return errors;
}

/// A coarse viewpoint model (42 views) for the cases that need a model but not its precision.
std::shared_ptr<const ViewpointModel> CoarseModel(const TestAsset& asset) {
  ViewpointModelOptions model_options;
  model_options.n_divides = 1;
  model_options.image_size = 96;
  return std::make_shared<const ViewpointModel>(ViewpointModel::Build(asset.mesh, model_options));
}

struct TrialStats {
  int trials = 0;
  int successes = 0;
  int converged = 0;
  double worst_translation = 0.0;
};

/// `distance_factor` moves every pose that many times farther from the camera (a smaller image);
/// perturbations are then up to 10 degrees and 2 cm times the factor.
TrialStats RunTrials(const TestAsset& asset, const SensorModel& sensor, double max_translation_error,
                     double max_rotation_error, uint64_t seed, const PoseRefinerOptions& options = {},
                     double distance_factor = 1.0) {
  ViewpointModelOptions model_options;
  model_options.n_divides = 3;
  model_options.image_size = 160;
  model_options.sphere_radius = 0.5;
  auto model = std::make_shared<const ViewpointModel>(ViewpointModel::Build(asset.mesh, model_options));
  const std::vector<Eigen::Vector3d> points = SampleSurface(asset.mesh, 200, 7).points;
  testing::TestScene scene(asset);
  const Intrinsics intrinsics = testing::TestIntrinsics();
  Rng rng(seed);
  TrialStats stats;
  const int poses = 10, perturbations = 20;
  for (int p = 0; p < poses; ++p) {
    Rigid3d truth = testing::RandomTestPose(rng);
    truth.translation *= distance_factor;
    const testing::TestView view = scene.Render(truth, intrinsics, sensor, DeriveSeed(seed, p));
    PoseRefiner refiner(model, asset.info.diameter, options);
    refiner.InitializeAppearance(view.frame, view.visible_mask);
    for (int i = 0; i < perturbations; ++i) {
      const Rigid3d initial = testing::Perturb(truth, 10.0 * M_PI / 180.0, 0.02 * distance_factor, rng);
      const RefineResult result = refiner.Refine(view.frame, initial);
      const PoseErrors errors = Errors(asset, points, result.cam_from_obj, truth);
      ++stats.trials;
      stats.converged += result.converged;
      const bool success = errors.translation < max_translation_error &&
                           errors.rotation < max_rotation_error &&
                           (asset.symmetry == TestAsset::Symmetry::kNone || errors.add < max_translation_error);
      stats.successes += success;
      stats.worst_translation = std::max(stats.worst_translation, errors.translation);
    }
  }
  return stats;
}

// Acceptance (issue 6): at least 95% of 200 seeded trials (10 rendered poses x 20 perturbations
// of up to 10 degrees and 2 cm) within 1 mm and 0.5 degrees on the perfect sensor, 5 mm and
// 2 degrees on the tof sensor.
TEST_CASE("PoseRefiner converges on perfect-sensor renders of every procedural asset",
          "[pose_refiner]") {
  SensorModel perfect;
  for (const TestAsset& asset : testing::ProceduralAssets()) {
    const TrialStats stats = RunTrials(asset, perfect, 0.001, 0.5 * M_PI / 180.0, 11);
    INFO(asset.name << ": " << stats.successes << " of " << stats.trials
                    << " within 1 mm and 0.5 deg, " << stats.converged << " flagged converged");
    CHECK(stats.trials == 200);
    CHECK(stats.successes >= 190);
  }
}

TEST_CASE("PoseRefiner converges on tof-sensor renders of every procedural asset", "[pose_refiner]") {
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  for (const TestAsset& asset : testing::ProceduralAssets()) {
    const TrialStats stats = RunTrials(asset, tof, 0.005, 2.0 * M_PI / 180.0, 12);
    INFO(asset.name << ": " << stats.successes << " of " << stats.trials
                    << " within 5 mm and 2 deg, " << stats.converged << " flagged converged");
    CHECK(stats.trials == 200);
    CHECK(stats.successes >= 190);
  }
}

// Projective depth association on the finest level (projective_depth_levels, off by default:
// measured in the tracking loop on the dev drones only, docs/tracker.md) keeps the tof-sensor
// precision on the box and the textured box; levels beyond the pyramid are refused.
TEST_CASE("PoseRefiner with projective depth association on the finest level stays precise", "[pose_refiner]") {
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  PoseRefinerOptions projective;
  projective.projective_depth_levels = 1;
  const std::vector<TestAsset> assets = testing::ProceduralAssets();
  for (const TestAsset& asset : {assets[0], assets[3]}) {
    const TrialStats stats = RunTrials(asset, tof, 0.005, 2.0 * M_PI / 180.0, 12, projective);
    INFO(asset.name << ": " << stats.successes << " of " << stats.trials << " within 5 mm and 2 deg");
    CHECK(stats.successes >= 190);
  }
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"projective_depth_levels", 4}}, "config.json"),
                    Catch::Contains("projective_depth_levels"));
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"projective_depth_levels", -1}}, "config.json"),
                    Catch::Contains("projective_depth_levels"));
}

// Footprint-adapted lines (region_scale_reference_px): the lines shrink with the object's image
// diameter below the reference and not above it. On these clean synthetic scenes (one object on a
// plain background) shorter lines buy no precision, so the trials at three times the distance
// (image diameters of about 25-40 px, stereo depth) only check that they still converge nearly as
// often; the gain is on the benchmark's cluttered frames (docs/results.md).
TEST_CASE("PoseRefiner scales its lines to the object's image size below the reference", "[pose_refiner]") {
  const TestAsset asset = testing::ProceduralAssets()[0];
  const std::shared_ptr<const ViewpointModel> model = CoarseModel(asset);
  PoseRefinerOptions adapted;
  adapted.region_scale_reference_px = 100.0;
  PoseRefinerOptions fixed;
  fixed.region_scale_reference_px = 0.0;
  const Intrinsics k = testing::TestIntrinsics();
  Frame frame;
  frame.intrinsics = k;
  frame.depth = cv::Mat(k.height, k.width, CV_32F, cv::Scalar(0));
  const double diameter = 2.0 * model->bounding_radius();
  for (const double image_diameter_px : {20.0, 50.0, 100.0, 200.0}) {
    const double z = k.fx * diameter / image_diameter_px;
    const Rigid3d pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, z) - model->center_in_obj());
    INFO("image diameter " << image_diameter_px << " px");
    CHECK(PoseRefiner(model, asset.info.diameter, adapted).Refine(frame, pose).region_scale_factor ==
          Approx(std::min(1.0, image_diameter_px / 100.0)).epsilon(1e-6));
    CHECK(PoseRefiner(model, asset.info.diameter, fixed).Refine(frame, pose).region_scale_factor == 1.0);
  }

  SensorModel stereo;
  stereo.kind = SensorModel::Kind::kStereo;
  for (const TestAsset& a : testing::ProceduralAssets()) {
    const TrialStats fixed_stats = RunTrials(a, stereo, 0.01, 3.0 * M_PI / 180.0, 13, fixed, 3.0);
    const TrialStats adapted_stats = RunTrials(a, stereo, 0.01, 3.0 * M_PI / 180.0, 13, adapted, 3.0);
    INFO(a.name << ": within 1 cm and 3 deg, fixed " << fixed_stats.successes << ", adapted "
                << adapted_stats.successes << " of " << adapted_stats.trials);
    CHECK(adapted_stats.successes >= 0.85 * fixed_stats.successes);
  }
}

// Depth noise at range (depth_noise_quadratic): far stereo depth is noisy (sigma growing as z^2,
// about 3-4 cm at 3 m here), and with the fixed millimetre sigmas the Tukey weights drop nearly
// every far depth residual. With the default k the refiner keeps them in the fit and lands
// within 3 cm and 10 degrees about twice as often from 10-degree, 12 cm starts at 2.4-3.3 m.
TEST_CASE("PoseRefiner weighs far stereo depth by the sensor's noise at range", "[pose_refiner]") {
  PoseRefinerOptions noise_model;  // the default k
  REQUIRE(noise_model.depth_noise_quadratic > 0.0);
  PoseRefinerOptions fixed_sigmas;
  fixed_sigmas.depth_noise_quadratic = 0.0;
  SensorModel stereo;
  stereo.kind = SensorModel::Kind::kStereo;
  const std::vector<TestAsset> assets = testing::ProceduralAssets();
  for (const TestAsset& a : {assets[0], assets[3]}) {  // the box and the textured box
    const TrialStats fixed_stats = RunTrials(a, stereo, 0.03, 10.0 * M_PI / 180.0, 14, fixed_sigmas, 6.0);
    const TrialStats model_stats = RunTrials(a, stereo, 0.03, 10.0 * M_PI / 180.0, 14, noise_model, 6.0);
    INFO(a.name << ": within 3 cm and 10 deg at 6x the distance, fixed sigmas " << fixed_stats.successes
                << ", noise model " << model_stats.successes << " of " << model_stats.trials);
    CHECK(model_stats.successes >= 1.5 * fixed_stats.successes);  // measured: 30 -> 58, 37 -> 75
  }
}

// RefineSchedule (recovery's coarse, then finished hypotheses): a refinement cut short after c
// final iterations and finished by a finest-only call with the rest ends on the very pose of the
// whole schedule, and the cut one stops after the levels and c iterations.
TEST_CASE("PoseRefiner's schedule cut short and finished ends where the whole schedule does", "[pose_refiner]") {
  const TestAsset asset = testing::ProceduralAssets()[3];  // the textured box
  const std::shared_ptr<const ViewpointModel> model = CoarseModel(asset);
  testing::TestScene scene(asset);
  const Intrinsics intrinsics = testing::TestIntrinsics();
  SensorModel tof;
  Rng rng(21);
  PoseRefinerOptions options;
  options.converged_rotation = 1e-15;  // every call runs its whole budget
  options.converged_translation = 1e-15;
  options.converged_region_px = 1e-15;
  const int levels = static_cast<int>(options.region_scales.size());
  int compared = 0;
  for (int p = 0; p < 4; ++p) {
    const Rigid3d truth = testing::RandomTestPose(rng);
    const testing::TestView view = scene.Render(truth, intrinsics, tof, DeriveSeed(21, p));
    PoseRefiner refiner(model, asset.info.diameter, options);
    refiner.InitializeAppearance(view.frame, view.visible_mask);
    const Rigid3d initial = testing::Perturb(truth, 10.0 * M_PI / 180.0, 0.02, rng);
    const RefineResult whole = refiner.Refine(view.frame, initial);
    if (whole.failure != "not converged") continue;  // converged or stopped early: nothing to finish
    for (int cut = 0; cut < options.max_final_iterations; ++cut) {
      RefineSchedule coarse;
      coarse.max_final_iterations = cut;
      const RefineResult first = refiner.Refine(view.frame, initial, coarse);
      CHECK(first.iterations == levels + cut);
      RefineSchedule rest;
      rest.finest_only = true;
      rest.max_final_iterations = options.max_final_iterations - cut - 1;
      const RefineResult finished = refiner.Refine(view.frame, first.cam_from_obj, rest);
      INFO("pose " << p << ", cut after " << cut << " final iterations");
      CHECK(finished.iterations == options.max_final_iterations - cut);
      CHECK((finished.cam_from_obj.translation - whole.cam_from_obj.translation).norm() < 1e-12);
      CHECK((finished.cam_from_obj.rotation - whole.cam_from_obj.rotation).norm() < 1e-12);
      ++compared;
    }
  }
  CHECK(compared >= 8);
  // A cap above the options' own changes nothing.
  RefineSchedule above;
  above.max_final_iterations = options.max_final_iterations + 5;
  const Rigid3d truth = testing::RandomTestPose(rng);
  const testing::TestView view = scene.Render(truth, intrinsics, tof, 99);
  PoseRefiner refiner(model, asset.info.diameter, options);
  refiner.InitializeAppearance(view.frame, view.visible_mask);
  CHECK(refiner.Refine(view.frame, truth, above).iterations == refiner.Refine(view.frame, truth).iterations);
}

TEST_CASE("PoseRefiner without colour model or depth returns the initial pose flagged", "[pose_refiner]") {
  const TestAsset asset = testing::ProceduralAssets()[0];
  const std::shared_ptr<const ViewpointModel> model = CoarseModel(asset);
  PoseRefiner refiner(model, asset.info.diameter);
  Frame frame;
  frame.intrinsics = testing::TestIntrinsics();
  frame.rgb = cv::Mat(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, cv::Scalar(0, 0, 0));
  frame.depth = cv::Mat(frame.intrinsics.height, frame.intrinsics.width, CV_32F, cv::Scalar(0));
  const Rigid3d initial(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.5));
  const RefineResult result = refiner.Refine(frame, initial);
  CHECK_FALSE(result.converged);
  CHECK(result.failure == "no data");
  CHECK(result.cam_from_obj.translation.isApprox(initial.translation));
  CHECK(result.cam_from_obj.rotation.allFinite());
}

TEST_CASE("PoseRefinerOptions rejects unknown keys and inconsistent levels", "[pose_refiner]") {
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"region_scale", {1}}}, "config.json"),
                    Catch::Contains("region_scale"));
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"region_scales", {4, 2}}}, "config.json"),
                    Catch::Contains("levels"));
  const PoseRefinerOptions options = PoseRefinerOptions::FromJson({{"tukey_factor", 3.0}}, "config.json");
  CHECK(options.tukey_factor == 3.0);
  CHECK(PoseRefinerOptions::FromJson(options.ToJson(), "round trip").ToJson() == options.ToJson());
  CHECK(PoseRefinerOptions::FromJson({{"depth_noise_quadratic", 0.002}}, "config.json").depth_noise_quadratic == 0.002);
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"depth_noise_quadratic", -1.0}}, "config.json"),
                    Catch::Contains("depth_noise_quadratic"));
  CHECK(PoseRefinerOptions::FromJson({{"region_scale_reference_px", 80.0}}, "config.json").region_scale_reference_px == 80.0);
  CHECK_THROWS_WITH(PoseRefinerOptions::FromJson({{"region_scale_reference_px", -1.0}}, "config.json"),
                    Catch::Contains("region_scale_reference_px"));
}

}  // namespace
}  // namespace rrbench
