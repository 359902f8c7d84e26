#include "tracker/rrtrack/adaptive_threshold.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {

void ThresholdRule::Check(const std::string& source) const {
  if (!(k >= 0.0)) throw InputError(source, "k", "expected a number >= 0");
  if (!(min_value <= max_value)) throw InputError(source, "min_value", "expected <= max_value");
  if (!(default_value >= min_value && default_value <= max_value)) {
    throw InputError(source, "default_value", "expected a number in [min_value, max_value]");
  }
}

nlohmann::json ThresholdRule::ToJson() const {
  return {{"k", k}, {"default_value", default_value}, {"min_value", min_value}, {"max_value", max_value}};
}

ThresholdRule ThresholdRule::FromJson(const nlohmann::json& json, const std::string& source,
                                      const ThresholdRule& defaults) {
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectUnknownKeys({"k", "default_value", "min_value", "max_value"});
  ThresholdRule rule = defaults;
  if (reader.Has("k")) rule.k = reader["k"].Number();
  if (reader.Has("default_value")) rule.default_value = reader["default_value"].Number();
  if (reader.Has("min_value")) rule.min_value = reader["min_value"].Number();
  if (reader.Has("max_value")) rule.max_value = reader["max_value"].Number();
  rule.Check(source);
  return rule;
}

EmaMad::EmaMad(double rate, int warmup) : rate_(rate), warmup_(warmup) {
  if (!(rate > 0.0 && rate <= 1.0)) throw std::invalid_argument("EmaMad: rate must be in (0, 1]");
  if (warmup < 1) throw std::invalid_argument("EmaMad: warmup must be >= 1");
}

void EmaMad::Update(double value) {
  if (!std::isfinite(value)) return;
  if (samples_ == 0) {
    mean_ = value;
    deviation_ = 0.0;
  } else {
    // During warm-up the rate is at least 1/n, so the first samples weigh as a plain mean.
    const double rate = std::max(rate_, 1.0 / (samples_ + 1));
    deviation_ += rate * (std::abs(value - mean_) - deviation_);
    mean_ += rate * (value - mean_);
  }
  ++samples_;
}

double EmaMad::Lower(const ThresholdRule& rule, bool adapt) const {
  if (!adapt || !warmed_up()) return rule.default_value;
  return std::clamp(mean_ - rule.k * deviation_, rule.min_value, rule.max_value);
}

double EmaMad::Upper(const ThresholdRule& rule, bool adapt) const {
  if (!adapt || !warmed_up()) return rule.default_value;
  return std::clamp(mean_ + rule.k * deviation_, rule.min_value, rule.max_value);
}

}  // namespace rrbench
