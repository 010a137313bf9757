#include "experiments/figures/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/io/atomic_file.h"
#include "models/core/error.h"

namespace omnilrf::experiments::figures {
namespace {

// A colour-blind-safe palette (Okabe & Ito 2008), in BGR.
const cv::Scalar kPalette[] = {{178, 114, 0},   {0, 159, 230},  {115, 158, 0},  {0, 94, 213},
                               {167, 121, 204}, {233, 180, 86}, {66, 228, 240}, {0, 0, 0}};

std::string TickLabel(double value, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals,
                std::abs(value) < step * 1e-6 ? 0.0 : value);
  return buffer;
}

void DrawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              int thickness = 1, const cv::Scalar& colour = {30, 30, 30}) {
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

cv::Size TextSize(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
}

}  // namespace

std::vector<double> NiceTicks(double low, double high, int target) {
  if (!(high > low)) return {low};
  const double raw = (high - low) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(low / step - 1e-9) * step; t <= high + step * 1e-9; t += step) {
    ticks.push_back(t);
  }
  return ticks;
}

cv::Mat RenderPlot(const PlotSpec& spec) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  bool has_bars = false;
  for (const auto& s : spec.series) {
    if (s.x.size() != s.y.size()) {
      throw core::InvalidInput("plot series '" + s.label + "' has " + std::to_string(s.x.size()) +
                               " x values but " + std::to_string(s.y.size()) + " y values");
    }
    has_bars |= s.style == PlotSeries::Style::kBars;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (has_bars) y_lo = std::min(y_lo, 0.0);
  if (x_hi <= x_lo) x_lo -= 0.5, x_hi += 0.5;
  if (y_hi <= y_lo) y_lo -= 0.5, y_hi += 0.5;
  const double y_margin = 0.05 * (y_hi - y_lo);
  x_lo = spec.x_min.value_or(x_lo);
  x_hi = spec.x_max.value_or(x_hi);
  y_lo = spec.y_min.value_or(has_bars && y_lo >= 0 ? y_lo : y_lo - y_margin);
  y_hi = spec.y_max.value_or(y_hi + y_margin);

  const int w = std::max(200, spec.width_pixels);
  const int h = std::max(150, spec.height_pixels);
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 48, bottom = 64;
  const cv::Rect area(left, top, w - left - right, h - top - bottom);
  auto to_px = [&](double x, double y) {
    const double u = (x - x_lo) / (x_hi - x_lo);
    const double v = (y - y_lo) / (y_hi - y_lo);
    return cv::Point(static_cast<int>(std::lround(area.x + u * area.width)),
                     static_cast<int>(std::lround(area.y + area.height - v * area.height)));
  };

  // Grid, ticks and labels.
  const auto x_ticks = NiceTicks(x_lo, x_hi, 8);
  const auto y_ticks = NiceTicks(y_lo, y_hi, 6);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (double t : x_ticks) {
    const cv::Point p = to_px(t, y_lo);
    cv::line(image, {p.x, area.y}, {p.x, area.y + area.height}, {230, 230, 230}, 1);
    const std::string label = TickLabel(t, x_step);
    DrawText(image, label, {p.x - TextSize(label, 0.45).width / 2, area.y + area.height + 20},
             0.45);
  }
  for (double t : y_ticks) {
    const cv::Point p = to_px(x_lo, t);
    cv::line(image, {area.x, p.y}, {area.x + area.width, p.y}, {230, 230, 230}, 1);
    const std::string label = TickLabel(t, y_step);
    DrawText(image, label, {area.x - 8 - TextSize(label, 0.45).width, p.y + 5}, 0.45);
  }
  cv::rectangle(image, area, {90, 90, 90}, 1);
  DrawText(image, spec.title, {left, 30}, 0.6, 1);
  DrawText(image, spec.x_label,
           {area.x + area.width / 2 - TextSize(spec.x_label, 0.5).width / 2, h - 16}, 0.5);
  {
    // Rotated y label: draw horizontally on a strip, then rotate it into place.
    const cv::Size size = TextSize(spec.y_label, 0.5);
    cv::Mat strip(size.height + 10, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    DrawText(strip, spec.y_label, {2, size.height + 3}, 0.5);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + area.height / 2 - rotated.rows / 2);
    if (rotated.rows + y0 <= h && rotated.cols + 4 <= left) {
      rotated.copyTo(image(cv::Rect(4, y0, rotated.cols, rotated.rows)));
    }
  }

  // Series, clipped to the plot area.
  cv::Mat plot_area = image(area);
  auto local = [&](double x, double y) { return to_px(x, y) - cv::Point(area.x, area.y); };
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const auto& s = spec.series[k];
    const cv::Scalar colour = kPalette[k % std::size(kPalette)];
    if (s.style == PlotSeries::Style::kBars) {
      double min_gap = x_hi - x_lo;
      for (size_t i = 1; i < s.x.size(); ++i)
        min_gap = std::min(min_gap, std::abs(s.x[i] - s.x[i - 1]));
      const double half = 0.4 * min_gap;
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        cv::Point a = local(s.x[i] - half, std::max(y_lo, 0.0));
        cv::Point b = local(s.x[i] + half, s.y[i]);
        if (b.x <= a.x) b.x = a.x + 1;
        cv::rectangle(
            plot_area,
            cv::Rect(cv::Point(a.x, std::min(a.y, b.y)), cv::Point(b.x, std::max(a.y, b.y) + 1)),
            colour, cv::FILLED);
      }
      continue;
    }
    const bool lines = s.style != PlotSeries::Style::kMarkers;
    const bool markers = s.style != PlotSeries::Style::kLine;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (lines && i > 0 && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i - 1])) {
        cv::line(plot_area, local(s.x[i - 1], s.y[i - 1]), local(s.x[i], s.y[i]), colour, 2,
                 cv::LINE_AA);
      }
      if (markers) cv::circle(plot_area, local(s.x[i], s.y[i]), 3, colour, cv::FILLED, cv::LINE_AA);
    }
  }

  // Legend, top right.
  int legend_y = area.y + 18;
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const auto& label = spec.series[k].label;
    if (label.empty()) continue;
    const cv::Size size = TextSize(label, 0.45);
    const int x = area.x + area.width - size.width - 40;
    cv::rectangle(image, cv::Rect(x - 4, legend_y - 13, size.width + 38, 18), {255, 255, 255},
                  cv::FILLED);
    cv::line(image, {x, legend_y - 4}, {x + 24, legend_y - 4}, kPalette[k % std::size(kPalette)],
             3);
    DrawText(image, label, {x + 30, legend_y}, 0.45);
    legend_y += 20;
  }
  return image;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  io::WriteFileAtomicallyWith(path,
                              [&](const std::string& temp) { return cv::imwrite(temp, image); });
}

void WritePlotPng(const std::string& path, const PlotSpec& spec) {
  WritePng(path, RenderPlot(spec));
}

}  // namespace omnilrf::experiments::figures
