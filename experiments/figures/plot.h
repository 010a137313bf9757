// Small PNG plots for the report (line, marker and bar series on linear axes), drawn with
// OpenCV so the figures need no plotting stack. Deterministic: same data, same bytes.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace omnilrf::experiments::figures {

struct PlotSeries {
  enum class Style { kLine, kLineMarkers, kMarkers, kBars };
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  Style style = Style::kLine;
};

struct PlotSpec {
  std::string title;
  std::string x_label;  // with unit, e.g. "distance (m)"
  std::string y_label;
  std::vector<PlotSeries> series;
  std::optional<double> x_min, x_max, y_min, y_max;  // automatic (with margins) when unset
  int width_pixels = 960;
  int height_pixels = 560;
};

// Renders the plot; throws core::InvalidInput if a series has x/y of different lengths.
cv::Mat RenderPlot(const PlotSpec& spec);
// Renders and writes a PNG atomically.
void WritePlotPng(const std::string& path, const PlotSpec& spec);
// Writes any image atomically as PNG.
void WritePng(const std::string& path, const cv::Mat& image);

// "Nice" tick positions (1, 2, 5 × 10^k steps) covering [low, high] with about `target` ticks.
std::vector<double> NiceTicks(double low, double high, int target = 6);

}  // namespace omnilrf::experiments::figures
