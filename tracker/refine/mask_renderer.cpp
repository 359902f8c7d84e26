#include "tracker/refine/mask_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/render/renderer.h"

namespace rrbench {

void MaskRendererOptions::Check(const std::string& source) const {
  if (!(scale > 0.0 && scale <= 1.0)) throw InputError(source, "scale", "expected a number in (0, 1]");
  if (margin_px < 0) throw InputError(source, "margin_px", "expected >= 0");
}

nlohmann::json MaskRendererOptions::ToJson() const {
  return {{"scale", scale}, {"margin_px", margin_px}};
}

MaskRendererOptions MaskRendererOptions::FromJson(const nlohmann::json& json,
                                                  const std::string& source) {
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectUnknownKeys({"scale", "margin_px"});
  MaskRendererOptions options;
  reader.Read("scale", options.scale);
  reader.Read("margin_px", options.margin_px);
  options.Check(source);
  return options;
}

cv::Rect MaskRender::FullResolutionRoi() const {
  const int x0 = static_cast<int>(std::floor(roi_scaled.x / scale));
  const int y0 = static_cast<int>(std::floor(roi_scaled.y / scale));
  const int x1 = static_cast<int>(std::ceil((roi_scaled.x + roi_scaled.width) / scale));
  const int y1 = static_cast<int>(std::ceil((roi_scaled.y + roi_scaled.height) / scale));
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

struct MaskRenderer::Impl {
  explicit Impl(const Mesh& mesh)
      : scene([] {
          EmbreeSceneOptions options;
          options.thread_count = 1;
          return options;
        }()),
        mesh_index(scene.AddMesh(mesh, "mask renderer mesh")),
        renderer(scene, [] {
          RendererOptions options;
          options.thread_count = 1;
          return options;
        }()) {
    const Eigen::AlignedBox3d box = BoundingBox(mesh.vertices);
    for (int i = 0; i < 8; ++i) {
      corners[i] = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    }
  }
  EmbreeScene scene;
  int mesh_index;
  Renderer renderer;
  Eigen::Vector3d corners[8];
};

MaskRenderer::MaskRenderer(const Mesh& mesh, const MaskRendererOptions& options)
    : impl_(std::make_unique<Impl>(mesh)), options_(options) {
  options_.Check();
}

MaskRenderer::~MaskRenderer() = default;

MaskRender MaskRenderer::Render(const Rigid3d& cam_from_obj, const Intrinsics& camera,
                                const std::optional<cv::Rect>& roi) const {
  MaskRender render;
  render.scale = options_.scale;
  const cv::Rect image(0, 0, camera.width, camera.height);
  cv::Rect crop;
  if (roi) {
    crop = *roi & image;
  } else {
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (const Eigen::Vector3d& corner : impl_->corners) {
      const Eigen::Vector3d p = cam_from_obj * corner;
      if (p.z() <= 1e-3) return render;  // behind or at the camera: no silhouette to compare
      const Eigen::Vector2d u = camera.Project(p);
      x0 = std::min(x0, u.x()), y0 = std::min(y0, u.y());
      x1 = std::max(x1, u.x()), y1 = std::max(y1, u.y());
    }
    const double m = options_.margin_px;
    x0 = std::max(x0 - m, -1.0), y0 = std::max(y0 - m, -1.0);
    x1 = std::min(x1 + m, camera.width + 1.0), y1 = std::min(y1 + m, camera.height + 1.0);
    if (x1 <= x0 || y1 <= y0) return render;
    crop = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                    cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1)) &
           image;
  }
  if (crop.area() == 0) return render;
  const double s = options_.scale;
  const Intrinsics scaled = camera.Scaled(s);
  render.roi_scaled =
      cv::Rect(cv::Point(static_cast<int>(std::floor(crop.x * s)), static_cast<int>(std::floor(crop.y * s))),
               cv::Point(static_cast<int>(std::ceil((crop.x + crop.width) * s)),
                         static_cast<int>(std::ceil((crop.y + crop.height) * s)))) &
      cv::Rect(0, 0, scaled.width, scaled.height);
  if (render.roi_scaled.area() == 0) return render;
  render.intrinsics = scaled;
  render.intrinsics.cx -= render.roi_scaled.x;
  render.intrinsics.cy -= render.roi_scaled.y;
  render.intrinsics.width = render.roi_scaled.width;
  render.intrinsics.height = render.roi_scaled.height;
  render.depth = impl_->renderer.RenderObjectDepth(impl_->mesh_index, cam_from_obj, render.intrinsics);
  cv::compare(render.depth, 0.0, render.mask, cv::CMP_GT);
  render.area = cv::countNonZero(render.mask);
  return render;
}

