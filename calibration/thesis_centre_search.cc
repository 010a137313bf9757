#include "calibration/thesis_centre_search.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

// Step 1–2: the cut and the RGB threshold.
cv::Mat GrayBoardMask(const cv::Mat& bgr, const Eigen::Vector2d& centre,
                      const CentreSearchOptions& o) {
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  const double cut2 = o.cut_radius_px * o.cut_radius_px;
  const int v0 = std::max(0, static_cast<int>(std::floor(centre.y() - o.cut_radius_px)));
  const int v1 = std::min(bgr.rows - 1, static_cast<int>(std::ceil(centre.y() + o.cut_radius_px)));
  for (int v = v0; v <= v1; ++v) {
    const auto* row = bgr.ptr<cv::Vec3b>(v);
    auto* out = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const double du = u - centre.x(), dv = v - centre.y();
      if (du * du + dv * dv > cut2) continue;
      const int b = row[u][0], g = row[u][1], r = row[u][2];
      const int spread = std::max({b, g, r}) - std::min({b, g, r});
      const int level = (b + g + r) / 3;
      if (spread <= o.max_channel_spread && level >= o.min_level && level <= o.max_level) {
        out[u] = 255;
      }
    }
  }
  return mask;
}

// The seed: the first well-supported board pixel below the centre.
std::optional<cv::Point> FindSeed(const cv::Mat& mask, const Eigen::Vector2d& centre, int support) {
  const int u = static_cast<int>(std::lround(centre.x()));
  if (u < 1 || u >= mask.cols - 1) return std::nullopt;
  for (int v = std::max(1, static_cast<int>(std::lround(centre.y()))); v < mask.rows - 1; ++v) {
    if (!mask.at<std::uint8_t>(v, u)) continue;
    int count = 0;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) count += mask.at<std::uint8_t>(v + dv, u + du) ? 1 : 0;
    }
    if (count - 1 >= support) return cv::Point(u, v);
  }
  return std::nullopt;
}

}  // namespace

void CentreSearchOptions::Validate() const {
  const auto fail = [](const std::string& field, double value, const char* rule) {
    throw core::InvalidOptions("CentreSearchOptions::" + field + " = " + std::to_string(value) +
                               "; " + rule);
  };
  if (!(cut_radius_px > 1.0)) fail("cut_radius_px", cut_radius_px, "must be > 1");
  if (max_channel_spread < 0) fail("max_channel_spread", max_channel_spread, "must be >= 0");
  if (min_level < 0 || min_level > max_level || max_level > 255) {
    fail("min_level", min_level, "needs 0 <= min_level <= max_level <= 255");
  }
  if (seed_support < 0 || seed_support > 8) fail("seed_support", seed_support, "must be in [0, 8]");
  if (max_iterations < 1) fail("max_iterations", max_iterations, "must be >= 1");
  if (!(tolerance_px > 0.0)) fail("tolerance_px", tolerance_px, "must be > 0");
  if (!(max_residual_rms_px > 0.0)) {
    fail("max_residual_rms_px", max_residual_rms_px, "must be > 0");
  }
  if (initial_centre_px && !initial_centre_px->allFinite()) {
    fail("initial_centre_px", initial_centre_px->x(), "must be finite");
  }
  fit.Validate();
}

CentreSearchResult SearchProjectionCentre(const cv::Mat& bgr, const CentreSearchOptions& options) {
  options.Validate();
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw core::InvalidInput("SearchProjectionCentre: needs a non-empty 8-bit BGR image");
  }
  CentreSearchResult result;
  Eigen::Vector2d centre = options.initial_centre_px.value_or(
      Eigen::Vector2d(std::round((bgr.cols - 1) / 2.0), std::round((bgr.rows - 1) / 2.0)));
  result.iterations.push_back({.centre_px = centre});
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const cv::Mat mask = GrayBoardMask(bgr, centre, options);
    const auto seed = FindSeed(mask, centre, options.seed_support);
    if (!seed) {
      throw core::Error("no gray board found below the centre guess (" +
                        std::to_string(centre.x()) + ", " + std::to_string(centre.y()) + ")");
    }
    // Step 3: region growing (4-connected) from the seed.
    cv::Mat region(mask.rows + 2, mask.cols + 2, CV_8U, cv::Scalar(0));
    cv::floodFill(mask, region, *seed, cv::Scalar(0), nullptr, cv::Scalar(0), cv::Scalar(0),
                  4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
    region = region(cv::Rect(1, 1, mask.cols, mask.rows)).clone();
    // Step 4: fill the holes (everything the outside cannot reach).
    cv::Mat outside(region.rows + 4, region.cols + 4, CV_8U, cv::Scalar(0));
    cv::Mat padded;
    cv::copyMakeBorder(region, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::floodFill(padded, outside, cv::Point(0, 0), cv::Scalar(0), nullptr, cv::Scalar(0),
                  cv::Scalar(0), 4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
    cv::Mat filled = outside(cv::Rect(2, 2, region.cols, region.rows)) == 0;
    // Step 5: the outer boundary and the least-squares circle.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(filled, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) throw core::Error("the gray board region has no boundary");
    const auto largest = std::max_element(
        contours.begin(), contours.end(),
        [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
    std::vector<Eigen::Vector2d> boundary;
    boundary.reserve(largest->size());
    for (const cv::Point& p : *largest) boundary.emplace_back(p.x, p.y);
    if (boundary.size() < 8) throw core::Error("the gray board region is too small to fit");
    result.fit = FitCircle(boundary, options.fit);
    if (result.fit.residual_rms_px > options.max_residual_rms_px) {
      throw core::Error("the gray region's outline is not a circle (residual RMS " +
                        std::to_string(result.fit.residual_rms_px) + " px > " +
                        std::to_string(options.max_residual_rms_px) + " px)");
    }
    result.region = filled;
    result.boundary = std::move(boundary);
    const Eigen::Vector2d next = result.fit.circle.centre_px;
    result.iterations.push_back({.centre_px = next,
                                 .radius_px = result.fit.circle.radius_px,
                                 .residual_rms_px = result.fit.residual_rms_px,
                                 .boundary_points = result.boundary.size()});
    const double step = (next - centre).norm();
    centre = next;
    if (step < options.tolerance_px) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace omnilrf::calibration
