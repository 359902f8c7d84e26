#include "dataset/scenarios/panda_kinematics.h"

#include <Eigen/Dense>
#include <cmath>

namespace rrbench {
namespace {

struct DhRow {
  double a, d, alpha;
};

// Franka's published table: T = RotX(alpha) * TransX(a) * RotZ(theta) * TransZ(d).
constexpr DhRow kDh[8] = {
    {0.0, 0.333, 0.0},          {0.0, 0.0, -M_PI / 2},     {0.0, 0.316, M_PI / 2},
    {0.0825, 0.0, M_PI / 2},    {-0.0825, 0.384, -M_PI / 2}, {0.0, 0.0, M_PI / 2},
    {0.088, 0.0, M_PI / 2},     {0.0, 0.107, 0.0},  // flange
};

constexpr double kHandYaw = -M_PI / 4;
constexpr double kTcpOffset = 0.1034;

Rigid3d DhTransform(const DhRow& row, double theta) {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(row.alpha, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                                   Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d translation =
      Eigen::Vector3d(row.a, 0, 0) + rotation * Eigen::Vector3d(0, 0, row.d);
  return Rigid3d(rotation, translation);
}

Eigen::Vector3d RotationError(const Eigen::Matrix3d& current, const Eigen::Matrix3d& target) {
  const Eigen::AngleAxisd error(target * current.transpose());
  return error.angle() * error.axis();
}

}  // namespace

const PandaJoints& PandaKinematics::LowerLimits() {
  static const PandaJoints limits = (PandaJoints() << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973).finished();
  return limits;
}

const PandaJoints& PandaKinematics::UpperLimits() {
  static const PandaJoints limits = (PandaJoints() << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973).finished();
  return limits;
}

PandaJoints PandaKinematics::ReadyJoints() {
  return (PandaJoints() << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4).finished();
}

bool PandaKinematics::WithinLimits(const PandaJoints& joints, double tolerance) {
  return ((joints - LowerLimits()).array() >= -tolerance).all() &&
         ((UpperLimits() - joints).array() >= -tolerance).all();
}

std::array<Rigid3d, 8> PandaKinematics::LinkFrames(const PandaJoints& joints) {
  std::array<Rigid3d, 8> frames;
  Rigid3d base_from_link;
  for (int i = 0; i < 8; ++i) {
    base_from_link = base_from_link * DhTransform(kDh[i], i < 7 ? joints[i] : 0.0);
    frames[i] = base_from_link;
  }
  return frames;
}

Rigid3d PandaKinematics::ToolCentrePoint(const PandaJoints& joints) {
  const Rigid3d flange_from_tcp(Eigen::AngleAxisd(kHandYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                Eigen::Vector3d(0, 0, kTcpOffset));
  return LinkFrames(joints)[7] * flange_from_tcp;
}

std::optional<PandaJoints> PandaKinematics::SolveIk(const Rigid3d& base_from_tcp, const PandaJoints& seed,
                                                    const IkOptions& options) {
  PandaJoints joints = seed.cwiseMax(LowerLimits()).cwiseMin(UpperLimits());
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const Rigid3d current = ToolCentrePoint(joints);
    const Eigen::Vector3d position_error = base_from_tcp.translation - current.translation;
    const Eigen::Vector3d rotation_error = RotationError(current.rotation, base_from_tcp.rotation);
    if (position_error.norm() < options.position_tolerance && rotation_error.norm() < options.rotation_tolerance) {
      return joints;
    }
    // Geometric Jacobian: joint i turns about z_i through o_i.
    const std::array<Rigid3d, 8> frames = LinkFrames(joints);
    Eigen::Matrix<double, 6, 7> jacobian;
    for (int i = 0; i < 7; ++i) {
      const Eigen::Vector3d axis = frames[i].rotation.col(2);
      jacobian.block<3, 1>(0, i) = axis.cross(current.translation - frames[i].translation);
      jacobian.block<3, 1>(3, i) = options.rotation_weight * axis;
    }
    Eigen::Matrix<double, 6, 1> error;
    error << position_error, options.rotation_weight * rotation_error;
    const Eigen::Matrix<double, 6, 6> normal =
        jacobian * jacobian.transpose() + options.damping * options.damping * Eigen::Matrix<double, 6, 6>::Identity();
    PandaJoints step = jacobian.transpose() * normal.ldlt().solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.2) step *= 0.2 / largest;
    joints = (joints + step).cwiseMax(LowerLimits()).cwiseMin(UpperLimits());
  }
  return std::nullopt;
}

}  // namespace rrbench