cv::Mat SampleOnGrid(const cv::Mat& full_resolution_mask, const MaskRender& render) {
  cv::Mat grid(render.roi_scaled.height, render.roi_scaled.width, CV_8U, cv::Scalar(0));
  for (int j = 0; j < grid.rows; ++j) {
    const int y = static_cast<int>(std::floor((render.roi_scaled.y + j + 0.5) / render.scale - 0.5 + 0.5));
    if (y < 0 || y >= full_resolution_mask.rows) continue;
    for (int i = 0; i < grid.cols; ++i) {
      const int x = static_cast<int>(std::floor((render.roi_scaled.x + i + 0.5) / render.scale - 0.5 + 0.5));
      if (x < 0 || x >= full_resolution_mask.cols) continue;
      if (full_resolution_mask.at<uchar>(y, x)) grid.at<uchar>(j, i) = 255;
    }
  }
  return grid;
}

MaskAgreement CompareMasks(const cv::Mat& observed, const cv::Mat& rendered) {
  CV_Assert(observed.type() == CV_8U && rendered.type() == CV_8U && observed.size() == rendered.size());
  MaskAgreement agreement;
  int both = 0;
  for (int y = 0; y < observed.rows; ++y) {
    for (int x = 0; x < observed.cols; ++x) {
      const bool m = observed.at<uchar>(y, x) != 0, r = rendered.at<uchar>(y, x) != 0;
      agreement.observed_area += m;
      agreement.rendered_area += r;
      both += m && r;
    }
  }
  const int either = agreement.observed_area + agreement.rendered_area - both;
  agreement.precision = agreement.observed_area > 0 ? double(both) / agreement.observed_area : 0.0;
  agreement.support = agreement.rendered_area > 0 ? double(both) / agreement.rendered_area : 0.0;
  agreement.iou = either > 0 ? double(both) / either : 0.0;
  return agreement;
}

void UpsampleOnto(const MaskRender& render, const cv::Rect& crop, cv::Mat out) {
  for (int y = crop.y; y < crop.y + crop.height; ++y) {
    const int j = static_cast<int>(std::floor((y + 0.5) * render.scale)) - render.roi_scaled.y;
    if (j < 0 || j >= render.mask.rows) continue;
    const uchar* row = render.mask.ptr<uchar>(j);
    uchar* destination = out.ptr<uchar>(y - crop.y);
    for (int x = crop.x; x < crop.x + crop.width; ++x) {
      const int i = static_cast<int>(std::floor((x + 0.5) * render.scale)) - render.roi_scaled.x;
      if (i >= 0 && i < render.mask.cols) destination[x - crop.x] = row[i];
    }
  }
}

cv::Rect RenderCrop(const MaskRender& render, const cv::Size& size) {
  if (render.empty()) return {};
  return render.FullResolutionRoi() & cv::Rect(0, 0, size.width, size.height);
}

cv::Rect SilhouetteBox(const MaskRender& render) {
  if (render.empty()) return {};
  const cv::Rect grid = cv::boundingRect(render.mask);
  const double s = render.scale;
  return cv::Rect(cv::Point(static_cast<int>(std::floor((render.roi_scaled.x + grid.x) / s)),
                            static_cast<int>(std::floor((render.roi_scaled.y + grid.y) / s))),
                  cv::Point(static_cast<int>(std::ceil((render.roi_scaled.x + grid.x + grid.width) / s)),
                            static_cast<int>(std::ceil((render.roi_scaled.y + grid.y + grid.height) / s))));
}

cv::Mat FullResolutionMask(const MaskRender& render, const cv::Size& size) {
  cv::Mat full(size, CV_8U, cv::Scalar(0));
  const cv::Rect crop = RenderCrop(render, size);
  if (!crop.empty()) UpsampleOnto(render, crop, full(crop));
  return full;
}

}  // namespace rrbench
