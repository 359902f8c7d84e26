#pragma once

#include <deque>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/detect/depth_proposals.h"
#include "tracker/detect/hue_saturation_histogram.h"
#include "tracker/detect/box_tracker.h"
#include "tracker/detect/linemod_detector.h"
#include "tracker/detect/posed_detector.h"
#include "tracker/rrtrack/adaptive_threshold.h"
#include "tracker/rrtrack/color_depth_segmenter.h"
#include "tracker/rrtrack/mask_flow.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"
#include "tracker/rrtrack/segmenter.h"
#include "tracker/detect/template_bank.h"
#include "tracker/core/tracker.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Options of RRTrack (the paper's Sec. III). Thresholds written tau (precision, entropy,
/// similarity) and rho (support) in the paper are ThresholdRules: adaptive EMA-MAD bounds of
/// the signal they gate, with a default for the warm-up and for the ablation without
/// adaptation. Areas are full-resolution pixels.
struct RRTrackOptions {
  ViewpointModelOptions viewpoint_model;
  PoseRefinerOptions refiner;
  MaskRendererOptions mask_renderer;
  RankerOptions ranker;
  ColorDepthSegmenterOptions segmenter;
  /// The 2D stream's backbone (the paper's Table III): "color_depth" (the colour-depth segmenter
  /// alone, CUTIE's stand-in) or "box" (BoxSegmenter: a CSRT box tracker places the
  /// colour-depth segmenter, OSTrack's stand-in). The flow backbone is use_flow_prior.
  std::string backbone = "color_depth";
  BoxTrackerOptions box_tracker;  ///< the "box" backbone's box tracker
  TemplateBankOptions template_bank;
  LineModDetectorOptions detector;
  DepthProposalOptions depth_proposals;
  MaskFlowOptions flow;

  // Ablation switches (the paper's Table IV rows).
  bool use_recovery = true;             ///< false: loss is reported, refinement goes on
  bool use_memory_gates = true;         ///< false: ungated writes every ungated_write_interval frames
  int ungated_write_interval = 5;       ///< the paper's CUTIE default in that ablation
  bool use_adaptive_thresholds = true;  ///< false: every rule's default_value
  bool use_snap = true;                 ///< snap correction (Eq. 2-4)

  // EMA-MAD statistics, fed with stable tracking frames only.
  double statistics_rate = 0.05;
  int statistics_warmup = 10;

  ThresholdRule precision_track{3.0, 0.70, 0.45, 0.90};   ///< tau_P^track: snap, acceptance
  ThresholdRule precision_floor{6.0, 0.40, 0.20, 0.70};   ///< tau_P^floor: loss
  ThresholdRule precision_stagnation{4.0, 0.50, 0.30, 0.60};  ///< tau_P^stag
  ThresholdRule precision_long{1.0, 0.85, 0.60, 0.97};    ///< tau_P^long
  ThresholdRule support_long{1.0, 0.80, 0.50, 0.97};      ///< rho_long
  ThresholdRule precision_short{2.0, 0.75, 0.50, 0.95};   ///< tau_P^short
  ThresholdRule entropy_short{3.0, 0.60, 0.20, 0.90};     ///< tau_H (an upper bound)
  ThresholdRule precision_bank{1.0, 0.85, 0.60, 0.97};    ///< tau_P^bank
  ThresholdRule support_bank{1.0, 0.80, 0.50, 0.97};      ///< rho_bank
  ThresholdRule similarity_offline{3.0, 0.60, 0.30, 0.95};  ///< per-bank retrieval validation
  ThresholdRule similarity_online{3.0, 0.70, 0.30, 0.98};
  /// Recovery acceptance also needs S* above this (not in the paper: see docs/tracker.md).
  ThresholdRule support_accept{3.0, 0.40, 0.20, 0.80};

