#include "dataset/render/sensor_model.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

/// One numeric or boolean parameter of a parameter struct, for JSON in and out.
struct Field {
  const char* name;
  double* number = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;
};

std::vector<Field> Fields(TofParameters& p) {
  return {{"axial_sigma_base", &p.axial_sigma_base},
          {"axial_sigma_quadratic", &p.axial_sigma_quadratic},
          {"axial_reference", &p.axial_reference},
          {"edge_threshold", &p.edge_threshold},
          {"lateral_sigma_px", &p.lateral_sigma_px},
          {"edge_dropout_probability", &p.edge_dropout_probability},
          {"flying_pixel_probability", &p.flying_pixel_probability},
          {"grazing_angle_deg", &p.grazing_angle_deg},
          {"grazing_dropout_probability", &p.grazing_dropout_probability},
          {"random_dropout_probability", &p.random_dropout_probability},
          {"quantization", &p.quantization},
          {"min_range", &p.min_range},
          {"max_range", &p.max_range}};
}

std::vector<Field> Fields(StereoParameters& p) {
  return {{"baseline", &p.baseline},
          {"disparity_sigma_px", &p.disparity_sigma_px},
          {"subpixel_step_px", &p.subpixel_step_px},
          {"min_texture_std", &p.min_texture_std},
          {"texture_window_px", nullptr, &p.texture_window_px},
          {"min_disparity_px", &p.min_disparity_px},
          {"max_disparity_px", &p.max_disparity_px},
          {"occlusion_holes", nullptr, nullptr, &p.occlusion_holes}};
}

std::vector<Field> Fields(RgbParameters& p) {
  return {{"shot_noise_gain", &p.shot_noise_gain},
          {"read_noise_sigma", &p.read_noise_sigma},
          {"exposure_s", &p.exposure_s},
          {"motion_blur_samples", nullptr, &p.motion_blur_samples},
          {"rolling_shutter_row_s", &p.rolling_shutter_row_s},
          {"rolling_shutter_bands", nullptr, &p.rolling_shutter_bands}};
}

nlohmann::json FieldsToJson(const std::vector<Field>& fields) {
  nlohmann::json json = nlohmann::json::object();
  for (const Field& field : fields) {
    if (field.number) json[field.name] = *field.number;
    if (field.integer) json[field.name] = *field.integer;
    if (field.flag) json[field.name] = *field.flag;
  }
  return json;
}

/// Reads the fields present in the object `reader` over their current values; unknown keys are
/// rejected by JsonReader, as everywhere else.
void FieldsFromJson(const JsonReader& reader, const std::vector<Field>& fields) {
  std::vector<std::string> names;
  for (const Field& field : fields) names.emplace_back(field.name);
  reader.RejectUnknownKeys(names);
  for (const Field& field : fields) {
    if (field.flag) {
      reader.Read(field.name, *field.flag);
    } else if (field.integer) {
      reader.Read(field.name, *field.integer);
    } else {
      reader.Read(field.name, *field.number);
    }
  }
}

void RequireProbability(double value, const std::string& source, const std::string& field) {
  if (!(value >= 0.0 && value <= 1.0)) throw InputError(source, field, "expected a probability in [0, 1]");
}
void RequireNonNegative(double value, const std::string& source, const std::string& field) {
  if (!(value >= 0.0 && std::isfinite(value))) throw InputError(source, field, "expected a finite value >= 0");
}
void RequirePositive(double value, const std::string& source, const std::string& field) {
  if (!(value > 0.0 && std::isfinite(value))) throw InputError(source, field, "expected a finite value > 0");
}

/// Runs `body(row, rng)` for every row in parallel, each row with its own stream, so the
/// result does not depend on the thread count or order.
void ForEachRow(int rows, uint64_t seed, const std::function<void(int, Rng&)>& body) {
  tbb::parallel_for(0, rows, [&](int row) {
    Rng rng(DeriveSeed(seed, static_cast<uint64_t>(row)));
    body(row, rng);
  });
}

