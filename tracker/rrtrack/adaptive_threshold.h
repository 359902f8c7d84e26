#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace rrbench {

/// How one of RRTrack's decision thresholds follows its signal (the paper's EMA-MAD threshold
/// manager): `default_value` until the signal has `warmup` stable samples, then
///   lower bound: mean - k * deviation,   upper bound: mean + k * deviation,
/// clamped to [min_value, max_value]. Without adaptation (the ablation) it is default_value.
struct ThresholdRule {
  double k = 3.0;
  double default_value = 0.5;
  double min_value = 0.0;
  double max_value = 1.0;

  void Check(const std::string& source) const;
  nlohmann::json ToJson() const;
  /// Reads the keys present over `defaults`; rejects unknown keys.
  static ThresholdRule FromJson(const nlohmann::json& json, const std::string& source,
                                const ThresholdRule& defaults);
};

/// Robust running statistics of one signal: an exponential moving average of the value and of
/// its absolute deviation from that average (a running mean absolute deviation, the "MAD" of
/// EMA-MAD), fed only with frames the tracker considers stable.
class EmaMad {
 public:
  /// `rate` in (0, 1]: weight of a new sample; `warmup`: samples before thresholds adapt.
  explicit EmaMad(double rate = 0.05, int warmup = 10);

  void Update(double value);

  int samples() const { return samples_; }
  bool warmed_up() const { return samples_ >= warmup_; }
  double mean() const { return mean_; }
  double deviation() const { return deviation_; }

  /// A threshold below the typical value (precision floors, support gates).
  double Lower(const ThresholdRule& rule, bool adapt = true) const;
  /// A threshold above the typical value (the entropy gate).
  double Upper(const ThresholdRule& rule, bool adapt = true) const;

 private:
  double rate_;
  int warmup_;
  int samples_ = 0;
  double mean_ = 0.0;
  double deviation_ = 0.0;
};

}  // namespace rrbench