  double snap_min_area_px = 150.0;  ///< a_snap
  double lost_min_area_px = 40.0;   ///< a_lost
  /// A tracking frame whose pose the ranker scores below this is lost too (its score estimates
  /// the probability that the pose is within 0.1 d; not in the paper). 0: no bound. Chosen on
  /// the dev preset (docs/tracker.md, step 5 of local tracking).
  double lost_below_score = 0.1;
  /// A loss verdict (P below its floor, a mask below a_lost, or the score below
  /// lost_below_score) is declared only when it has held for this many consecutive tracking
  /// frames (not in the paper: docs/tracker.md, step 5 of local tracking). The frames before
  /// keep their pose and write no memory. 1: at once. Chosen on the dev preset.
  int loss_confirm_frames = 2;
  /// The precision floor's loss verdict (Eq. 8) holds only while the ranker scores the pose
  /// below this: a pose the ranker still finds plausible, under a mask that grew onto its
  /// surroundings, is kept (not in the paper: docs/tracker.md, step 5 of local tracking).
  /// 1: the paper's rule, the floor alone. Chosen on the dev preset among 0.1, 0.2, 0.3, 0.5
  /// and 0.7.
  double floor_loss_below_score = 0.3;
  int stagnation_window = 5;        ///< W_stag, frames
  double stagnation_rotation_deg = 2.0;        ///< theta_th
  double stagnation_translation_diameters = 0.03;  ///< d_th, in object diameters
  /// Constant-velocity prediction of the next pose from the last two (1 = full velocity, 0 =
  /// the previous pose, as the paper's refiner starts from).
  double velocity_gain = 1.0;
  double min_search_margin_px = 12.0;  ///< segmenter search window beyond the predicted crop
  /// The 2D stream's motion prior (docs/tracker.md, "Flow prior"): the predicted pose is moved
  /// across the viewing ray so that its projected origin follows the median dense flow
  /// (MaskFlow) of the previous pose's silhouette; its depth and rotation stay the
  /// constant-velocity prediction's. false: constant velocity only.
  bool use_flow_prior = false;

