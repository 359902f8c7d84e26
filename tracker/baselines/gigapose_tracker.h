#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tracker/core/tracker.h"
#include "tracker/detect/linemod_detector.h"
#include "tracker/detect/posed_detector.h"
#include "tracker/detect/template_bank.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Options of the GigaPose-style baseline (docs/tracker.md, "gigapose").
struct GigaPoseOptions {
  ViewpointModelOptions viewpoint_model;
  PoseRefinerOptions refiner;
  MaskRendererOptions mask_renderer;
  RankerOptions ranker;
  /// The whole-frame detector (CNOS's stand-in), on colour views rendered from the mesh.
  LineModDetectorOptions detector = DefaultDetector();
  /// The offline descriptor bank the rotation is retrieved from (GigaPose's template matching).
  TemplateBankOptions template_bank;
  /// The detector's rendered views: directions of GeodesicSphere(view_n_divides), each turned
  /// view_inplane_steps times about the optical axis, the object's bounding sphere
  /// view_size_px across.
  int view_n_divides = 0;
  int view_inplane_steps = 4;
  int view_size_px = 64;
  int detections = 1;     ///< best detections turned into poses per frame
  int retrieval_k = 2;    ///< bank rotations tried per detection, beside the matched view's
  /// Also refine from the last output pose and keep the better ranked (the paper's adaptation
  /// of GigaPose to tracking); false gives the per-frame estimator alone.
  bool refine_from_last = true;
  bool update_appearance = true;  ///< blend the colour model at each output pose that converged

  /// 3 template scales are too slow over a whole frame every frame: one.
  static LineModDetectorOptions DefaultDetector();
  void Check(const std::string& source = "gigapose") const;
  nlohmann::json ToJson() const;
  static GigaPoseOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// The GigaPose-style per-frame estimator (the paper's second baseline, adapted to tracking as
/// the paper does): every frame, the LINE-MOD detector searches the whole image with templates
/// rendered from the mesh (onboarding without real images); the best detection gives the
/// matched view's pose and the offline bank's best rotations on its depth segment, each placed
/// at the box; each is refined once, and so is the last pose; the best ranked is output.
/// It never declares a loss. Slow by design: a whole-frame template match every frame.
class GigaPoseTracker : public Tracker {
 public:
  /// `offline_bank` (built for `object.mesh` with options.template_bank) may be shared between
  /// episodes; built here when null.
  GigaPoseTracker(const ObjectModel& object, const TrackerInit& init, const GigaPoseOptions& options,
                  std::shared_ptr<const ViewpointModel> viewpoint_model,
                  std::shared_ptr<const TemplateBank> offline_bank = nullptr);
  ~GigaPoseTracker() override;

  std::string name() const override { return "gigapose"; }
  TrackResult Track(const Frame& frame) override;

 private:
  struct Candidate;
  Candidate Evaluate(const Frame& frame, const Rigid3d& initial, const char* source, TrackResult& result) const;

  GigaPoseOptions options_;
  double diameter_;
  double bounding_radius_;
  Eigen::Vector3d center_in_obj_;
  PoseRefiner refiner_;
  MaskRenderer mask_renderer_;
  Ranker ranker_;
  PosedDetector detector_;
  std::shared_ptr<const TemplateBank> offline_bank_;
  Rigid3d last_;
  double last_size_px_ = 0.0;  ///< sqrt of the last output pose's silhouette area, pixels
};

/// The object rendered alone in colour (the generator's renderer, default lighting, no noise)
/// at each viewing direction of GeodesicSphere(n_divides) turned `inplane_steps` times about
/// the optical axis, its bounding sphere `size_px` across a square image twice that side:
/// frames (BGR, rendered depth) with the object's mask and pose, to onboard a detector.
struct RenderedView {
  Frame frame;
  cv::Mat mask;
  Rigid3d cam_from_obj;
};
std::vector<RenderedView> RenderViews(const Mesh& mesh, const Eigen::Vector3d& center_in_obj, double bounding_radius,
                                      int n_divides, int inplane_steps, int size_px);

}  // namespace rrbench
