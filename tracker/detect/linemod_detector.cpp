#include "tracker/detect/linemod_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/linemod.hpp>
#include <sstream>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
namespace {

const char* const kClass = "object";
// Spreading T per pyramid level. A searched image's sides must divide by T at every level
// (by 4 and 2 * 8 = 16), and its width by 32: cv::linemod's SSE code reads the second level's
// rows 16 bytes at a time and crashes (SIGSEGV, no assertion) on other widths.
const std::vector<int> kPyramidT = {4, 8};
constexpr int kWidthDivisor = 32;
constexpr int kHeightDivisor = 16;

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

int RoundUp(int value, int divisor) { return (value + divisor - 1) / divisor * divisor; }

}  // namespace

void LineModDetectorOptions::Check(const std::string& source) const {
  if (!(canonical_size_px >= 8.0 && canonical_size_px <= 256.0)) {
    throw InputError(source, "canonical_size_px", "expected a number in [8, 256]");
  }
  if (template_scales.empty()) throw InputError(source, "template_scales", "expected at least one scale");
  for (double scale : template_scales) {
    if (!(scale >= 0.25 && scale <= 4.0)) throw InputError(source, "template_scales", "expected scales in [0.25, 4]");
  }
  if (!(min_search_factor > 0.0 && min_search_factor <= max_search_factor && max_search_factor <= 8.0)) {
    throw InputError(source, "min_search_factor", "expected 0 < min_search_factor <= max_search_factor <= 8");
  }
  if (!(features_per_px > 0.0)) throw InputError(source, "features_per_px", "expected > 0");
  if (min_features < 4) throw InputError(source, "min_features", "expected >= 4");
  if (max_features < min_features || max_features > 8191) {
    throw InputError(source, "max_features", "expected an integer in [min_features, 8191]");
  }
  if (!(weak_threshold > 0.0 && weak_threshold <= strong_threshold)) {
    throw InputError(source, "weak_threshold", "expected 0 < weak_threshold <= strong_threshold");
  }
  if (!(min_similarity > 0.0 && min_similarity <= 1.0)) {
    throw InputError(source, "min_similarity", "expected a number in (0, 1]");
  }
  if (rerank_count < 1) throw InputError(source, "rerank_count", "expected >= 1");
  if (!(color_weight >= 0.0 && color_weight <= 1.0)) throw InputError(source, "color_weight", "expected a number in [0, 1]");
  if (!(nms_iou >= 0.0 && nms_iou <= 1.0)) throw InputError(source, "nms_iou", "expected a number in [0, 1]");
  if (max_detections < 1) throw InputError(source, "max_detections", "expected >= 1");
  if (max_views < 1) throw InputError(source, "max_views", "expected >= 1");
  if (crop_padding_px < 0) throw InputError(source, "crop_padding_px", "expected >= 0");
}

nlohmann::json LineModDetectorOptions::ToJson() const {
  return {{"canonical_size_px", canonical_size_px}, {"template_scales", template_scales},
          {"min_search_factor", min_search_factor}, {"max_search_factor", max_search_factor},
          {"features_per_px", features_per_px},     {"min_features", min_features},
          {"max_features", max_features},           {"weak_threshold", weak_threshold},
          {"strong_threshold", strong_threshold},   {"min_similarity", min_similarity},
          {"rerank_count", rerank_count},           {"color_weight", color_weight},
          {"nms_iou", nms_iou},                     {"max_detections", max_detections},
          {"max_views", max_views},                 {"crop_padding_px", crop_padding_px}};
}

LineModDetectorOptions LineModDetectorOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  LineModDetectorOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("canonical_size_px", options.canonical_size_px);
  reader.Read("template_scales", options.template_scales);
  reader.Read("min_search_factor", options.min_search_factor);
  reader.Read("max_search_factor", options.max_search_factor);
  reader.Read("features_per_px", options.features_per_px);
  reader.Read("min_features", options.min_features);
  reader.Read("max_features", options.max_features);
  reader.Read("weak_threshold", options.weak_threshold);
  reader.Read("strong_threshold", options.strong_threshold);
  reader.Read("min_similarity", options.min_similarity);
  reader.Read("rerank_count", options.rerank_count);
  reader.Read("color_weight", options.color_weight);
  reader.Read("nms_iou", options.nms_iou);
  reader.Read("max_detections", options.max_detections);
  reader.Read("max_views", options.max_views);
  reader.Read("crop_padding_px", options.crop_padding_px);
  options.Check(source);
  return options;
}