  int retrieval_k = 5;              ///< K_ret per bank
  int recovery_masks = 2;           ///< candidate masks that get pose hypotheses
  int search_candidates = 8;        ///< blobs taken from the segmenter's whole-frame search
  int fallback_k = 12;              ///< offline templates tried when no candidate passes its bank
  /// A recovery hypothesis whose refinement moved farther than this from its initial
  /// translation (in object diameters) is discarded as diverged.
  double max_recovery_shift_diameters = 1.0;
  /// Coarse, then finished refinement of recovery hypotheses (docs/tracker.md, "Finished
  /// hypotheses"): every hypothesis gets at most this many extra finest-level refiner
  /// iterations (-1: the refiner's max_final_iterations), and the finish_hypotheses best ranked
  /// of them the rest of the refiner's, from where they stopped, and are ranked again.
  int recovery_final_iterations = -1;
  int finish_hypotheses = 0;
  /// Recovery first re-tries the last pose before the loss against a mask propagated around
  /// it (not in the paper: docs/tracker.md).
  bool local_hypothesis = true;
  /// A refined pose whose P is lower than the prediction's by more than this is replaced by
  /// the prediction (not in the paper: docs/tracker.md).
  double refinement_tolerance = 0.05;
  /// A recovery needs at least this share of the hypothesis' rendered pixels with depth to
  /// agree with the observed depth (the ranker's depth-inlier cue; not in the paper).
  double accept_min_depth_inliers = 0.5;
  /// A recovery also needs the ranker's score (its estimate of the probability that the
  /// hypothesis is correct, once fitted: `rrbench fit ranker`) at least this (0: no bound).
  double accept_min_score = 0.5;
  /// Recovery work logged per recovering frame in signals.recovery (docs/episode_format.md):
  /// at most this many hypotheses (0: no log). Regions are logged up to search_candidates + 1.
  int log_recovery_hypotheses = 32;
  /// Recovery searches the frame with the Detector (docs/tracker.md, "Detector"): its views are
  /// the online anchors, written under the bank gate (Eq. 7). false: the segmenter's
  /// whole-frame blob search and dual-bank retrieval only (as before the detector).
  bool use_detector = true;
  int detect_hypotheses = 2;  ///< best detections per frame that get a pose hypothesis
  /// Recovery also searches object-sized surfaces of the depth image (docs/tracker.md, "Depth
  /// proposals"): the best depth_proposal_regions of them each get the detector's best match
  /// inside them and the newest verified view's pose moved onto them.
  bool use_depth_proposals = true;
  int depth_proposal_regions = 3;
  /// The predicted search region: a square of this many expected object sizes about the
  /// position extrapolated from the image motion before the loss, grown by the motion.
  double detect_region_sizes = 5.0;
  /// The best detection's mask also gets the dual-bank retrieval's hypotheses (Eq. 10-11) that
  /// pass their bank's threshold (no fallback sweep).
  bool detect_retrieval = true;
  /// When the detector finds nothing, the segmenter's blob search and retrieval run on every
  /// this many-th recovering frame only (they cost about 80 ms).
  int detect_fallback_interval = 4;
  /// Resampled pixels the detector may search per recovering frame (its cost: about 0.12 ms
  /// per 1000 on one core, plus a little per template). Half goes to the predicted region
  /// (shrunk about its centre when larger), half to the next square tile of the whole frame,
  /// which is cut into as many tiles as that half needs (the match's cost amortised over
  /// frames; full_frame_search false: the region only).
  double detect_budget_px = 80000.0;
  bool full_frame_search = true;
  /// A detection recovery is accepted at once on strong evidence (P* and S* this far above
  /// their thresholds and depth inliers >= strong_depth_inliers); otherwise after
  /// confirm_frames consecutive frames whose accepted hypotheses agree (within
  /// confirm_translation_diameters and confirm_rotation_deg).
  double strong_margin = 0.1;
  double strong_depth_inliers = 0.8;
  int confirm_frames = 2;
  /// Weak candidates confirmed by time (not in the paper: docs/tracker.md, "Confirmation"):
  /// when no hypothesis passes acceptance, one with P and S above their thresholds and a score
  /// of at least weak_accept_min_score (the depth-inlier bound waived) is accepted once
  /// weak_confirm_frames consecutive frames give agreeing ones (within
  /// confirm_translation_diameters and confirm_rotation_deg). weak_accept_min_score 0: off.
  /// Chosen on the dev preset.
  double weak_accept_min_score = 0.3;
  int weak_confirm_frames = 2;
  /// Consensus acceptance (not in the paper; docs/tracker.md, "Consensus"): a recovery
  /// hypothesis that at least consensus_supporters others (of other starts: the local pose,
  /// detections, depth proposals, retrieval, turns) agree with after refinement, within
  /// confirm_translation_diameters and confirm_rotation_deg, is accepted at once when its score
  /// is at least consensus_min_score, S* > rho_accept and its identity cue at least
  /// consensus_min_identity; the precision bound and the depth-inlier bound are waived.
  /// 0: off.
  int consensus_supporters = 3;
  double consensus_min_score = 0.3;
  double consensus_min_identity = 0.8;
  /// A recovery (normal or weak) also needs the identity cue at least this: the Bhattacharyya
  /// similarity of the hue-saturation histogram under the hypothesis' silhouette to that of the
  /// target in the first frame (not in the paper: docs/tracker.md, "Confirmation"). 0: off.
  /// Chosen on the dev preset among 0, 0.6 and 0.7.
  double accept_min_identity = 0.6;
  double confirm_translation_diameters = 0.5;
  double confirm_rotation_deg = 30.0;
  /// Turned hypotheses (not in the paper: docs/tracker.md, "Turned hypotheses"): the best
  /// turn_hypotheses ranked recovery hypotheses are also ranked, unrefined and against the same
  /// mask, turned about the centre of the model's bounding box by 90, 180 and 270 degrees about
  /// each box axis whose two other extents agree within turn_extent_tolerance (a relative
  /// difference: a square section, such as a quadcopter's or a can's). Geometry alone cannot tell these turns
  /// apart (the refiner converges on any of them); the colour cue can. 0: off. Chosen on the dev
  /// preset among 0, 2 and 4.
  int turn_hypotheses = 2;
  double turn_extent_tolerance = 0.1;
  int bank_write_interval = 10;     ///< frames between online anchors
  int similarity_probe_interval = 10;  ///< frames between retrieval-similarity samples

