#include "calibration/rim_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "models/camera/image_ops.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

struct Candidate {
  Eigen::Vector2d point;
  double strength;
  int ray;
};

std::vector<Candidate> ProfileCandidates(const cv::Mat& gray, const Eigen::Vector2d& centre,
                                         double min_radius, double max_radius,
                                         const RimDetectorOptions& options) {
  std::vector<Candidate> out;
  const double lo_x = options.border_margin_px, lo_y = options.border_margin_px;
  const double hi_x = gray.cols - 2 - options.border_margin_px;
  const double hi_y = gray.rows - 2 - options.border_margin_px;
  const int half = std::max(1, static_cast<int>(std::lround(1.0 / options.step_px)));
  std::vector<float> profile;
  std::vector<double> g;
  for (int k = 0; k < options.rays; ++k) {
    const double theta = 2.0 * core::kPi * k / options.rays;
    const Eigen::Vector2d dir(std::cos(theta), std::sin(theta));
    profile.clear();
    for (double r = min_radius; r <= max_radius; r += options.step_px) {
      const Eigen::Vector2d p = centre + r * dir;
      if (p.x() < lo_x || p.y() < lo_y || p.x() > hi_x || p.y() > hi_y) break;
      profile.push_back(static_cast<float>(camera::SampleBilinear(gray, p.x(), p.y())));
    }
    const int n = static_cast<int>(profile.size());
    if (n < 2 * half + 3) continue;
    g.assign(n, 0.0);
    for (int j = half; j + half < n; ++j) {
      const double d = (profile[j + half] - profile[j - half]) / (2.0 * half * options.step_px);
      switch (options.polarity) {
        case EdgePolarity::kAny:
          g[j] = std::abs(d);
          break;
        case EdgePolarity::kBrightInside:
          g[j] = -d;
          break;
        case EdgePolarity::kDarkInside:
          g[j] = d;
          break;
      }
    }
    std::vector<std::pair<double, int>> peaks;
    for (int j = half + 1; j + half + 1 < n; ++j) {
      if (g[j] >= options.min_gradient && g[j] > g[j - 1] && g[j] >= g[j + 1]) {
        peaks.emplace_back(g[j], j);
      }
    }
    std::sort(peaks.begin(), peaks.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    if (static_cast<int>(peaks.size()) > options.candidates_per_ray) {
      // The outermost edge is kept too: beyond the mirror's boundary there is only housing.
      const auto outermost =
          *std::max_element(peaks.begin(), peaks.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; });
      peaks.resize(options.candidates_per_ray);
      if (std::find(peaks.begin(), peaks.end(), outermost) == peaks.end())
        peaks.push_back(outermost);
    }
    for (const auto& [strength, j] : peaks) {
      const double a = g[j - 1], b = g[j], c = g[j + 1];
      const double denom = a - 2.0 * b + c;
      const double delta = denom < 0.0 ? std::clamp(0.5 * (a - c) / denom, -0.5, 0.5) : 0.0;
      const double r = min_radius + (j + delta) * options.step_px;
      out.push_back({centre + r * dir, strength, k});
    }
  }
  return out;
}

}  // namespace

void RimDetectorOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const char* rule) {
    throw core::InvalidOptions("RimDetectorOptions::" + field + " = " + std::to_string(value) +
                               "; " + rule);
  };
  if (rays < 16) fail("rays", rays, "must be >= 16");
  if (!(min_radius_fraction >= 0.0))
    fail("min_radius_fraction", min_radius_fraction, "must be >= 0");
  if (!(max_radius_fraction > min_radius_fraction)) {
    fail("max_radius_fraction", max_radius_fraction, "must be > min_radius_fraction");
  }
  if (!(smoothing_sigma_px >= 0.0)) fail("smoothing_sigma_px", smoothing_sigma_px, "must be >= 0");
  if (!(step_px > 0.0 && step_px <= 2.0)) fail("step_px", step_px, "must be in (0, 2]");
  if (candidates_per_ray < 1) fail("candidates_per_ray", candidates_per_ray, "must be >= 1");
  if (!(min_gradient > 0.0)) fail("min_gradient", min_gradient, "must be > 0");
  if (!(border_margin_px >= 0.0)) fail("border_margin_px", border_margin_px, "must be >= 0");
  if (passes < 1) fail("passes", passes, "must be >= 1");
  robust.Validate();
}

RimDetectorOptions RimDetectorOptions::InnerDisc() {
  return {.min_radius_fraction = 0.04,
          .max_radius_fraction = 0.15,
          .polarity = EdgePolarity::kDarkInside,
          .candidates_per_ray = 2};
}