/// One template: LINE-MOD's pyramid of it and where the view's object sits relative to it.
struct TemplateRecord {
  std::vector<cv::linemod::Template> pyramid;
  int slot = 0;        ///< index in Impl::views
  double scale = 1.0;  ///< its template scale
  /// The object's box relative to the top-left of the template's feature box (what a match
  /// reports), template pixels; its mask over that box.
  cv::Rect object_box;
  cv::Mat object_mask;
};

struct LineModView {
  int view = -1;
  double size_px = 0.0;  ///< sqrt of the mask's box area in its source image
  HueSaturationHistogram color;
  long age = 0;
};

struct LineModDetector::Impl {
  cv::Ptr<cv::linemod::ColorGradient> modality;
  cv::Ptr<cv::linemod::Detector> detector;
  std::vector<TemplateRecord> templates;  ///< index = LINE-MOD template id
  std::vector<LineModView> views;
  long clock = 0;

  explicit Impl(const LineModDetectorOptions& options) {
    modality = cv::makePtr<cv::linemod::ColorGradient>(static_cast<float>(options.weak_threshold),
                                                       static_cast<size_t>(options.max_features),
                                                       static_cast<float>(options.strong_threshold));
    Rebuild();
  }
  /// A fresh cv::linemod::Detector holding `templates` (LINE-MOD cannot remove a template).
  void Rebuild() {
    detector = cv::makePtr<cv::linemod::Detector>(std::vector<cv::Ptr<cv::linemod::Modality>>{modality}, kPyramidT);
    for (const TemplateRecord& record : templates) detector->addSyntheticTemplate(record.pyramid, kClass);
  }
  /// The first pyramid level at which `features` colour-gradient features cannot be taken from
  /// `image` under `mask`; -1 when every level gives them (LINE-MOD's own extraction).
  int FailingLevel(const cv::Mat& image, const cv::Mat& mask, int features) const {
    cv::linemod::ColorGradient probe(modality->weak_threshold, static_cast<size_t>(features), modality->strong_threshold);
    const cv::Ptr<cv::linemod::QuantizedPyramid> pyramid = probe.process(image, mask);
    for (int level = 0; level < static_cast<int>(kPyramidT.size()); ++level) {
      if (level > 0) pyramid->pyrDown();
      cv::linemod::Template extracted;
      if (!pyramid->extractTemplate(extracted)) return level;
    }
    return -1;
  }
  /// The most features level `level` gives (binary search over LINE-MOD's extraction).
  int FeaturesAvailable(const cv::Mat& image, const cv::Mat& mask, int level, int asked) const {
    int low = 0, high = asked;  // low: known to pass at `level` (0 trivially), high: fails
    while (high - low > 1) {
      const int middle = (low + high) / 2;
      cv::linemod::ColorGradient probe(modality->weak_threshold, static_cast<size_t>(middle << level),
                                       modality->strong_threshold);
      const cv::Ptr<cv::linemod::QuantizedPyramid> pyramid = probe.process(image, mask);
      for (int l = 1; l <= level; ++l) pyramid->pyrDown();
      cv::linemod::Template extracted;
      (pyramid->extractTemplate(extracted) ? low : high) = middle;
    }
    return low;
  }
};

LineModDetector::LineModDetector(const LineModDetectorOptions& options) : options_(options) {
  options_.Check();
  impl_ = std::make_unique<Impl>(options_);
}
LineModDetector::~LineModDetector() = default;
LineModDetector::LineModDetector(LineModDetector&&) noexcept = default;
LineModDetector& LineModDetector::operator=(LineModDetector&&) noexcept = default;

double LineModDetector::SearchFactor(double expected_size_px) const {
  return std::clamp(options_.canonical_size_px / expected_size_px, options_.min_search_factor, options_.max_search_factor);
}

int LineModDetector::view_count() const { return static_cast<int>(impl_->views.size()); }
int LineModDetector::template_count() const { return static_cast<int>(impl_->templates.size()); }