  void Check(const std::string& source = "rrtrack") const;
  nlohmann::json ToJson() const;
  static RRTrackOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// RRTrack, robust and recoverable 6D tracking (the paper's Fig. 2): a closed 2D-6D loop in
/// which the segmenter's mask M_t and the refined pose's rendered mask R_t verify each other
/// (P_t, S_t, H_t), snap correction re-centres a drifting pose on the mask, quality gates decide
/// what reaches the segmenter's memories and the online bank, EMA-MAD statistics of stable
/// frames set every threshold, and on loss or stagnation a dual-bank retrieval proposes poses
/// that are refined, ranked and accepted only when their rendered mask explains the observation.
class RRTrackTracker : public Tracker {
 public:
  /// `viewpoint_model` must have been built for `object.mesh`; `offline_bank` (optional) is the
  /// object's offline template bank, shared between episodes (built here when null). Throws
  /// InputError when `init.visible_mask` has no pixel (nothing to learn the appearance from).
  RRTrackTracker(const ObjectModel& object, const TrackerInit& init, const RRTrackOptions& options,
                 std::shared_ptr<const ViewpointModel> viewpoint_model,
                 std::shared_ptr<const TemplateBank> offline_bank = nullptr);

  std::string name() const override { return "rrtrack"; }
  TrackResult Track(const Frame& frame) override;