RimDetection DetectRim(const cv::Mat& image, const RimDetectorOptions& options) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("DetectRim: empty image");
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    gray = image;
  }
  gray.convertTo(gray, CV_32F, image.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  if (options.smoothing_sigma_px > 0.0) {
    cv::GaussianBlur(gray, gray, cv::Size(0, 0), options.smoothing_sigma_px);
  }
  const double short_side = std::min(gray.cols, gray.rows);
  double min_radius = options.min_radius_fraction * short_side;
  double max_radius = options.max_radius_fraction * short_side;
  Eigen::Vector2d centre = options.initial_centre_px.value_or(
      Eigen::Vector2d(0.5 * (gray.cols - 1), 0.5 * (gray.rows - 1)));
  RimDetection detection;
  for (int pass = 0; pass < options.passes; ++pass) {
    const std::vector<Candidate> candidates =
        ProfileCandidates(gray, centre, min_radius, max_radius, options);
    detection.candidates = candidates.size();
    if (candidates.size() < 10) {
      throw core::Error("no circular edge found: " + std::to_string(candidates.size()) +
                        " edge candidates with |dI/dr| >= " + std::to_string(options.min_gradient) +
                        " in the radius band [" + std::to_string(min_radius) + ", " +
                        std::to_string(max_radius) + "] px (blank or all-black image?)");
    }
    std::vector<Eigen::Vector2d> points;
    points.reserve(candidates.size());
    for (const auto& c : candidates) points.push_back(c.point);
    RobustCircleFitOptions robust = options.robust;
    robust.min_radius_px = std::max(robust.min_radius_px, 0.9 * min_radius);
    robust.seed =
        core::DeriveSeed(options.robust.seed, "rim-pass", static_cast<std::uint64_t>(pass));
    const RobustCircleFitResult fit = FitCircleRobust(points, robust);
    std::vector<bool> ray_hit(options.rays, false);
    for (size_t i : fit.inliers) ray_hit[candidates[i].ray] = true;
    std::vector<size_t> kept = fit.inliers;
    detection.fit = fit.fit;
    if (options.balance_antipodal && options.rays % 2 == 0) {
      std::vector<size_t> balanced;
      for (size_t i : fit.inliers) {
        if (ray_hit[(candidates[i].ray + options.rays / 2) % options.rays]) balanced.push_back(i);
      }
      if (balanced.size() >= 24 && balanced.size() < kept.size()) {
        std::vector<Eigen::Vector2d> subset;
        for (size_t i : balanced) subset.push_back(points[i]);
        detection.fit = FitCircle(subset, {.method = CircleFitMethod::kGeometric});
        kept = std::move(balanced);
        std::fill(ray_hit.begin(), ray_hit.end(), false);
        for (size_t i : kept) ray_hit[candidates[i].ray] = true;
      }
    }
    detection.edge_points_px.clear();
    for (size_t i : kept) detection.edge_points_px.push_back(points[i]);
    // Support: rays with a candidate within the RANSAC threshold of the final circle (the trimmed
    // fit uses fewer, but the rim's presence is judged at the sampling tolerance).
    std::vector<bool> ray_support(options.rays, false);
    const Circle& final_circle = detection.fit.circle;
    for (const auto& c : candidates) {
      if (std::abs((c.point - final_circle.centre_px).norm() - final_circle.radius_px) <
          options.robust.inlier_threshold_px) {
        ray_support[c.ray] = true;
      }
    }
    detection.rays_with_rim =
        static_cast<int>(std::count(ray_support.begin(), ray_support.end(), true));
    if (detection.rays_with_rim < std::max(12, options.rays / 20)) {
      throw core::Error("no circular edge found: the best circle is supported by only " +
                        std::to_string(detection.rays_with_rim) + " of " +
                        std::to_string(options.rays) + " radial profiles");
    }
    centre = detection.fit.circle.centre_px;
    // The next pass looks only near the circle found, from its centre.
    const double radius = detection.fit.circle.radius_px;
    const double band = std::max(8.0, 0.03 * radius);
    min_radius = std::max(1.0, radius - band);
    max_radius = radius + band;
  }
  return detection;
}

cv::Mat DrawRimOverlay(const cv::Mat& image, const RimDetection& detection) {
  cv::Mat overlay;
  if (image.channels() == 1) {
    cv::Mat eight;
    image.convertTo(eight, CV_8U);
    cv::cvtColor(eight, overlay, cv::COLOR_GRAY2BGR);
  } else {
    image.convertTo(overlay, CV_8UC3);
  }
  constexpr int kShift = 4;  // sub-pixel drawing
  auto fixed = [](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * (1 << kShift))),
                     static_cast<int>(std::lround(p.y() * (1 << kShift))));
  };
  for (const auto& p : detection.edge_points_px) {
    cv::circle(overlay, fixed(p), 2 << kShift, cv::Scalar(0, 255, 255), 1, cv::LINE_AA, kShift);
  }
  const auto& c = detection.fit.circle;
  cv::circle(overlay, fixed(c.centre_px),
             static_cast<int>(std::lround(c.radius_px * (1 << kShift))), cv::Scalar(0, 0, 255), 1,
             cv::LINE_AA, kShift);
  const cv::Point centre = fixed(c.centre_px);
  const int arm = 12 << kShift;
  cv::line(overlay, centre - cv::Point(arm, 0), centre + cv::Point(arm, 0), cv::Scalar(0, 0, 255),
           1, cv::LINE_AA, kShift);
  cv::line(overlay, centre - cv::Point(0, arm), centre + cv::Point(0, arm), cv::Scalar(0, 0, 255),
           1, cv::LINE_AA, kShift);
  return overlay;
}

}  // namespace omnilrf::calibration
