#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dataset/core/intrinsics.h"
#include "dataset/core/mesh.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// Parameters of the MaskRenderer.
struct MaskRendererOptions {
  double scale = 0.5;  ///< grid resolution relative to the camera (1/2 by default; 1/4 for speed)
  int margin_px = 8;   ///< full-resolution pixels added around the projected bounding box
  void Check(const std::string& source = "mask_renderer") const;
  nlohmann::json ToJson() const;
  static MaskRendererOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A silhouette rendered on a reduced-resolution grid over a crop of the camera image.
///
/// Grid pixel (i, j) has its centre at full-resolution image point
/// ((roi_scaled.x + i + 0.5) / scale - 0.5, (roi_scaled.y + j + 0.5) / scale - 0.5).
struct MaskRender {
  cv::Mat mask;          ///< CV_8U, 255 where the object covers the grid pixel
  cv::Mat depth;         ///< CV_32F, metres, 0 = background
  cv::Rect roi_scaled;   ///< the grid in pixels of the camera scaled by `scale`
  double scale = 1.0;
  Intrinsics intrinsics; ///< of the grid (a scaled, shifted copy of the camera)
  int area = 0;          ///< object pixels on the grid
  bool empty() const { return area == 0; }
  /// Full-resolution rectangle covered by the grid.
  cv::Rect FullResolutionRoi() const;
};

/// Mask agreement of the paper's Eq. (1) on one grid: P = |M n R| / |M|, S = |M n R| / |R|
/// (0 when the denominator is empty), and the IoU.
struct MaskAgreement {
  double precision = 0.0;  ///< P_t
  double support = 0.0;    ///< S_t
  double iou = 0.0;
  int observed_area = 0;
  int rendered_area = 0;
};

/// Renders an object's silhouette at a hypothesised pose, crop-focused and at reduced
/// resolution, with Embree's object-alone path on one thread (no scene commit).
class MaskRenderer {
 public:
  explicit MaskRenderer(const Mesh& mesh, const MaskRendererOptions& options = {});
  ~MaskRenderer();
  MaskRenderer(const MaskRenderer&) = delete;
  MaskRenderer& operator=(const MaskRenderer&) = delete;

  /// The silhouette at `cam_from_obj` (metres) for `camera`. The crop is the projected
  /// bounding box dilated by margin_px, or `roi` (full-resolution pixels) when given; both are
  /// clipped to the image. An object behind the camera or out of view gives an empty render.
  MaskRender Render(const Rigid3d& cam_from_obj, const Intrinsics& camera,
                    const std::optional<cv::Rect>& roi = std::nullopt) const;

  const MaskRendererOptions& options() const { return options_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  MaskRendererOptions options_;
};

/// Samples a full-resolution mask (CV_8U, non-zero = set) at the grid pixel centres of
/// `render`, nearest pixel: the observation on the grid of a rendered mask.
cv::Mat SampleOnGrid(const cv::Mat& full_resolution_mask, const MaskRender& render);

/// Agreement of an observed and a rendered mask on the same grid (both CV_8U, same size).
MaskAgreement CompareMasks(const cv::Mat& observed, const cv::Mat& rendered);

/// A render's grid upsampled (nearest) onto the full-resolution rectangle `crop`, written into
/// `out` (CV_8U, crop-sized, zero beforehand; a view into a larger image is fine).
void UpsampleOnto(const MaskRender& render, const cv::Rect& crop, cv::Mat out);

/// The part of the frame of `size` a render covers (empty for an empty render).
cv::Rect RenderCrop(const MaskRender& render, const cv::Size& size);

/// The full-resolution bounding box of a render's silhouette, its grid cells' edges rounded
/// outwards (empty for an empty render).
cv::Rect SilhouetteBox(const MaskRender& render);

/// The frame-size CV_8U mask of a render (its grid upsampled onto its crop).
cv::Mat FullResolutionMask(const MaskRender& render, const cv::Size& size);

}  // namespace rrbench
