#include "dataset/core/random.h"

#include <Eigen/Geometry>
#include <cmath>

namespace rrbench {
namespace {

uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t RotateLeft(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t state = seed;
  for (uint64_t& word : state_) word = SplitMix64(state);
}

uint64_t Rng::Next() {
  const uint64_t result = RotateLeft(state_[1] * 5, 7) * 9;
  const uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = RotateLeft(state_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

int64_t Rng::UniformInt(int64_t low, int64_t high) {
  const uint64_t range = static_cast<uint64_t>(high - low) + 1;
  if (range == 0) return static_cast<int64_t>(Next());  // the full 64-bit range
  // Lemire's rejection keeps the distribution exact.
  const uint64_t limit = (0 - range) % range;
  while (true) {
    const __uint128_t product = static_cast<__uint128_t>(Next()) * range;
    if (static_cast<uint64_t>(product) >= limit) {
      return low + static_cast<int64_t>(product >> 64);
    }
  }
}

namespace {

// Marsaglia and Tsang's ziggurat for the standard normal (J. Stat. Software 5(8), 2000) with 128
// layers: one table look-up and one comparison for 98% of the draws, exp/log only in the rest.
struct ZigguratTables {
  uint32_t k[128];
  double w[128];
  double f[128];
  ZigguratTables() {
    constexpr double m1 = 2147483648.0, v = 9.91256303526217e-3;
    double d = 3.442619855899, t = d;
    const double q = v / std::exp(-0.5 * d * d);
    k[0] = static_cast<uint32_t>((d / q) * m1);
    k[1] = 0;
    w[0] = q / m1;
    w[127] = d / m1;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * d * d);
    for (int i = 126; i >= 1; --i) {
      d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
      k[i + 1] = static_cast<uint32_t>((d / t) * m1);
      t = d;
      f[i] = std::exp(-0.5 * d * d);
      w[i] = d / m1;
    }
  }
};

const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables;
  return tables;
}

}  // namespace

double Rng::Normal() {
  constexpr double kTail = 3.442619855899;
  const ZigguratTables& z = Ziggurat();
  while (true) {
    const uint64_t bits = Next();
    const int layer = static_cast<int>(bits & 127);
    const int32_t signed_value = static_cast<int32_t>(static_cast<uint32_t>(bits >> 32));
    const uint32_t magnitude = signed_value < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(signed_value))
                                                : static_cast<uint32_t>(signed_value);
    const double x = signed_value * z.w[layer];
    if (magnitude < z.k[layer]) return x;
    if (layer == 0) {  // the tail beyond kTail
      double tail_x, tail_y;
      do {
        double u1 = Uniform(), u2 = Uniform();
        while (u1 <= 0.0) u1 = Uniform();
        while (u2 <= 0.0) u2 = Uniform();
        tail_x = -std::log(u1) / kTail;
        tail_y = -std::log(u2);
      } while (2.0 * tail_y < tail_x * tail_x);
      return signed_value > 0 ? kTail + tail_x : -kTail - tail_x;
    }
    if (z.f[layer] + Uniform() * (z.f[layer - 1] - z.f[layer]) < std::exp(-0.5 * x * x)) return x;
  }
}

Eigen::Matrix3d Rng::UniformRotation() {
  const double u1 = Uniform(), u2 = Uniform(), u3 = Uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(b * std::cos(2.0 * M_PI * u3), a * std::sin(2.0 * M_PI * u2),
                             a * std::cos(2.0 * M_PI * u2), b * std::sin(2.0 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d Rng::UnitVector() {
  const double z = Uniform(-1.0, 1.0);
  const double angle = Uniform(0.0, 2.0 * M_PI);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(angle), r * std::sin(angle), z};
}

uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  uint64_t state = seed ^ (0xD1B54A32D192ED03ULL * (stream + 1));
  SplitMix64(state);
  return SplitMix64(state);
}

}  // namespace rrbench
