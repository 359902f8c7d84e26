#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "dataset/core/rigid3.h"

namespace rrbench {

/// Joint angles of a Franka Emika Panda, radians, joints 1 to 7.
using PandaJoints = Eigen::Matrix<double, 7, 1>;

/// Forward and inverse kinematics of the Franka Emika Panda from the published (Craig, modified)
/// Denavit-Hartenberg parameters of Franka's documentation, with its joint limits and the Franka
/// Hand: the hand is turned -45 degrees about the flange's z axis and its tool centre point (the
/// point between the fingertips) lies 0.1034 m along it. Frames are in metres, `base` is the
/// robot's base frame (z up).
class PandaKinematics {
 public:
  static constexpr double kFingerMaxOpening = 0.04;  ///< per finger, metres (0.08 m stroke)

  static const PandaJoints& LowerLimits();
  static const PandaJoints& UpperLimits();
  /// The "ready" configuration [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4]: hand pointing down.
  static PandaJoints ReadyJoints();
  static bool WithinLimits(const PandaJoints& joints, double tolerance = 0.0);

  /// `base_from_link` for the 7 joint frames and the flange (8 entries): entry i is the frame of
  /// joint i + 1 (its z axis the joint axis), entry 7 the flange.
  static std::array<Rigid3d, 8> LinkFrames(const PandaJoints& joints);
  /// `base_from_tcp` of the Franka Hand's tool centre point: z along the fingers, y across the
  /// fingers (the direction they open in).
  static Rigid3d ToolCentrePoint(const PandaJoints& joints);

  /// Options of the damped least-squares inverse kinematics.
  struct IkOptions {
    int max_iterations = 300;
    double damping = 0.05;               ///< Levenberg damping, on the 6x7 Jacobian
    double position_tolerance = 1e-4;    ///< metres
    double rotation_tolerance = 1e-3;    ///< radians
    double rotation_weight = 0.3;        ///< metres of error per radian of error
  };

  /// Joints whose tool centre point reaches `base_from_tcp`, found from `seed` and kept inside the
  /// joint limits, or nothing when it does not converge (an expected outcome for far targets).
  static std::optional<PandaJoints> SolveIk(const Rigid3d& base_from_tcp, const PandaJoints& seed,
                                            const IkOptions& options);
  static std::optional<PandaJoints> SolveIk(const Rigid3d& base_from_tcp, const PandaJoints& seed) {
    return SolveIk(base_from_tcp, seed, IkOptions());
  }
};

}  // namespace rrbench
