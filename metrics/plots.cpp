#include "metrics/plots.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "dataset/core/atomic_file.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);

cv::Scalar PaletteColor(size_t index) {
  static const cv::Scalar kPalette[] = {{180, 105, 65},  {34, 139, 34},  {0, 128, 255}, {60, 20, 220},
                                        {128, 0, 128},   {0, 160, 160},  {90, 90, 90},  {200, 160, 0}};
  return kPalette[index % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.45,
          const cv::Scalar& color = kBlack, int thickness = 1) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

std::string Short(double value, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

// A plot area mapping data coordinates to pixels.
struct Axes {
  cv::Rect area;
  double x_min, x_max, y_min, y_max;
  cv::Point Map(double x, double y) const {
    const double u = (x - x_min) / (x_max - x_min), v = (y - y_min) / (y_max - y_min);
    return {area.x + static_cast<int>(std::lround(u * area.width)),
            area.y + area.height - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * area.height))};
  }
  void Draw(cv::Mat& image, int x_ticks, int y_ticks, int x_decimals, int y_decimals, const std::string& x_label,
            const std::string& y_label) const {
    for (int i = 0; i <= x_ticks; ++i) {
      const double x = x_min + (x_max - x_min) * i / x_ticks;
      const cv::Point p = Map(x, y_min);
      cv::line(image, {p.x, area.y}, {p.x, area.y + area.height}, kGrid);
      Text(image, Short(x, x_decimals), {p.x - 12, p.y + 16}, 0.4);
    }
    for (int i = 0; i <= y_ticks; ++i) {
      const double y = y_min + (y_max - y_min) * i / y_ticks;
      const cv::Point p = Map(x_min, y);
      cv::line(image, {area.x, p.y}, {area.x + area.width, p.y}, kGrid);
      Text(image, Short(y, y_decimals), {area.x - 42, p.y + 4}, 0.4);
    }
    cv::rectangle(image, area, kBlack);
    Text(image, x_label, {area.x + area.width / 2 - 60, area.y + area.height + 36});
    Text(image, y_label, {8, area.y - 8});
  }
};

}  // namespace

cv::Mat AccuracyCurvePlot(const std::string& title, const std::vector<Curve>& curves, double x_max) {
  cv::Mat image(420, 640, CV_8UC3, kWhite);
  const Axes axes{cv::Rect(60, 40, 420, 320), 0.0, x_max, 0.0, 100.0};
  axes.Draw(image, 5, 5, 2, 0, "threshold (share of diameter)", "recall (%)");
  Text(image, title, {160, 22}, 0.55, kBlack, 1);
  for (size_t c = 0; c < curves.size(); ++c) {
    const Curve& curve = curves[c];
    std::vector<cv::Point> points;
    for (size_t i = 0; i < curve.y.size(); ++i) {
      points.push_back(axes.Map(x_max * i / std::max<size_t>(1, curve.y.size() - 1), curve.y[i]));
    }
    cv::polylines(image, points, false, PaletteColor(c), 2, cv::LINE_AA);
    const cv::Point legend(495, 60 + 22 * static_cast<int>(c));
    cv::line(image, legend, legend + cv::Point(20, 0), PaletteColor(c), 3, cv::LINE_AA);
    Text(image, curve.name, legend + cv::Point(26, 5), 0.42);
  }
  return image;
}

cv::Mat FpsAccuracyScatter(const std::vector<MethodScores>& methods) {
  cv::Mat image(380, 640, CV_8UC3, kWhite);
  double fps_max = 10.0;
  for (const MethodScores& m : methods) {
    if (std::isfinite(m.mean_fps)) fps_max = std::max(fps_max, m.mean_fps);
  }
  fps_max = 20.0 * std::ceil(fps_max * 1.1 / 20.0);
  const Axes axes{cv::Rect(60, 40, 540, 280), 0.0, fps_max, 0.0, 100.0};
  axes.Draw(image, 5, 5, 0, 0, "frame rate (FPS)", "ADD-S AR@0.1d (%), MEAN");
  Text(image, "Accuracy against speed", {260, 22}, 0.55);
  for (size_t i = 0; i < methods.size(); ++i) {
    const MethodScores& m = methods[i];
    if (!std::isfinite(m.mean_fps)) continue;
    const cv::Point p = axes.Map(m.mean_fps, m.mean.adds_ar);
    cv::circle(image, p, 7, PaletteColor(i), cv::FILLED, cv::LINE_AA);
    cv::circle(image, p, 7, kBlack, 1, cv::LINE_AA);
    Text(image, m.method, p + cv::Point(10, -8), 0.45);
  }
  return image;
}

