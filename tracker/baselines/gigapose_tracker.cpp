#include "tracker/baselines/gigapose_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/render/embree_scene.h"
#include "dataset/render/renderer.h"
#include "dataset/render/sensor_model.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/core/module_timing.h"
#include "tracker/core/viewpoint_compensation.h"
#include "tracker/refine/ranked_pose.h"

namespace rrbench {
namespace {

/// The detection's depth segment: pixels of its box within the object's bounding radius of the
/// surface measured there. Empty without depth.
cv::Mat DepthSegment(const cv::Mat& depth, const cv::Rect2d& box, double surface, double radius) {
  if (depth.empty() || !(surface > 0.0)) return {};
  const cv::Rect inside = cv::Rect(box) & cv::Rect(0, 0, depth.cols, depth.rows);
  cv::Mat mask(depth.size(), CV_8U, cv::Scalar(0));
  for (int y = inside.y; y < inside.y + inside.height; ++y) {
    const float* row = depth.ptr<float>(y);
    uchar* out = mask.ptr<uchar>(y);
    for (int x = inside.x; x < inside.x + inside.width; ++x) {
      if (row[x] > 0.0f && std::abs(row[x] - surface) < radius) out[x] = 255;
    }
  }
  return mask;
}

}  // namespace

struct GigaPoseTracker::Candidate : RankedPose {
  const char* source = "";
};

LineModDetectorOptions GigaPoseOptions::DefaultDetector() {
  LineModDetectorOptions options;
  options.template_scales = {1.0};
  options.max_views = 256;
  return options;
}

void GigaPoseOptions::Check(const std::string& source) const {
  viewpoint_model.Check(source + ".viewpoint_model");
  refiner.Check(source + ".refiner");
  mask_renderer.Check(source + ".mask_renderer");
  ranker.Check(source + ".ranker");
  detector.Check(source + ".detector");
  template_bank.Check(source + ".template_bank");
  if (view_n_divides < 0 || view_n_divides > 3) throw InputError(source, "view_n_divides", "expected an integer in [0, 3]");
  if (view_inplane_steps < 1 || view_inplane_steps > 36) {
    throw InputError(source, "view_inplane_steps", "expected an integer in [1, 36]");
  }
  if (view_size_px < 16 || view_size_px > 256) throw InputError(source, "view_size_px", "expected an integer in [16, 256]");
  if (detections < 1 || detections > 16) throw InputError(source, "detections", "expected an integer in [1, 16]");
  if (retrieval_k < 0 || retrieval_k > 32) throw InputError(source, "retrieval_k", "expected an integer in [0, 32]");
}

nlohmann::json GigaPoseOptions::ToJson() const {
  return {{"viewpoint_model", viewpoint_model.ToJson()},
          {"refiner", refiner.ToJson()},
          {"mask_renderer", mask_renderer.ToJson()},
          {"ranker", ranker.ToJson()},
          {"detector", detector.ToJson()},
          {"template_bank", template_bank.ToJson()},
          {"view_n_divides", view_n_divides},
          {"view_inplane_steps", view_inplane_steps},
          {"view_size_px", view_size_px},
          {"detections", detections},
          {"retrieval_k", retrieval_k},
          {"refine_from_last", refine_from_last},
          {"update_appearance", update_appearance}};
}

GigaPoseOptions GigaPoseOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  GigaPoseOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.ReadOptions("viewpoint_model", options.viewpoint_model);
  reader.ReadOptions("refiner", options.refiner);
  reader.ReadOptions("mask_renderer", options.mask_renderer);
  reader.ReadOptions("ranker", options.ranker);
  if (reader.Has("detector")) {
    // Defaults are gigapose's own (one template scale), overridden by the given members.
    nlohmann::json detector = DefaultDetector().ToJson();
    if (json.at("detector").is_object()) {
      detector.update(json.at("detector"));
    } else {
      detector = json.at("detector");  // not an object: FromJson says so, naming the key
    }
    options.detector = LineModDetectorOptions::FromJson(detector, source + ": detector");
  }
  reader.ReadOptions("template_bank", options.template_bank);
  reader.Read("view_n_divides", options.view_n_divides);
  reader.Read("view_inplane_steps", options.view_inplane_steps);
  reader.Read("view_size_px", options.view_size_px);
  reader.Read("detections", options.detections);
  reader.Read("retrieval_k", options.retrieval_k);
  reader.Read("refine_from_last", options.refine_from_last);
  reader.Read("update_appearance", options.update_appearance);
  options.Check(source);
  return options;
}