cv::Mat SimulateTof(const TofParameters& p, const RenderOutput& render, uint64_t seed) {
  const cv::Mat& depth = render.depth;
  const int height = depth.rows, width = depth.cols;
  cv::Mat measured(height, width, CV_32F, cv::Scalar(0));
  const double grazing_cos = std::cos(p.grazing_angle_deg * M_PI / 180.0);
  ForEachRow(height, seed, [&](int row, Rng& rng) {
    for (int column = 0; column < width; ++column) {
      const float z = depth.at<float>(row, column);
      if (!(z > 0.0f)) continue;
      // Variates are drawn only where a branch needs them (each row has its own stream, so the
      // result stays deterministic); drawing all eight everywhere doubled the model's cost.
      double value = z;
      float nearest = z, farthest = z;
      bool edge = false;
      const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& offset : offsets) {
        const int c = column + offset[0], r = row + offset[1];
        if (c < 0 || r < 0 || c >= width || r >= height) continue;
        const float neighbour = depth.at<float>(r, c);
        if (!(neighbour > 0.0f) || std::abs(neighbour - z) > p.edge_threshold) edge = true;
        if (neighbour > 0.0f) {
          nearest = std::min(nearest, neighbour);
          farthest = std::max(farthest, neighbour);
        }
      }
      if (edge) {
        if (rng.Uniform() < p.edge_dropout_probability) continue;
        if (rng.Uniform() < p.flying_pixel_probability) {
          value = nearest + rng.Uniform() * (farthest - nearest);
        } else {
          const double n_x = rng.Normal(), n_y = rng.Normal();
          const int c = std::min(std::max(column + static_cast<int>(std::lround(n_x * p.lateral_sigma_px)), 0), width - 1);
          const int r = std::min(std::max(row + static_cast<int>(std::lround(n_y * p.lateral_sigma_px)), 0), height - 1);
          value = depth.at<float>(r, c);
          if (!(value > 0.0)) continue;
        }
      }
      if (render.incidence_cos.at<float>(row, column) < grazing_cos &&
          rng.Uniform() < p.grazing_dropout_probability) {
        continue;
      }
      if (rng.Uniform() < p.random_dropout_probability) continue;
      const double n_z = rng.Normal();
      const double offset_from_reference = value - p.axial_reference;
      const double sigma =
          p.axial_sigma_base + p.axial_sigma_quadratic * offset_from_reference * offset_from_reference;
      value += sigma * n_z;
      if (p.quantization > 0.0) value = std::round(value / p.quantization) * p.quantization;
      if (value < p.min_range || value > p.max_range) continue;
      measured.at<float>(row, column) = static_cast<float>(value);
    }
  });
  return measured;
}

