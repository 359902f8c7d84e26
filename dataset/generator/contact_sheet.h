#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace rrbench {

/// Options of a contact sheet.
struct ContactSheetOptions {
  int columns = 4;
  int rows = 4;
  int tile_width = 240;  ///< pixels; the tile height follows the image's aspect ratio
};

/// A PNG montage of a generated scene folder, so that a person sees what was made without a
/// viewer: evenly spaced frames plus each event's last-visible and reappear frames, every visible
/// mask outlined in its object's colour, event frames framed in red with their kind, each tile
/// labelled with its image id. Reads scene_camera.json, scene_gt.json, rgb/, mask_visib/ and
/// episodes.json (events are left out when it is missing). Returns the montage (8-bit BGR).
cv::Mat MakeContactSheet(const std::filesystem::path& scene_dir, const ContactSheetOptions& options = {});

}  // namespace rrbench
