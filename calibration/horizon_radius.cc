#include "calibration/horizon_radius.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "models/camera/image_ops.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

void Require(bool ok, const char* field, double value, const char* rule) {
  core::RequireOption(ok, "BandEdgeOptions", field, value, rule);
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

void BandEdgeOptions::Validate() const {
  Require(std::isfinite(expected_radius_px) && expected_radius_px > 0.0, "expected_radius_px",
          expected_radius_px, "> 0");
  Require(std::isfinite(window_px) && window_px > 0.0, "window_px", window_px, "> 0");
  Require(std::isfinite(step_px) && step_px > 0.0 && step_px <= window_px, "step_px", step_px,
          "in (0, window_px]");
  Require(std::isfinite(min_contrast) && min_contrast >= 0.0, "min_contrast", min_contrast, ">= 0");
}

double MeasureBandEdgePx(const cv::Mat& gray, const Eigen::Vector2d& centre_px,
                         double azimuth_radians, const BandEdgeOptions& options) {
  const double step = options.step_px, expected = options.expected_radius_px;
  const Eigen::Vector2d direction(std::cos(azimuth_radians), std::sin(azimuth_radians));
  std::vector<double> radius, level;
  for (double r = expected - options.window_px; r <= expected + options.window_px; r += step) {
    const Eigen::Vector2d p = centre_px + r * direction;
    if (p.x() < 0 || p.y() < 0 || p.x() >= gray.cols - 1 || p.y() >= gray.rows - 1) continue;
    level.push_back(camera::SampleBilinear(gray, p.x(), p.y()));
    radius.push_back(r);
  }
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  if (level.size() < 3) return kNone;
  const auto [lo, hi] = std::minmax_element(level.begin(), level.end());
  if (*hi - *lo < options.min_contrast) return kNone;
  const double mid = 0.5 * (*lo + *hi);
  double best = kNone;
  for (size_t i = 0; i + 1 < level.size(); ++i) {
    if (level[i] < mid && level[i + 1] >= mid) {
      const double r = radius[i] + step * (mid - level[i]) / (level[i + 1] - level[i]);
      if (std::isnan(best) || std::abs(r - expected) < std::abs(best - expected)) best = r;
    }
  }
  return best;
}

cv::Mat ToGrayFloat(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  cv::Mat out;
  gray.convertTo(out, CV_32F);
  return out;
}

HorizonRadius MeasureHorizonRadius(const cv::Mat& image, const Eigen::Vector2d& centre_px,
                                   int azimuths, const BandEdgeOptions& options) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("MeasureHorizonRadius: empty image");
  if (azimuths < 1) throw core::InvalidInput("MeasureHorizonRadius: azimuths must be >= 1");
  if (!centre_px.allFinite()) throw core::InvalidInput("MeasureHorizonRadius: centre not finite");
  const cv::Mat gray = ToGrayFloat(image);
  HorizonRadius h{.azimuths = azimuths};
  for (int k = 0; k < azimuths; ++k) {
    const double azimuth = core::DegreesToRadians(360.0 * k / azimuths);
    const double r = MeasureBandEdgePx(gray, centre_px, azimuth, options);
    if (!std::isfinite(r)) continue;
    h.azimuths_radians.push_back(azimuth);
    h.radii_px.push_back(r);
  }
  if (h.radii_px.empty()) {
    throw core::InvalidInput("no dark-to-bright edge within " + std::to_string(options.window_px) +
                             " px of radius " + std::to_string(options.expected_radius_px) +
                             " px on any of " + std::to_string(azimuths) + " rays");
  }
  h.radius_px = Median(h.radii_px);
  double sum_abs = 0.0;
  for (double r : h.radii_px) {
    sum_abs += std::abs(r - h.radius_px);
    h.max_abs_difference_px = std::max(h.max_abs_difference_px, std::abs(r - h.radius_px));
  }
  h.mean_abs_difference_px = sum_abs / static_cast<double>(h.radii_px.size());
  h.error_percent = 100.0 * h.mean_abs_difference_px / h.radius_px;
  return h;
}

double MedianBandEdgePx(const cv::Mat& gray, const Eigen::Vector2d& centre_px,
                        const std::vector<double>& azimuths_radians,
                        const BandEdgeOptions& options) {
  options.Validate();
  std::vector<double> radii;
  for (double azimuth : azimuths_radians) {
    const double r = MeasureBandEdgePx(gray, centre_px, azimuth, options);
    if (std::isfinite(r)) radii.push_back(r);
  }
  return radii.empty() ? std::numeric_limits<double>::quiet_NaN() : Median(radii);
}

}  // namespace omnilrf::calibration