cv::Mat SimulateStereo(const StereoParameters& p, const RenderOutput& render,
                       const Intrinsics& intrinsics, uint64_t seed) {
  const cv::Mat& depth = render.depth;
  const int height = depth.rows, width = depth.cols;
  const double focal_baseline = intrinsics.fx * p.baseline;
  cv::Mat texture_ok(height, width, CV_8U, cv::Scalar(1));
  if (p.min_texture_std > 0.0 && !render.rgb.empty()) {
    cv::Mat grey, mean, mean_square;
    cv::cvtColor(render.rgb, grey, cv::COLOR_RGB2GRAY);
    const cv::Size window(p.texture_window_px, p.texture_window_px);
    cv::boxFilter(grey, mean, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
    cv::boxFilter(grey.mul(grey), mean_square, CV_32F, window, cv::Point(-1, -1), true,
                  cv::BORDER_REFLECT);
    for (int row = 0; row < height; ++row) {
      for (int column = 0; column < width; ++column) {
        const float m = mean.at<float>(row, column);
        const double variance = std::max(0.0, static_cast<double>(mean_square.at<float>(row, column)) - m * m);
        texture_ok.at<uint8_t>(row, column) = std::sqrt(variance) >= p.min_texture_std ? 1 : 0;
      }
    }
  }
  cv::Mat measured(height, width, CV_32F, cv::Scalar(0));
  ForEachRow(height, seed, [&](int row, Rng& rng) {
    const float* z_row = depth.ptr<float>(row);
    // Occlusion in the right view: pixel u lands at u - d(u) there; it is hidden when a pixel
    // further right (which must then be nearer) lands left of it (the ordering constraint).
    std::vector<uint8_t> hidden(width, 0);
    if (p.occlusion_holes) {
      double min_right = std::numeric_limits<double>::max();
      for (int column = width - 1; column >= 0; --column) {
        if (!(z_row[column] > 0.0f)) continue;
        const double right = column - focal_baseline / z_row[column];
        if (min_right < right) hidden[column] = 1;
        min_right = std::min(min_right, right);
      }
    }
    for (int column = 0; column < width; ++column) {
      const float z = z_row[column];
      if (!(z > 0.0f)) continue;
      const double noise = rng.Normal();
      if (hidden[column] || !texture_ok.at<uint8_t>(row, column)) continue;
      const double disparity_true = focal_baseline / z;
      if (column - disparity_true < -0.5) continue;  // outside the right image
      double disparity = disparity_true + p.disparity_sigma_px * noise;
      if (p.subpixel_step_px > 0.0) {
        disparity = std::round(disparity / p.subpixel_step_px) * p.subpixel_step_px;
      }
      if (disparity < p.min_disparity_px || disparity > p.max_disparity_px) continue;
      measured.at<float>(row, column) = static_cast<float>(focal_baseline / disparity);
    }
  });
  return measured;
}

}  // namespace

std::string SensorModel::name() const {
  switch (kind) {
    case Kind::kPerfect: return "perfect";
    case Kind::kTof: return "tof";
    case Kind::kStereo: return "stereo";
  }
  return "perfect";
}

void SensorModel::Check(const std::string& source) const {
  const TofParameters& t = tof;
  for (double value : {t.axial_sigma_base, t.axial_sigma_quadratic, t.axial_reference,
                       t.lateral_sigma_px, t.quantization, t.min_range}) {
    RequireNonNegative(value, source, "tof");
  }
  RequirePositive(t.edge_threshold, source, "tof.edge_threshold");
  RequirePositive(t.max_range, source, "tof.max_range");
  for (double value : {t.edge_dropout_probability, t.flying_pixel_probability,
                       t.grazing_dropout_probability, t.random_dropout_probability}) {
    RequireProbability(value, source, "tof");
  }
  if (!(t.grazing_angle_deg > 0.0 && t.grazing_angle_deg <= 90.0)) {
    throw InputError(source, "tof.grazing_angle_deg", "expected an angle in (0, 90]");
  }
  const StereoParameters& s = stereo;
  RequirePositive(s.baseline, source, "stereo.baseline");
  RequireNonNegative(s.disparity_sigma_px, source, "stereo.disparity_sigma_px");
  RequireNonNegative(s.subpixel_step_px, source, "stereo.subpixel_step_px");
  RequireNonNegative(s.min_texture_std, source, "stereo.min_texture_std");
  if (s.texture_window_px < 1 || s.texture_window_px % 2 == 0) {
    throw InputError(source, "stereo.texture_window_px", "expected an odd window size >= 1");
  }
  RequirePositive(s.min_disparity_px, source, "stereo.min_disparity_px");
  if (!(s.max_disparity_px > s.min_disparity_px)) {
    throw InputError(source, "stereo.max_disparity_px", "expected more than min_disparity_px");
  }
  RequireNonNegative(rgb.shot_noise_gain, source, "rgb.shot_noise_gain");
  RequireNonNegative(rgb.read_noise_sigma, source, "rgb.read_noise_sigma");
  RequireNonNegative(rgb.exposure_s, source, "rgb.exposure_s");
  RequireNonNegative(rgb.rolling_shutter_row_s, source, "rgb.rolling_shutter_row_s");
  if (rgb.motion_blur_samples < 1) {
    throw InputError(source, "rgb.motion_blur_samples", "expected an integer >= 1");
  }
  if (rgb.rolling_shutter_bands < 1) {
    throw InputError(source, "rgb.rolling_shutter_bands", "expected an integer >= 1");
  }
}

