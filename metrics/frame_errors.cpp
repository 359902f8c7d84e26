#include "metrics/frame_errors.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <tbb/parallel_for.h>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"

namespace rrbench::metrics {

namespace {

const char* const kHeader =
    "scene_id,episode_id,im_id,obj_id,family,visib_fract,diameter_mm,has_estimate,add_mm,adds_mm,"
    "add_point_recall,adds_point_recall,rotation_error_deg,translation_error_mm,time_s,state";
constexpr int kColumns = 16;

std::string Number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

double ParseDouble(const std::string& text, const std::string& file, const std::string& field) {
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || std::isnan(value)) {
    throw InputError(file, field, "a number (got \"" + text + "\")");
  }
  return value;
}

Rigid3d InMillimetres(const Rigid3d& pose, const std::optional<Eigen::Vector3d>& file_translation_mm) {
  return Rigid3d(pose.rotation, file_translation_mm ? *file_translation_mm : Eigen::Vector3d(pose.translation * 1000.0));
}

}  // namespace

ObjectModel ObjectModelFromMetres(std::vector<Eigen::Vector3d> points, double diameter) {
  std::vector<Eigen::Vector3d> points_mm;
  points_mm.reserve(points.size());
  for (const Eigen::Vector3d& point : points) points_mm.push_back(1000.0 * point);
  return ObjectModel{ModelPoints(std::move(points)), diameter, ModelPoints(std::move(points_mm)), 1000.0 * diameter};
}

void ErrorOptions::Check() const {
  if (!(point_threshold_fraction > 0.0) || !std::isfinite(point_threshold_fraction)) {
    throw InputError("", "point_threshold_fraction", "a finite number > 0");
  }
}

std::vector<FrameErrorRecord> ComputeFrameErrors(const GroundTruth& truth,
                                                 const std::map<int, ObjectModel>& models,
                                                 const MatchedResults& results,
                                                 const ErrorOptions& options) {
  options.Check();
  std::vector<FrameErrorRecord> records;
  std::vector<const GtFrame*> frames;
  std::vector<const FrameResult*> estimates;
  for (const GtEpisode& episode : truth.episodes) {
    const auto model = models.find(episode.info.obj_id);
    if (model == models.end()) {
      throw InputError("", "models", "a model of obj_id " + std::to_string(episode.info.obj_id));
    }
    for (const GtFrame& frame : episode.frames) {
      FrameErrorRecord record;
      record.scene_id = episode.scene_id;
      record.episode_id = episode.info.episode_id;
      record.im_id = frame.im_id;
      record.obj_id = episode.info.obj_id;
      record.family = episode.family;
      record.visib_fract = frame.visib_fract;
      record.diameter_mm = model->second.diameter_mm;
      const auto result = results.by_frame.find({episode.scene_id, episode.info.episode_id, frame.im_id});
      const FrameResult* estimate = result == results.by_frame.end() ? nullptr : &result->second;
      if (estimate) {
        record.time_s = estimate->time_s;
        record.state = estimate->state;
      }
      records.push_back(record);
      frames.push_back(&frame);
      estimates.push_back(estimate && estimate->cam_from_obj ? estimate : nullptr);
    }
  }
  // Frames are independent; each task writes its own record.
  tbb::parallel_for(size_t(0), records.size(), [&](size_t i) {
    FrameErrorRecord& record = records[i];
    if (!estimates[i]) {
      record.error = MissingEstimateError();
      return;
    }
    record.has_estimate = true;
    // In the files' millimetres: a distance of exactly 0.1 d there is a tie, as bop_toolkit sees it.
    record.error = ComputePoseError(models.at(record.obj_id).points_mm,
                                    InMillimetres(frames[i]->cam_from_obj, frames[i]->file_translation_mm),
                                    InMillimetres(*estimates[i]->cam_from_obj, estimates[i]->file_translation_mm),
                                    options.point_threshold_fraction * record.diameter_mm);
  });
  return records;
}

void WriteFrameErrorsCsv(const std::vector<FrameErrorRecord>& records, const std::filesystem::path& path,
                         const std::string& comment) {
  std::string text = "# " + comment + "\n" + kHeader + "\n";
  for (const FrameErrorRecord& r : records) {
    text += std::to_string(r.scene_id) + "," + std::to_string(r.episode_id) + "," + std::to_string(r.im_id) + "," +
            std::to_string(r.obj_id) + "," + r.family + "," + Number(r.visib_fract) + "," + Number(r.diameter_mm) +
            "," + (r.has_estimate ? "1" : "0") + "," + Number(r.error.add) + "," + Number(r.error.adds) + "," +
            Number(r.error.add_point_recall) + "," + Number(r.error.adds_point_recall) + "," +
            Number(r.error.rotation_error * 180.0 / M_PI) + "," + Number(r.error.translation_error) + "," +
            Number(r.time_s) + "," + r.state + "\n";
  }
  WriteFileAtomically(path, text);
}

std::vector<FrameErrorRecord> ReadFrameErrorsCsv(const std::filesystem::path& path, std::string* comment) {
  std::istringstream stream(ReadFileToString(path));
  const std::string file = path.string();
  std::string line;
  std::vector<FrameErrorRecord> records;
  int line_number = 0;
  bool header_seen = false;
  while (std::getline(stream, line)) {
    ++line_number;
    if (line.rfind("# ", 0) == 0 && line_number == 1) {
      if (comment) *comment = line.substr(2);
      continue;
    }
    if (!header_seen) {
      if (line != kHeader) throw InputError(file, "line " + std::to_string(line_number), std::string("the header ") + kHeader);
      header_seen = true;
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream columns(line);
    while (std::getline(columns, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    const std::string where = "line " + std::to_string(line_number);
    if (cells.size() != kColumns) throw InputError(file, where, std::to_string(kColumns) + " columns");
    FrameErrorRecord r;
    r.scene_id = static_cast<int>(ParseDouble(cells[0], file, where));
    r.episode_id = static_cast<int>(ParseDouble(cells[1], file, where));
    r.im_id = static_cast<int>(ParseDouble(cells[2], file, where));
    r.obj_id = static_cast<int>(ParseDouble(cells[3], file, where));
    r.family = cells[4];
    r.visib_fract = ParseDouble(cells[5], file, where);
    r.diameter_mm = ParseDouble(cells[6], file, where);
    r.has_estimate = cells[7] == "1";
    r.error.add = ParseDouble(cells[8], file, where);
    r.error.adds = ParseDouble(cells[9], file, where);
    r.error.add_point_recall = ParseDouble(cells[10], file, where);
    r.error.adds_point_recall = ParseDouble(cells[11], file, where);
    r.error.rotation_error = ParseDouble(cells[12], file, where) * M_PI / 180.0;
    r.error.translation_error = ParseDouble(cells[13], file, where);
    r.time_s = ParseDouble(cells[14], file, where);
    r.state = cells[15];
    records.push_back(r);
  }
  if (!header_seen) throw InputError(file, "", std::string("the header ") + kHeader);
  return records;
}

}  // namespace rrbench::metrics
