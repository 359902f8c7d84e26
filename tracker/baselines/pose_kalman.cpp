#include "tracker/baselines/pose_kalman.h"

#include <Eigen/Geometry>
#include <opencv2/video/tracking.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {

void PoseKalmanOptions::Check(const std::string& source) const {
  const auto positive = [&](double value, const char* key) {
    if (!(value > 0.0 && value < 10.0)) throw InputError(source, key, "expected a number in (0, 10)");
  };
  positive(translation_acceleration, "translation_acceleration");
  positive(rotation_acceleration, "rotation_acceleration");
  positive(translation_measurement, "translation_measurement");
  positive(rotation_measurement, "rotation_measurement");
}

nlohmann::json PoseKalmanOptions::ToJson() const {
  return {{"translation_acceleration", translation_acceleration},
          {"rotation_acceleration", rotation_acceleration},
          {"translation_measurement", translation_measurement},
          {"rotation_measurement", rotation_measurement}};
}

PoseKalmanOptions PoseKalmanOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  PoseKalmanOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("translation_acceleration", options.translation_acceleration);
  reader.Read("rotation_acceleration", options.rotation_acceleration);
  reader.Read("translation_measurement", options.translation_measurement);
  reader.Read("rotation_measurement", options.rotation_measurement);
  options.Check(source);
  return options;
}

struct PoseKalman::Impl {
  cv::KalmanFilter filter{12, 6, 0, CV_64F};
  Eigen::Matrix3d reference = Eigen::Matrix3d::Identity();
  double translation_measurement = 0.0, rotation_measurement = 0.0;

  Rigid3d PoseOf(const cv::Mat& state) const {
    const Eigen::Vector3d rotation_vector(state.at<double>(3), state.at<double>(4), state.at<double>(5));
    const double angle = rotation_vector.norm();
    const Eigen::Matrix3d turn =
        angle > 0.0 ? Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    return Rigid3d(NearestRotation(turn * reference),
                   Eigen::Vector3d(state.at<double>(0), state.at<double>(1), state.at<double>(2)));
  }

  /// Moves the reference onto the estimate, leaving the rotation state zero.
  void Rebase() {
    reference = PoseOf(filter.statePost).rotation;
    for (int i = 3; i < 6; ++i) filter.statePost.at<double>(i) = 0.0;
  }
};

PoseKalman::PoseKalman(const Rigid3d& cam_from_obj, double diameter, const PoseKalmanOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  if (!(diameter > 0.0)) throw std::invalid_argument("PoseKalman: the diameter must be positive");
  cv::KalmanFilter& filter = impl_->filter;
  filter.transitionMatrix = cv::Mat::eye(12, 12, CV_64F);
  for (int i = 0; i < 6; ++i) filter.transitionMatrix.at<double>(i, i + 6) = 1.0;
  filter.measurementMatrix = cv::Mat::zeros(6, 12, CV_64F);
  for (int i = 0; i < 6; ++i) filter.measurementMatrix.at<double>(i, i) = 1.0;
  // Discrete white-noise acceleration per axis: [1/4 1/2; 1/2 1] sigma^2.
  filter.processNoiseCov = cv::Mat::zeros(12, 12, CV_64F);
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? options.translation_acceleration * diameter : options.rotation_acceleration;
    const double variance = sigma * sigma;
    filter.processNoiseCov.at<double>(i, i) = 0.25 * variance;
    filter.processNoiseCov.at<double>(i, i + 6) = filter.processNoiseCov.at<double>(i + 6, i) = 0.5 * variance;
    filter.processNoiseCov.at<double>(i + 6, i + 6) = variance;
  }
  filter.measurementNoiseCov = cv::Mat::zeros(6, 6, CV_64F);
  impl_->translation_measurement = options.translation_measurement * diameter;
  impl_->rotation_measurement = options.rotation_measurement;
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? impl_->translation_measurement : impl_->rotation_measurement;
    filter.measurementNoiseCov.at<double>(i, i) = sigma * sigma;
  }
  Reset(cam_from_obj);
}

PoseKalman::~PoseKalman() = default;
PoseKalman::PoseKalman(PoseKalman&&) noexcept = default;
PoseKalman& PoseKalman::operator=(PoseKalman&&) noexcept = default;

void PoseKalman::Reset(const Rigid3d& cam_from_obj) {
  cv::KalmanFilter& filter = impl_->filter;
  impl_->reference = cam_from_obj.rotation;
  filter.statePost = cv::Mat::zeros(12, 1, CV_64F);
  for (int i = 0; i < 3; ++i) filter.statePost.at<double>(i) = cam_from_obj.translation[i];
  // At rest, as sure of the pose as of a measurement and of the velocity as of a few.
  filter.errorCovPost = cv::Mat::zeros(12, 12, CV_64F);
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? impl_->translation_measurement : impl_->rotation_measurement;
    filter.errorCovPost.at<double>(i, i) = sigma * sigma;
    filter.errorCovPost.at<double>(i + 6, i + 6) = 4.0 * sigma * sigma;
  }
  filter.statePre = filter.statePost.clone();
  filter.errorCovPre = filter.errorCovPost.clone();
}

Rigid3d PoseKalman::Predict() {
  // cv::KalmanFilter::predict also makes the prediction the posterior, for a frame without Correct.
  return impl_->PoseOf(impl_->filter.predict());
}

Rigid3d PoseKalman::Correct(const Rigid3d& measured) {
  const Eigen::AngleAxisd turn(NearestRotation(measured.rotation * impl_->reference.transpose()));
  const Eigen::Vector3d rotation_vector = turn.angle() * turn.axis();
  cv::Mat measurement(6, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    measurement.at<double>(i) = measured.translation[i];
    measurement.at<double>(i + 3) = rotation_vector[i];
  }
  impl_->filter.correct(measurement);
  const Rigid3d estimate = impl_->PoseOf(impl_->filter.statePost);
  impl_->Rebase();
  return estimate;
}

}  // namespace rrbench