ViewOutcome LineModDetector::AddView(const cv::Mat& bgr, const cv::Mat& mask, int view) {
  if (bgr.type() != CV_8UC3 || mask.type() != CV_8U || bgr.size() != mask.size()) {
    throw std::invalid_argument("LineModDetector::AddView: expected CV_8UC3 colour and a CV_8U mask of its size");
  }
  ViewOutcome outcome;
  const cv::Rect box = cv::boundingRect(mask);
  auto refuse_all = [&](const std::string& reason) {
    for (double scale : options_.template_scales) {
      TemplateOutcome refused;
      refused.scale = scale;
      refused.reason = "scale " + Number(scale) + ": " + reason;
      outcome.templates.push_back(refused);
    }
    return outcome;
  };
  if (box.area() == 0) return refuse_all("empty mask");
  if (box.width < 3 || box.height < 3) {
    return refuse_all("object box " + std::to_string(box.width) + "x" + std::to_string(box.height) +
                      " px is under 3 px a side");
  }
  const double size_px = std::sqrt(static_cast<double>(box.area()));

  std::vector<TemplateRecord> added;
  for (double scale : options_.template_scales) {
    TemplateOutcome result;
    result.scale = scale;
    const double factor = options_.canonical_size_px * scale / size_px;
    // The view's box with context, cut from the source and resampled to the template size.
    const int pad = static_cast<int>(std::ceil(options_.crop_padding_px / factor));
    const cv::Rect crop = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
                          cv::Rect(0, 0, bgr.cols, bgr.rows);
    const cv::Size size(std::max(1, static_cast<int>(std::lround(crop.width * factor))),
                        std::max(1, static_cast<int>(std::lround(crop.height * factor))));
    cv::Mat image, object_mask;
    cv::resize(bgr(crop), image, size, 0, 0, factor < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::resize(mask(crop), object_mask, size, 0, 0, cv::INTER_NEAREST);
    cv::threshold(object_mask, object_mask, 0, 255, cv::THRESH_BINARY);

    int features = std::clamp(static_cast<int>(std::lround(options_.features_per_px * options_.canonical_size_px * scale)),
                              options_.min_features, options_.max_features);
    result.features = features;
    int failing = impl_->FailingLevel(image, object_mask, features);
    while (failing >= 0 && features > options_.min_features) {
      features = std::max(options_.min_features, features * 2 / 3);
      failing = impl_->FailingLevel(image, object_mask, features);
    }
    if (failing >= 0) {
      const int asked = features >> failing;
      result.features = features;
      result.reason = "scale " + Number(scale) + ": pyramid level " + std::to_string(failing) + " of the " +
                      std::to_string(size.width) + "x" + std::to_string(size.height) + " px template has " +
                      std::to_string(impl_->FeaturesAvailable(image, object_mask, failing, asked)) +
                      " colour-gradient features under the mask, fewer than the " + std::to_string(asked) +
                      " asked (min_features " + std::to_string(options_.min_features) + " at level 0; gradient above " +
                      Number(options_.strong_threshold) + ")";
      outcome.templates.push_back(result);
      continue;
    }
    impl_->modality->num_features = static_cast<size_t>(features);
    cv::linemod::Detector single(std::vector<cv::Ptr<cv::linemod::Modality>>{impl_->modality}, kPyramidT);
    cv::Rect feature_box;
    if (single.addTemplate({image}, kClass, object_mask, &feature_box) < 0) {
      result.reason = "scale " + Number(scale) + ": cv::linemod::Detector::addTemplate returned -1 although every "
                      "pyramid level gave " + std::to_string(features) + " features";
      outcome.templates.push_back(result);
      continue;
    }
    TemplateRecord record;
    record.pyramid = single.getTemplates(kClass, 0);
    record.scale = scale;
    const cv::Rect object_in_image = cv::boundingRect(object_mask);
    record.object_box = cv::Rect(object_in_image.x - feature_box.x, object_in_image.y - feature_box.y,
                                 object_in_image.width, object_in_image.height);
    record.object_mask = object_mask(object_in_image).clone();
    result.added = true;
    result.features = features;
    added.push_back(std::move(record));
    outcome.templates.push_back(result);
  }
  if (added.empty()) return outcome;

  // A new slot, or the oldest one replaced (LINE-MOD keeps no removal: the detector is rebuilt).
  int slot = static_cast<int>(impl_->views.size());
  if (slot >= options_.max_views) {
    slot = 0;
    for (int i = 1; i < static_cast<int>(impl_->views.size()); ++i) {
      if (impl_->views[i].age < impl_->views[slot].age) slot = i;
    }
    std::vector<TemplateRecord> kept;
    for (TemplateRecord& record : impl_->templates) {
      if (record.slot != slot) kept.push_back(std::move(record));
    }
    impl_->templates = std::move(kept);
    impl_->Rebuild();
  } else {
    impl_->views.emplace_back();
  }
  LineModView& stored = impl_->views[slot];
  stored.view = view;
  stored.size_px = size_px;
  stored.color = HueSaturationHistogram(bgr(box), mask(box));
  stored.age = ++impl_->clock;
  int next_id = static_cast<int>(impl_->templates.size());
  size_t index = 0;
  for (TemplateOutcome& result : outcome.templates) {
    if (!result.added) continue;
    TemplateRecord& record = added[index++];
    record.slot = slot;
    impl_->detector->addSyntheticTemplate(record.pyramid, kClass);
    result.template_id = next_id++;
    impl_->templates.push_back(std::move(record));
  }
  outcome.added = true;
  return outcome;
}

std::vector<Detection> LineModDetector::Detect(const cv::Mat& bgr, const cv::Rect& region,
                                               double expected_size_px) const {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("LineModDetector::Detect: expected CV_8UC3 colour");
  if (!(expected_size_px > 0.0)) throw std::invalid_argument("LineModDetector::Detect: expected_size_px must be > 0");
  std::vector<Detection> detections;
  const cv::Rect roi = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (impl_->templates.empty() || roi.width < 4 || roi.height < 4) return detections;

  const double factor = SearchFactor(expected_size_px);
  const cv::Size resized(std::max(1, static_cast<int>(std::lround(roi.width * factor))),
                         std::max(1, static_cast<int>(std::lround(roi.height * factor))));
  cv::Mat scaled;
  cv::resize(bgr(roi), scaled, resized, 0, 0, factor < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  // Pad: LINE-MOD refines a candidate over 8 cells of T = 4 px around it and clamps (without
  // bounds checks) positions closer to the border than that, so every side gets that border
  // (replicated), the image holds the largest template, and its sides divide by 16.
  int largest_width = 0, largest_height = 0;
  for (const TemplateRecord& record : impl_->templates) {
    largest_width = std::max(largest_width, record.pyramid[0].width);
    largest_height = std::max(largest_height, record.pyramid[0].height);
  }
  const int border = 8 * kPyramidT.front();
  const int width = RoundUp(std::max(resized.width, largest_width) + 2 * border + kWidthDivisor, kWidthDivisor);
  const int height = RoundUp(std::max(resized.height, largest_height) + 2 * border + kHeightDivisor, kHeightDivisor);
  cv::Mat search;
  cv::copyMakeBorder(scaled, search, border, height - resized.height - border, border, width - resized.width - border,
                     cv::BORDER_REPLICATE);

  std::vector<cv::linemod::Match> matches;
  impl_->detector->match({search}, static_cast<float>(100.0 * options_.min_similarity), matches,
                         std::vector<cv::String>{kClass});
  std::sort(matches.begin(), matches.end(), [](const cv::linemod::Match& a, const cv::linemod::Match& b) {
    if (a.similarity != b.similarity) return a.similarity > b.similarity;
    if (a.template_id != b.template_id) return a.template_id < b.template_id;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });

  // Matches as object boxes in search pixels; a loose suppression keeps distinct places.
  struct Candidate {
    cv::Rect box;
    const cv::linemod::Match* match;
  };
  std::vector<Candidate> candidates;
  for (const cv::linemod::Match& match : matches) {
    if (static_cast<int>(candidates.size()) >= options_.rerank_count) break;
    const TemplateRecord& record = impl_->templates[match.template_id];
    const cv::Rect box(match.x - border + record.object_box.x, match.y - border + record.object_box.y,
                       record.object_box.width, record.object_box.height);
    const cv::Point centre(box.x + box.width / 2, box.y + box.height / 2);
    if (centre.x < 0 || centre.y < 0 || centre.x >= resized.width || centre.y >= resized.height) continue;  // padding
    bool overlaps = false;
    for (const Candidate& kept : candidates) {
      if (BoxIou(cv::Rect2d(box), cv::Rect2d(kept.box)) > 0.5) {
        overlaps = true;
        break;
      }
    }
    if (!overlaps) candidates.push_back({box, &match});
  }

  for (const Candidate& candidate : candidates) {
    const cv::linemod::Match& match = *candidate.match;
    const TemplateRecord& record = impl_->templates[match.template_id];
    const LineModView& view = impl_->views[record.slot];
    const cv::Rect inside = candidate.box & cv::Rect(0, 0, resized.width, resized.height);
    double color = 0.0;
    if (inside.area() > 0) {
      const cv::Rect in_mask(inside.x - candidate.box.x, inside.y - candidate.box.y, inside.width, inside.height);
      color = HueSaturationHistogram(scaled(inside), record.object_mask(in_mask)).Similarity(view.color);
    }
    Detection detection;
    detection.box = cv::Rect2d(roi.x + candidate.box.x / factor, roi.y + candidate.box.y / factor,
                               candidate.box.width / factor, candidate.box.height / factor);
    detection.view = view.view;
    detection.template_id = match.template_id;
    detection.scale = std::sqrt(detection.box.area()) / view.size_px;
    detection.similarity = match.similarity / 100.0;
    detection.color = color;
    detection.score = (1.0 - options_.color_weight) * detection.similarity + options_.color_weight * color;
    detections.push_back(detection);
  }
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  return SuppressOverlaps(detections, options_.nms_iou, options_.max_detections);
}

}  // namespace rrbench
