#include "dataset/generator/contact_sheet.h"

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"

namespace rrbench {
namespace {

cv::Scalar ObjectColour(int gt_index) {
  static const cv::Scalar kPalette[] = {{60, 220, 60}, {255, 160, 0}, {220, 60, 220}, {0, 220, 255}, {255, 60, 60}, {60, 60, 255}};
  return kPalette[gt_index % 6];
}

}  // namespace

cv::Mat MakeContactSheet(const std::filesystem::path& scene_dir, const ContactSheetOptions& options) {
  const BopScene scene = ReadBopScene(scene_dir);
  std::vector<int> image_ids;
  for (const auto& [image_id, camera] : scene.cameras) image_ids.push_back(image_id);
  std::map<int, std::string> event_labels;
  std::error_code error;
  if (std::filesystem::exists(scene_dir / "episodes.json", error)) {
    for (const LostReappearEvent& event : ReadSceneEpisodes(scene_dir).events) {
      event_labels[event.last_visible_image] += "last " + EventKindName(event.kind) + " ";
      event_labels[event.reappear_image] += "back ";
    }
  }
  const int tiles = options.columns * options.rows;
  std::set<int> chosen;
  for (const auto& [image_id, label] : event_labels) chosen.insert(image_id);
  const int even = std::max(0, tiles - static_cast<int>(chosen.size()));
  for (int k = 0; k < even && !image_ids.empty(); ++k) {
    chosen.insert(image_ids[static_cast<size_t>(k) * (image_ids.size() - 1) / std::max(even - 1, 1)]);
  }
  std::vector<int> shown(chosen.begin(), chosen.end());
  if (static_cast<int>(shown.size()) > tiles) {
    std::vector<int> reduced;
    for (int k = 0; k < tiles; ++k) reduced.push_back(shown[static_cast<size_t>(k) * (shown.size() - 1) / (tiles - 1)]);
    shown = reduced;
  }
  if (image_ids.empty()) return cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0));
  const Intrinsics& intrinsics = scene.cameras.begin()->second.intrinsics;
  const int tile_height = options.tile_width * intrinsics.height / intrinsics.width;
  cv::Mat sheet(options.rows * tile_height, options.columns * options.tile_width, CV_8UC3, cv::Scalar(30, 30, 30));
  for (size_t k = 0; k < shown.size(); ++k) {
    const int image_id = shown[k];
    cv::Mat rgb = ReadRgb(scene_dir, image_id);
    const auto gt = scene.gt.find(image_id);
    if (gt != scene.gt.end()) {
      for (size_t index = 0; index < gt->second.size(); ++index) {
        const cv::Mat mask = ReadMask(scene_dir, image_id, static_cast<int>(index), true);
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        cv::drawContours(rgb, contours, -1, ObjectColour(static_cast<int>(index)), 2);
      }
    }
    cv::Mat tile;
    cv::resize(rgb, tile, cv::Size(options.tile_width, tile_height), 0, 0, cv::INTER_AREA);
    const auto label = event_labels.find(image_id);
    if (label != event_labels.end()) {
      cv::rectangle(tile, cv::Rect(0, 0, tile.cols, tile.rows), cv::Scalar(0, 0, 255), 4);
      cv::putText(tile, label->second, cv::Point(6, tile.rows - 8), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 255), 1,
                  cv::LINE_AA);
    }
    cv::putText(tile, std::to_string(image_id), cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    const int column = static_cast<int>(k) % options.columns, row = static_cast<int>(k) / options.columns;
    tile.copyTo(sheet(cv::Rect(column * options.tile_width, row * tile_height, options.tile_width, tile_height)));
  }
  return sheet;
}

}  // namespace rrbench
