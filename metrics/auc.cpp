#include "metrics/auc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"

namespace rrbench::metrics {

double RecallAt(const std::vector<double>& errors, double threshold) {
  if (errors.empty()) return 0.0;
  const auto below = std::count_if(errors.begin(), errors.end(),
                                   [threshold](double error) { return error < threshold; });
  return 100.0 * below / errors.size();
}

double AucExact(const std::vector<double>& errors, double max_threshold) {
  if (errors.empty()) return 0.0;
  // (1/tau) * integral_0^tau [e < t] dt = 1 - min(e / tau, 1).
  double sum = 0.0;
  for (double error : errors) sum += 1.0 - std::min(error / max_threshold, 1.0);
  return 100.0 * sum / errors.size();
}

double AucVocap(const std::vector<double>& errors, double max_threshold) {
  if (errors.empty()) return 0.0;
  const size_t n = errors.size();
  std::vector<double> sorted = errors;
  for (double& error : sorted) {
    if (error > max_threshold) error = std::numeric_limits<double>::infinity();
  }
  std::sort(sorted.begin(), sorted.end());
  // rec = the finite sorted errors, prec = cumulative accuracy i / n (n counts every frame).
  std::vector<double> mrec = {0.0}, mpre = {0.0};
  for (size_t i = 0; i < n && std::isfinite(sorted[i]); ++i) {
    mrec.push_back(sorted[i]);
    mpre.push_back(static_cast<double>(i + 1) / n);
  }
  mrec.push_back(max_threshold);
  mpre.push_back(mpre.back());
  for (size_t i = 1; i < mpre.size(); ++i) mpre[i] = std::max(mpre[i], mpre[i - 1]);
  double area = 0.0;
  for (size_t i = 1; i < mrec.size(); ++i) {
    if (mrec[i] != mrec[i - 1]) area += (mrec[i] - mrec[i - 1]) * mpre[i];
  }
  return 100.0 * area / max_threshold;
}

double AucTrapezoid101(const std::vector<double>& errors, double max_threshold) {
  if (errors.empty()) return 0.0;
  const std::vector<double> curve = RecallCurve(errors, max_threshold, 101);
  double sum = 0.0;
  for (size_t k = 1; k < curve.size(); ++k) sum += 0.5 * (curve[k - 1] + curve[k]);
  return sum / 100.0;
}

std::string AucMethodName(AucMethod method) {
  switch (method) {
    case AucMethod::kExact: return "exact";
    case AucMethod::kVocap: return "vocap";
    case AucMethod::kTrapezoid101: return "trapezoid101";
  }
  return "exact";
}

AucMethod ParseAucMethod(const std::string& name, const std::string& field) {
  for (AucMethod method : {AucMethod::kExact, AucMethod::kVocap, AucMethod::kTrapezoid101}) {
    if (AucMethodName(method) == name) return method;
  }
  throw InputError("", field, "one of exact, vocap, trapezoid101 (got '" + name + "')");
}

double Auc(const std::vector<double>& errors, double max_threshold, AucMethod method) {
  switch (method) {
    case AucMethod::kExact: return AucExact(errors, max_threshold);
    case AucMethod::kVocap: return AucVocap(errors, max_threshold);
    case AucMethod::kTrapezoid101: return AucTrapezoid101(errors, max_threshold);
  }
  return AucExact(errors, max_threshold);
}

std::vector<double> RecallCurve(const std::vector<double>& errors, double max_threshold, int samples) {
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> curve(std::max(samples, 2));
  for (size_t k = 0; k < curve.size(); ++k) {
    const double threshold = max_threshold * k / (curve.size() - 1);
    const size_t below = std::lower_bound(sorted.begin(), sorted.end(), threshold) - sorted.begin();
    curve[k] = sorted.empty() ? 0.0 : 100.0 * below / sorted.size();
  }
  return curve;
}

}  // namespace rrbench::metrics
