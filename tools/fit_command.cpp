// rrbench fit ranker: the Ranker's weights fitted to a tracker's logged recovery hypotheses.
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include <memory>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "metrics/ground_truth.h"
#include "metrics/object_models.h"
#include "metrics/ranker_samples.h"
#include "metrics/results_loading.h"
#include "tools/command.h"
#include "tracker/refine/ranker_fit.h"

namespace rrbench::tools {

namespace {

struct Fold {
  std::vector<std::array<double, 4>> features;
  std::vector<bool> correct;
  std::vector<double> logged;
};

nlohmann::ordered_json Weights(const RankerOptions& options) {
  return {{"bias", options.bias},
          {"weight_inliers", options.weight_inliers},
          {"weight_free_space", options.weight_free_space},
          {"weight_silhouette", options.weight_silhouette},
          {"weight_color", options.weight_color}};
}

std::string CsvNumber(double value) {
  if (std::isnan(value)) return "";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// The labelled hypotheses as CSV, one row each, in LabelRankerSamples' order.
void WriteSamples(const std::string& path, const std::vector<metrics::RankerSample>& samples) {
  std::ostringstream csv;
  csv << "scene_id,episode_id,im_id,source,P,S,depth_inliers,free_space,silhouette,color,logged_score,accepted,correct,"
         "family\n";
  for (const metrics::RankerSample& sample : samples) {
    csv << sample.scene_id << ',' << sample.episode_id << ',' << sample.im_id << ',' << sample.source << ','
        << CsvNumber(sample.precision) << ',' << CsvNumber(sample.support);
    for (double feature : sample.features) csv << ',' << CsvNumber(feature);
    csv << ',' << CsvNumber(sample.logged_score) << ',' << (sample.accepted ? 1 : 0) << ',' << (sample.correct ? 1 : 0)
        << ',' << sample.family << '\n';
  }
  WriteFileAtomically(path, csv.str());
}

/// ROC AUC per family of the samples, in `families`' order (families without samples left out):
/// of each ranker's score and of each cue alone (free_space negated: fewer violations rank first).
/// A pooled AUC hides how well the cues separate within a family, where acceptance decides.
nlohmann::ordered_json AucByFamily(const std::vector<metrics::RankerSample>& samples,
                                   const std::vector<std::string>& families,
                                   const std::vector<std::pair<std::string, RankerOptions>>& rankers) {
  static const char* kCues[] = {"depth_inliers", "free_space", "silhouette", "color"};
  nlohmann::ordered_json by_family = nlohmann::ordered_json::object();
  for (const std::string& family : families) {
    std::vector<bool> labels;
    std::vector<std::vector<double>> cues(4);
    std::vector<double> logged;
    std::vector<std::vector<double>> scores(rankers.size());
    for (const metrics::RankerSample& sample : samples) {
      if (sample.family != family) continue;
      labels.push_back(sample.correct);
      logged.push_back(sample.logged_score);
      for (size_t c = 0; c < 4; ++c) cues[c].push_back(c == 1 ? -sample.features[c] : sample.features[c]);
      for (size_t r = 0; r < rankers.size(); ++r) scores[r].push_back(RankerScore(rankers[r].second, sample.features));
    }
    if (labels.empty()) continue;
    size_t positives = 0;
    for (bool label : labels) positives += label;
    const auto number = [](double value) { return std::isnan(value) ? nlohmann::ordered_json() : nlohmann::ordered_json(value); };
    nlohmann::ordered_json entry = {{"samples", labels.size()}, {"correct", positives}};
    for (size_t r = 0; r < rankers.size(); ++r) entry[rankers[r].first] = number(metrics::RocAuc(scores[r], labels));
    entry["logged_score"] = number(metrics::RocAuc(logged, labels));
    for (size_t c = 0; c < 4; ++c) entry["cues"][kCues[c]] = number(metrics::RocAuc(cues[c], labels));
    by_family[family] = entry;
  }
  return by_family;
}

}  // namespace

void AddFitCommand(CLI::App& app, Action& run) {
  struct Options {
    std::string bench, results, out, base, evaluate, samples;
    double threshold = 0.1;
    int max_model_points = 2000;
    RankerFitOptions fit;
  };
  auto options = std::make_shared<Options>();
  CLI::App* fit = app.add_subcommand("fit", "Fit a tracker part to labelled logged work (tune on the dev preset only)");
  fit->require_subcommand(1);
  CLI::App* command = fit->add_subcommand(
      "ranker", "Fit the Ranker's logistic weights to the recovery hypotheses logged in signals.recovery");
  command->add_option("--bench", options->bench, "benchmark folder the results were tracked on (the dev preset)")
      ->required();
  command->add_option("--results", options->results, "results with signals.recovery (rrbench track's output)")
      ->required();
  CLI::Option* out = command->add_option("--out", options->out,
                                          "ranker options JSON to write (a \"ranker\" block of a tracker config)");
  CLI::Option* evaluate = command->add_option(
      "--evaluate", options->evaluate,
      "fit nothing: score this ranker options JSON (from a fit on another benchmark) against --base");
  out->excludes(evaluate);
  command->add_option("--base", options->base, "ranker options JSON to compare with and whose other fields a fit keeps "
                                               "(default: the tracker's defaults)");
  command->add_option("--samples", options->samples,
                      "also write every labelled hypothesis as CSV (scene, episode, image, source, P, S, cues, "
                      "logged score, accepted, correct)");
  command->add_option("--threshold", options->threshold, "a hypothesis is correct: ADD-S < this * diameter")
      ->capture_default_str();
  command->add_option("--max-model-points", options->max_model_points, "model points for ADD-S")->capture_default_str();
  command->add_option("--learning-rate", options->fit.learning_rate, "gradient descent step")->capture_default_str();
  command->add_option("--iterations", options->fit.iterations, "gradient descent iterations")->capture_default_str();
  command->add_option("--regularization", options->fit.regularization, "L2 weight")->capture_default_str();
  command->footer(
      "Labels every ranked hypothesis of the results' recovery logs by its refined pose's ADD-S\n"
      "against the ground truth, fits cv::ml::LogisticRegression to the ranker's cues, writes the\n"
      "weights as ranker options to OUT and prints the ROC AUC of the fitted and of the base weights:\n"
      "on all samples, per family (with each cue's own, free_space negated: a pooled AUC hides how\n"
      "well the cues separate within a family), and two-fold across scenes (fit on odd scene ids,\n"
      "score even ones, and back).\n"
      "With --evaluate FILE nothing is fitted or written: FILE's weights and the base weights are\n"
      "scored on these results (a ranker fitted on the dev preset, judged on the full preset).\n"
      "--samples FILE writes the labelled hypotheses (for choosing acceptance rules on dev).\n"
      "Examples:\n"
      "  rrbench fit ranker --bench out/dev --results out/track_dev/rrtrack --out ranker_fitted.json\n"
      "  rrbench fit ranker --bench out/full --results out/track_full/rrtrack --evaluate ranker_fitted.json");
  command->callback([&run, options] {
    run = [options] {
      if (options->out.empty() && options->evaluate.empty()) {
        throw InputError("rrbench fit ranker", "--out", "a file to write the fitted ranker to (or --evaluate FILE)");
      }
      const metrics::GroundTruth truth = metrics::LoadGroundTruth(options->bench);
      const metrics::MethodResults loaded = metrics::LoadResults(options->results);
      const metrics::MatchedResults matched = metrics::MatchResults(loaded.results, truth, options->results);
      metrics::ModelPointOptions points;
      points.max_points = options->max_model_points;
      const std::map<int, metrics::ObjectModel> models = metrics::LoadObjectModels(
          std::filesystem::path(options->bench) / "models", metrics::RankerSampleObjects(truth, matched), points);
      const std::vector<metrics::RankerSample> samples =
          metrics::LabelRankerSamples(truth, models, matched, options->threshold, options->results);
      if (!options->samples.empty()) WriteSamples(options->samples, samples);
      RankerOptions base;
      if (!options->base.empty()) base = RankerOptions::FromJson(ReadJsonFile(options->base), options->base);
      Fold all, folds[2];
      for (const metrics::RankerSample& sample : samples) {
        for (Fold* fold : {&all, &folds[sample.scene_id % 2]}) {
          fold->features.push_back(sample.features);
          fold->correct.push_back(sample.correct);
          fold->logged.push_back(sample.logged_score);
        }
      }
      const auto auc = [](const Fold& fold, const RankerOptions& ranker) {
        std::vector<double> scores;
        for (const auto& features : fold.features) scores.push_back(RankerScore(ranker, features));
        return metrics::RocAuc(scores, fold.correct);
      };
      size_t positives = 0;
      for (bool label : all.correct) positives += label;
      if (!options->evaluate.empty()) {
        const RankerOptions judged = RankerOptions::FromJson(ReadJsonFile(options->evaluate), options->evaluate);
        const nlohmann::ordered_json report = {
            {"bench", options->bench},
            {"results", options->results},
            {"evaluated", options->evaluate},
            {"samples", samples.size()},
            {"correct", positives},
            {"threshold_fraction", options->threshold},
            {"evaluated_weights", Weights(judged)},
            {"base", Weights(base)},
            {"roc_auc_all",
             {{"evaluated", auc(all, judged)},
              {"base", auc(all, base)},
              {"logged_score", metrics::RocAuc(all.logged, all.correct)}}},
            {"roc_auc_by_family", AucByFamily(samples, truth.families, {{"evaluated", judged}, {"base", base}})}};
        std::cout << report.dump(2) << '\n';
        return 0;
      }
      const RankerOptions fitted = FitRanker(all.features, all.correct, base, options->fit);
      // Two folds by scene: each fold scored by the weights fitted on the other.
      std::vector<double> cross_scores, cross_base;
      std::vector<bool> cross_labels;
      bool cross_valid = true;
      for (int k = 0; k < 2; ++k) {
        const Fold& train = folds[1 - k];
        const Fold& test = folds[k];
        size_t positives = 0;
        for (bool label : train.correct) positives += label;
        if (positives == 0 || positives == train.correct.size() || test.features.empty()) {
          cross_valid = false;
          continue;
        }
        const RankerOptions fold_fit = FitRanker(train.features, train.correct, base, options->fit);
        for (size_t i = 0; i < test.features.size(); ++i) {
          cross_scores.push_back(RankerScore(fold_fit, test.features[i]));
          cross_base.push_back(RankerScore(base, test.features[i]));
          cross_labels.push_back(test.correct[i]);
        }
      }
      nlohmann::ordered_json report = {
          {"bench", options->bench},
          {"results", options->results},
          {"fitter", "cv::ml::LogisticRegression (batch gradient descent, L2)"},
          {"samples", samples.size()},
          {"correct", positives},
          {"threshold_fraction", options->threshold},
          {"fitted", Weights(fitted)},
          {"base", Weights(base)},
          {"roc_auc_all",
           {{"fitted", auc(all, fitted)}, {"base", auc(all, base)},
            {"logged_score", metrics::RocAuc(all.logged, all.correct)}}}};
      report["roc_auc_by_family"] = AucByFamily(samples, truth.families, {{"fitted", fitted}, {"base", base}});
      if (cross_valid) {
        report["roc_auc_two_fold_by_scene"] = {{"fitted", metrics::RocAuc(cross_scores, cross_labels)},
                                               {"base", metrics::RocAuc(cross_base, cross_labels)}};
      } else {
        report["roc_auc_two_fold_by_scene"] = nullptr;
      }
      WriteJsonFile(fitted.ToJson(), options->out);
      std::cout << report.dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace rrbench::tools