 private:
  struct Hypothesis;
  struct RecoveryAttempt;
  struct CandidateRegion;
  TrackResult TrackLocally(const Frame& frame);
  /// Recovery (the paper's Sec. III-E), in stages, each adding to `attempt`: the local
  /// hypothesis, the candidate regions ranked by bank similarity, the retrieval hypotheses of
  /// the best regions, acceptance, and the log of all of it in the result's signals.
  TrackResult Recover(const Frame& frame);
  void TryLocalHypothesis(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  std::vector<CandidateRegion> RankCandidateRegions(const Frame& frame, RecoveryAttempt& attempt,
                                                    TrackResult& result) const;
  /// The detector's stage: the predicted region and one strip of the frame searched, each of
  /// the best detect_hypotheses detections turned into a pose from its view (rotation with
  /// viewpoint compensation, translation from the box and the depth or the scale).
  void TryDetections(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  /// The depth proposals' stage (see RRTrackOptions::use_depth_proposals).
  void TryDepthProposals(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  /// A detection turned into a pose from its view (rotation with viewpoint compensation,
  /// translation from the box and the depth or the scale) and considered; the index of its
  /// mask in attempt.masks, -1 when it gave none.
  int ConsiderDetection(const Frame& frame, const Detection& detection, int region_index, RecoveryAttempt& attempt,
                        TrackResult& result);
  /// The dual-bank retrieval's hypotheses that pass their bank's threshold (no fallback) on
  /// attempt.masks[mask_index]: rotations no view holds.
  void TryRetrievalOnMask(const Frame& frame, int mask_index, int region_index, RecoveryAttempt& attempt,
                          TrackResult& result);
  /// `initial` rendered, the segmenter's mask propagated about it and the pose considered
  /// against that mask; the mask's index in attempt.masks, -1 when too small.
  int ConsiderAt(const Frame& frame, const Rigid3d& initial, int region_index, const char* source, double similarity,
                 RecoveryAttempt& attempt, TrackResult& result);
  /// Adds the verified observation as a detector view (the online anchor's twin).
  void AddDetectorView(const Frame& frame, const cv::Mat& mask, const Rigid3d& cam_from_obj, TrackResult* result);
  /// `allow_fallback`: when no template passes its bank's threshold, the wider offline sweep.
  void TryRetrievalHypotheses(const Frame& frame, const CandidateRegion& region, RecoveryAttempt& attempt,
                              TrackResult& result, bool allow_fallback = true);
  /// Refines, renders and ranks one hypothesis against the region it came from.
  void Consider(const Frame& frame, const Rigid3d& initial, const Segmentation& mask, int region,
                const char* source, double similarity, RecoveryAttempt& attempt, TrackResult& result);
  /// Ranks attempt.hypotheses.back() against its mask: the ranker's cues and the identity cue.
  void RankLast(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  /// The ranker's score and the identity cue of hypothesis `index`, against its own mask.
  void Rank(const Frame& frame, RecoveryAttempt& attempt, int index, TrackResult& result);
  /// Whether hypothesis `index`'s refinement ran farther from its initial pose than
  /// max_recovery_shift_diameters (never for the local hypothesis).
  bool Diverged(const RecoveryAttempt& attempt, int index) const;
  /// The best-ranked `count` hypotheses that did not diverge, best first.
  static std::vector<int> BestRanked(const RecoveryAttempt& attempt, int count);
  /// The rest of the refiner's iterations for the finish_hypotheses best-ranked hypotheses.
  void FinishHypotheses(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  /// The best turn_hypotheses ranked hypotheses turned by the model's near-symmetries (turns_).
  void TryTurnedHypotheses(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result);
  /// The index of the accepted hypothesis (Eq. 12 and our additions), -1 when none passes;
  /// *by_consensus: it passed by consensus alone.
  int Accept(const RecoveryAttempt& attempt, double tau_track, double rho_accept, bool* by_consensus) const;
  /// Sets each hypothesis' supporters (RRTrackOptions::consensus_supporters).
  void CountSupporters(RecoveryAttempt& attempt) const;
  nlohmann::json RecoveryLog(const RecoveryAttempt& attempt, int accepted) const;
  Rigid3d Predict() const;
  /// Refines from `initial`, renders the result and compares it with `observed`.
  Hypothesis Evaluate(const Frame& frame, const Rigid3d& initial, const Segmentation& observed,
                      std::map<std::string, double>& module_ms, const RefineSchedule& schedule = {});
  /// The translation-only proposal of Eq. (3)-(4) from the mask and the depth inside it.
  std::optional<Rigid3d> SnapProposal(const Frame& frame, const Segmentation& observed,
                                      const Rigid3d& previous) const;
  void WriteMemories(const Frame& frame, const Segmentation& observed, const Hypothesis& verified,
                     TrackResult& result);
  double Threshold(const EmaMad& statistic, const ThresholdRule& rule, bool upper = false) const;

  RRTrackOptions options_;
  double diameter_;
  double bounding_radius_;
  Eigen::Vector3d center_in_obj_;
  PoseRefiner refiner_;
  MaskRenderer mask_renderer_;
  Ranker ranker_;
  std::unique_ptr<Segmenter> segmenter_;
  std::shared_ptr<const TemplateBank> offline_bank_;
  TemplateBank online_bank_;

  EmaMad precision_, support_, entropy_, offline_similarity_, online_similarity_;
  bool lost_ = false;
  int frame_index_ = 0;
  int last_anchor_frame_ = -1000000;
  int last_probe_frame_ = -1000000;
  std::deque<Rigid3d> history_;  ///< recent output poses, newest last (velocity, stagnation)
  /// The rendered area (full-resolution px) and origin depth of the last well-tracked view:
  /// the scale reference for a depth guess where the sensor gives none.
  double reference_area_px_ = 1.0;
  double reference_depth_ = 0.0;

  std::unique_ptr<PosedDetector> detector_;  ///< the views carry the poses they were seen at
  /// The last stable frames' mask box centres and sizes (px), newest last: the image motion
  /// the search region is extrapolated with.
  struct Sighting {
    int frame = 0;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double size_px = 0.0;
  };
  std::deque<Sighting> sightings_;
  int recovering_frames_ = 0;  ///< recovery frames since the loss (selects the strip)
  int loss_verdicts_ = 0;      ///< consecutive tracking frames with a loss verdict
  /// The weak candidate of the last recovering frame and the consecutive frames that agreed.
  std::optional<Rigid3d> weak_pending_;
  int weak_frames_ = 0;
  /// The model's near-symmetric turns (obj_from_obj rotations about box_center_in_obj_) and the
  /// centre of its bounding box (RRTrackOptions::turn_hypotheses).
  std::vector<Eigen::Matrix3d> turns_;
  Eigen::Vector3d box_center_in_obj_ = Eigen::Vector3d::Zero();
  /// The target's colours in the first frame (the identity cue's reference).
  HueSaturationHistogram identity_;
  /// A detection recovery waiting for confirmation: its pose and the frames that agreed.
  std::optional<Rigid3d> pending_;
  int pending_frames_ = 0;
  /// The flow prior's inputs: this frame and the previous one in grey, and the silhouette of
  /// the pose output there (empty when it was not tracked).
  MaskFlow flow_;
  cv::Mat gray_;
  cv::Mat previous_gray_;
  cv::Mat previous_silhouette_;
  cv::Mat silhouette_;  ///< the silhouette of this frame's output pose, set by TrackLocally
};

}  // namespace rrbench