std::vector<RenderedView> RenderViews(const Mesh& mesh, const Eigen::Vector3d& center_in_obj, double bounding_radius,
                                      int n_divides, int inplane_steps, int size_px) {
  EmbreeSceneOptions scene_options;
  scene_options.thread_count = 1;
  EmbreeScene scene(scene_options);
  const int instance = scene.AddInstance(scene.AddMesh(mesh, "gigapose views mesh"), 1);
  RendererOptions renderer_options;
  renderer_options.thread_count = 1;
  const Renderer renderer(scene, renderer_options);
  const double distance = 8.0 * bounding_radius;
  Intrinsics camera;
  camera.width = camera.height = 2 * size_px;
  camera.fx = camera.fy = size_px * distance / (2.0 * bounding_radius);
  camera.cx = camera.cy = 0.5 * (camera.width - 1);
  RenderOptions render_options;
  render_options.shadows = false;
  std::vector<RenderedView> views;
  for (const Eigen::Vector3d& direction : GeodesicSphere(n_divides)) {
    const Rigid3d look = LookAtCamera(center_in_obj, direction, distance);
    for (int s = 0; s < inplane_steps; ++s) {
      const Eigen::Matrix3d turn =
          Eigen::AngleAxisd(2.0 * M_PI * s / inplane_steps, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Rigid3d cam_from_obj(NearestRotation(turn * look.rotation), turn * look.translation);
      scene.SetPose(instance, cam_from_obj);
      scene.Commit();
      const RenderOutput render = renderer.Render(camera, Lighting{}, render_options);
      if (render.objects.empty() || cv::countNonZero(render.objects.front().mask_visib) == 0) continue;
      RenderedView view;
      view.frame.rgb = SimulateRgb(RgbParameters{}, render.rgb, 0);
      view.frame.depth = render.depth;
      view.frame.intrinsics = camera;
      view.mask = render.objects.front().mask_visib;
      view.cam_from_obj = cam_from_obj;
      views.push_back(std::move(view));
    }
  }
  return views;
}

GigaPoseTracker::GigaPoseTracker(const ObjectModel& object, const TrackerInit& init, const GigaPoseOptions& options,
                                 std::shared_ptr<const ViewpointModel> viewpoint_model,
                                 std::shared_ptr<const TemplateBank> offline_bank)
    : options_(options),
      diameter_(object.info.diameter > 0.0 ? object.info.diameter : ComputeModelInfo(object.mesh).diameter),
      bounding_radius_(viewpoint_model->bounding_radius()),
      center_in_obj_(viewpoint_model->center_in_obj()),
      refiner_(viewpoint_model, diameter_, options.refiner),
      mask_renderer_(object.mesh, options.mask_renderer),
      ranker_(diameter_, options.ranker),
      detector_(std::make_unique<LineModDetector>(options.detector)),
      offline_bank_(std::move(offline_bank)),
      last_(init.cam_from_obj) {
  options_.Check();
  if (init.visible_mask.empty() || cv::countNonZero(init.visible_mask) == 0) {
    throw InputError("", "gigapose: first visible mask",
                     "some visible pixels of the object in the episode's first image (its colours are learnt there)");
  }
  refiner_.InitializeAppearance(init.frame, init.visible_mask);
  if (!offline_bank_) {
    offline_bank_ = std::make_shared<const TemplateBank>(
        TemplateBank::BuildOffline(object.mesh, init.frame.intrinsics, options.template_bank));
  }
  for (const RenderedView& view : RenderViews(object.mesh, center_in_obj_, bounding_radius_, options.view_n_divides,
                                              options.view_inplane_steps, options.view_size_px)) {
    detector_.AddView(view.frame, view.mask, view.cam_from_obj);
  }
  last_size_px_ = std::sqrt(static_cast<double>(std::max(1, cv::countNonZero(init.visible_mask))));
}

GigaPoseTracker::~GigaPoseTracker() = default;

GigaPoseTracker::Candidate GigaPoseTracker::Evaluate(const Frame& frame, const Rigid3d& initial, const char* source,
                                                     TrackResult& result) const {
  Candidate candidate;
  static_cast<RankedPose&>(candidate) =
      RefineAndRank(refiner_, mask_renderer_, ranker_, frame, initial, result.module_ms);
  candidate.source = source;
  return candidate;
}

TrackResult GigaPoseTracker::Track(const Frame& frame) {
  TrackResult result;
  const Intrinsics& k = frame.intrinsics;
  TimingClock::time_point start = TimingClock::now();
  std::vector<Detection> found =
      detector_.detector().Detect(frame.rgb, cv::Rect(0, 0, frame.rgb.cols, frame.rgb.rows), std::max(8.0, last_size_px_));
  Charge(result.module_ms, "detect", start);
  if (static_cast<int>(found.size()) > options_.detections) found.resize(options_.detections);

  std::vector<Candidate> candidates;
  for (const Detection& detection : found) {
    const std::optional<Rigid3d> placed = detector_.PoseOf(detection, frame, 0.5 * bounding_radius_);
    if (!placed) continue;
    candidates.push_back(Evaluate(frame, *placed, "view", result));
    if (options_.retrieval_k == 0) continue;
    // The bank's rotations on the detection's depth segment, the object's centre on the ray
    // through the segment's centre behind its surface.
    start = TimingClock::now();
    const double surface = SurfaceDepthNear(frame.depth, detection.box, placed->translation.z() - 0.5 * bounding_radius_);
    const cv::Mat segment = DepthSegment(frame.depth, detection.box, surface, bounding_radius_);
    std::vector<TemplateMatch> matches;
    if (!segment.empty() && cv::countNonZero(segment) > 0) {
      const Descriptor descriptor = ComputeDescriptor(segment, frame.depth, k, options_.template_bank);
      if (descriptor.size() > 0) matches = offline_bank_->TopK(descriptor, options_.retrieval_k);
    }
    Charge(result.module_ms, "retrieval", start);
    if (matches.empty()) continue;
    const Eigen::Vector2d centre = MaskBoxCentre(segment);
    const Eigen::Vector3d centre_in_cam = (surface + 0.5 * bounding_radius_) * k.BackProject(centre, 1.0);
    const Eigen::Matrix3d compensation = ViewpointCompensation(k, centre);
    for (const TemplateMatch& match : matches) {
      const Eigen::Matrix3d rotation = compensation * match.rotation;
      candidates.push_back(Evaluate(frame, Rigid3d(rotation, centre_in_cam - rotation * center_in_obj_), "bank", result));
    }
  }
  if (options_.refine_from_last || candidates.empty()) candidates.push_back(Evaluate(frame, last_, "last", result));
  const Candidate& best = *std::max_element(candidates.begin(), candidates.end(),
                                            [](const Candidate& a, const Candidate& b) { return a.rank.score < b.rank.score; });
  last_ = best.refined.cam_from_obj;
  if (!best.render.empty()) last_size_px_ = std::sqrt(best.render.area) / best.render.scale;
  if (options_.update_appearance && best.refined.converged) {
    start = TimingClock::now();
    refiner_.UpdateAppearance(frame, last_);
    Charge(result.module_ms, "appearance", start);
  }
  result.cam_from_obj = last_;
  result.state = TrackState::kTracking;
  result.score = best.rank.score;
  result.signals = {{"source", best.source},
                    {"detections", found.size()},
                    {"candidates", candidates.size()},
                    {"detection_score", found.empty() ? 0.0 : found.front().score}};
  return result;
}

}  // namespace rrbench