cv::Mat EpisodeTimeline(const std::string& title, const std::vector<const FrameErrorRecord*>& records,
                        const std::vector<EventOutcome>& outcomes, const std::vector<GtEvent>& events,
                        const ScoreOptions& options) {
  cv::Mat image(490, 900, CV_8UC3, kWhite);
  Text(image, title, {300, 22}, 0.55);
  if (records.empty()) return image;
  const double first = records.front()->im_id, last = std::max(records.back()->im_id, records.front()->im_id + 1);
  const double y_max = 3.0 * options.threshold_fraction;
  const Axes error_axes{cv::Rect(60, 40, 780, 220), first, last, 0.0, y_max};
  const Axes visib_axes{cv::Rect(60, 330, 780, 80), first, last, 0.0, 1.0};
  const int band_top = 280, band_height = 24;
  // Events: shaded absence, then the success window.
  for (const GtEvent& event : events) {
    const int x0 = error_axes.Map(event.info.last_visible_image, 0).x;
    const int x1 = error_axes.Map(event.info.reappear_image, 0).x;
    const int x2 = error_axes.Map(std::min<double>(last, event.info.reappear_image + options.events.window), 0).x;
    for (const Axes* axes : {&error_axes, &visib_axes}) {
      cv::rectangle(image, cv::Rect(x0, axes->area.y, std::max(1, x1 - x0), axes->area.height), {215, 215, 215}, cv::FILLED);
      cv::rectangle(image, cv::Rect(x1, axes->area.y, std::max(1, x2 - x1), axes->area.height), {210, 240, 210}, cv::FILLED);
    }
  }
  error_axes.Draw(image, 5, 3, 0, 2, "", "ADD-S / d");
  visib_axes.Draw(image, 5, 2, 0, 1, "image id", "visib_fract");
  const int threshold_y = error_axes.Map(first, options.threshold_fraction).y;
  for (int x = error_axes.area.x; x < error_axes.area.x + error_axes.area.width; x += 10) {
    cv::line(image, {x, threshold_y}, {x + 5, threshold_y}, {0, 0, 200});
  }
  const int visib_y = visib_axes.Map(first, options.visib_threshold).y;
  for (int x = visib_axes.area.x; x < visib_axes.area.x + visib_axes.area.width; x += 10) {
    cv::line(image, {x, visib_y}, {x + 5, visib_y}, {0, 0, 200});
  }
  std::vector<cv::Point> error_line, visib_line;
  std::map<std::string, size_t> state_colors;
  for (size_t i = 0; i < records.size(); ++i) {
    const FrameErrorRecord& r = *records[i];
    const double x_next = i + 1 < records.size() ? records[i + 1]->im_id : r.im_id + 1;
    if (r.has_estimate) {
      error_line.push_back(error_axes.Map(r.im_id, std::min(r.error.adds / r.diameter_mm, y_max)));
    } else {
      if (error_line.size() > 1) cv::polylines(image, error_line, false, PaletteColor(0), 2, cv::LINE_AA);
      error_line.clear();
      const cv::Point top = error_axes.Map(r.im_id, y_max);
      cv::line(image, top, top + cv::Point(0, 8), {0, 0, 255}, 2);
    }
    visib_line.push_back(visib_axes.Map(r.im_id, r.visib_fract));
    const std::string state = r.state.empty() ? (r.has_estimate ? "pose" : "no estimate") : r.state;
    if (!state_colors.count(state)) state_colors[state] = state_colors.size() + 1;
    const int x0 = error_axes.Map(r.im_id, 0).x;
    const int x1 = std::min(error_axes.Map(x_next, 0).x, error_axes.area.x + error_axes.area.width);
    cv::rectangle(image, cv::Rect(x0, band_top, std::max(1, x1 - x0), band_height), PaletteColor(state_colors[state]),
                  cv::FILLED);
  }
  if (error_line.size() > 1) cv::polylines(image, error_line, false, PaletteColor(0), 2, cv::LINE_AA);
  if (visib_line.size() > 1) cv::polylines(image, visib_line, false, {60, 60, 60}, 1, cv::LINE_AA);
  Text(image, "state", {8, band_top + 16}, 0.4);
  int legend_x = 60;
  for (const auto& [state, color] : state_colors) {
    cv::rectangle(image, cv::Rect(legend_x, 460, 14, 14), PaletteColor(color), cv::FILLED);
    Text(image, state, {legend_x + 18, 472}, 0.42);
    legend_x += 30 + 9 * static_cast<int>(state.size());
  }
  for (const EventOutcome& outcome : outcomes) {
    if (!outcome.success) continue;
    const cv::Point p = error_axes.Map(outcome.success_image, 0);
    cv::drawMarker(image, {p.x, error_axes.area.y + 10}, {0, 140, 0}, cv::MARKER_TRIANGLE_DOWN, 12, 2);
  }
  Text(image, "grey: absent; green: success window; red: no estimate; dashed: thresholds", {legend_x + 10, 472},
       0.38, {80, 80, 80});
  return image;
}