nlohmann::json SensorModel::ToJson() const {
  SensorModel copy = *this;
  nlohmann::json json = {{"type", name()}, {"rgb", FieldsToJson(Fields(copy.rgb))}};
  if (kind == Kind::kTof) json["tof"] = FieldsToJson(Fields(copy.tof));
  if (kind == Kind::kStereo) json["stereo"] = FieldsToJson(Fields(copy.stereo));
  return json;
}

SensorModel SensorModel::FromJson(const nlohmann::json& json, const std::string& source) {
  const JsonReader reader(json, source, "sensor");
  reader.ExpectObject();
  SensorModel sensor;
  const std::string type = reader.Has("type") ? reader["type"].String() : std::string("perfect");
  if (type == "perfect") {
    sensor.kind = Kind::kPerfect;
  } else if (type == "tof") {
    sensor.kind = Kind::kTof;
  } else if (type == "stereo") {
    sensor.kind = Kind::kStereo;
  } else {
    throw InputError(source, "sensor.type", "unknown type '" + type + "'; known: perfect, tof, stereo");
  }
  std::vector<std::string> allowed = {"type", "rgb"};
  if (sensor.kind != Kind::kPerfect) allowed.push_back(type);
  reader.RejectUnknownKeys(allowed);
  if (reader.Has("rgb")) FieldsFromJson(reader["rgb"], Fields(sensor.rgb));
  if (sensor.kind == Kind::kTof && reader.Has("tof")) FieldsFromJson(reader["tof"], Fields(sensor.tof));
  if (sensor.kind == Kind::kStereo && reader.Has("stereo")) {
    FieldsFromJson(reader["stereo"], Fields(sensor.stereo));
  }
  sensor.Check(source);
  return sensor;
}

cv::Mat SimulateDepth(const SensorModel& sensor, const RenderOutput& render,
                      const Intrinsics& intrinsics, uint64_t seed) {
  switch (sensor.kind) {
    case SensorModel::Kind::kPerfect: return render.depth.clone();
    case SensorModel::Kind::kTof: return SimulateTof(sensor.tof, render, seed);
    case SensorModel::Kind::kStereo: return SimulateStereo(sensor.stereo, render, intrinsics, seed);
  }
  return render.depth.clone();
}

cv::Mat SimulateRgb(const RgbParameters& parameters, const cv::Mat& rgb, uint64_t seed) {
  CV_Assert(rgb.type() == CV_32FC3);
  cv::Mat bgr(rgb.rows, rgb.cols, CV_8UC3);
  const bool noisy = parameters.shot_noise_gain > 0.0 || parameters.read_noise_sigma > 0.0;
  const double read_variance = parameters.read_noise_sigma * parameters.read_noise_sigma;
  auto row_body = [&](int row, Rng* rng) {
    const cv::Vec3f* in = rgb.ptr<cv::Vec3f>(row);
    cv::Vec3b* out = bgr.ptr<cv::Vec3b>(row);
    for (int column = 0; column < rgb.cols; ++column) {
      for (int channel = 0; channel < 3; ++channel) {
        double value = in[column][channel];
        if (rng) {
          const double variance = parameters.shot_noise_gain * std::max(0.0, value) + read_variance;
          value += std::sqrt(variance) * rng->Normal();
        }
        out[column][2 - channel] = cv::saturate_cast<uint8_t>(value * 255.0);
      }
    }
  };
  if (!noisy) {
    // Same rounding as the noisy path (cvRound, half to even) through OpenCV's SIMD kernels.
    cv::Mat rgb8;
    rgb.convertTo(rgb8, CV_8UC3, 255.0);
    cv::cvtColor(rgb8, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  }
  ForEachRow(rgb.rows, seed, [&](int row, Rng& rng) { row_body(row, &rng); });
  return bgr;
}

}  // namespace rrbench
