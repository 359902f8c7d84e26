#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace rrbench {

/// A seeded pseudo-random generator (xoshiro256**, seeded through SplitMix64) whose streams,
/// unlike the standard library's distributions, are the same on every platform and compiler.
/// Every random choice in rrbench draws from one of these, so the same seed gives the same bytes.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  /// The next 64 random bits.
  uint64_t Next();
  /// Uniform in [0, 1), 53 bits of resolution.
  double Uniform();
  /// Uniform in [low, high).
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  /// Uniform integer in [low, high] (inclusive); precondition low <= high.
  int64_t UniformInt(int64_t low, int64_t high);
  /// Standard normal (Marsaglia-Tsang ziggurat).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  /// A rotation uniformly distributed on SO(3) (Shoemake's unit quaternion).
  Eigen::Matrix3d UniformRotation();
  /// A unit vector uniformly distributed on the sphere.
  Eigen::Vector3d UnitVector();

 private:
  uint64_t state_[4];
};

/// A seed for an independent stream derived from `seed` and a `stream` number (for example a
/// frame index or an object id), so that parallel work stays deterministic.
uint64_t DeriveSeed(uint64_t seed, uint64_t stream);

}  // namespace rrbench