std::string FileNameOf(const std::string& method) {
  std::string name = method;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  }
  return name.empty() ? "_" : name;
}

std::vector<fs::path> WritePlots(const std::vector<MethodScores>& methods,
                                 const std::vector<std::vector<FrameErrorRecord>>& records,
                                 const std::vector<GtEvent>& events, const fs::path& out_dir, bool all_timelines) {
  std::vector<fs::path> written;
  if (methods.empty()) return written;
  const ScoreOptions& options = methods.front().options;
  const auto write = [&](const fs::path& path, const cv::Mat& image) {
    WriteImageAtomically(path, image);
    written.push_back(path);
  };
  for (const std::string& family : methods.front().families) {
    for (const bool symmetric : {false, true}) {
      std::vector<Curve> curves;
      for (size_t m = 0; m < methods.size(); ++m) {
        std::vector<double> errors;
        for (const FrameErrorRecord& r : records[m]) {
          if (r.family != family || r.visib_fract < options.visib_threshold) continue;
          errors.push_back((symmetric ? r.error.adds : r.error.add) / r.diameter_mm);
        }
        if (!errors.empty()) curves.push_back({methods[m].method, RecallCurve(errors, options.threshold_fraction, 101)});
      }
      if (curves.empty()) continue;
      const std::string metric = symmetric ? "adds" : "add";
      write(out_dir / ("accuracy_" + family + "_" + metric + ".png"),
            AccuracyCurvePlot(family + ": " + (symmetric ? "ADD-S" : "ADD") + " accuracy-threshold curve", curves,
                              options.threshold_fraction));
    }
  }
  write(out_dir / "fps_vs_adds_ar.png", FpsAccuracyScatter(methods));
  for (size_t m = 0; m < methods.size(); ++m) {
    std::map<std::pair<int, int>, std::vector<const FrameErrorRecord*>> by_episode;
    for (const FrameErrorRecord& r : records[m]) by_episode[{r.scene_id, r.episode_id}].push_back(&r);
    for (auto& [key, episode_records] : by_episode) {
      std::vector<GtEvent> episode_events;
      for (const GtEvent& event : events) {
        if (event.scene_id == key.first && event.info.episode_id == key.second) episode_events.push_back(event);
      }
      if (episode_events.empty() && !all_timelines) continue;
      std::vector<EventOutcome> outcomes;
      for (const EventOutcome& outcome : methods[m].event_outcomes) {
        if (outcome.scene_id == key.first && outcome.episode_id == key.second) outcomes.push_back(outcome);
      }
      std::sort(episode_records.begin(), episode_records.end(),
                [](const auto* a, const auto* b) { return a->im_id < b->im_id; });
      const std::string name = "scene" + std::to_string(key.first) + "_episode" + std::to_string(key.second);
      write(out_dir / "timelines" / FileNameOf(methods[m].method) / (name + ".png"),
            EpisodeTimeline(methods[m].method + ": " + name, episode_records, outcomes, episode_events, options));
    }
  }
  return written;
}

}  // namespace rrbench::metrics
