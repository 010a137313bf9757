#include "calibration/corner_refinement.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "calibration/horizon_radius.h"
#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

// The saddle of the quadratic fitted to `blurred` (CV_32F) about *point, iterated; false when
// the neighbourhood is not a saddle. Each step solves the 6 × 6 normal equations of the weighted
// fit in coordinates centred on the current estimate.
bool FitSaddle(const cv::Mat& blurred, int half, const CornerRefinementOptions& options,
               cv::Point2f* point) {
  const int side = 2 * half + 1;
  // The weight: a Gaussian of half the half window, so the window spans ±2σ of it (its edge
  // counts e⁻² as much as its centre) and the far, step-like parts of the squares count little.
  const double spread = 0.5 * half;
  cv::Mat patch;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    cv::getRectSubPix(blurred, cv::Size(side, side), *point, patch, CV_32F);
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (int y = -half; y <= half; ++y) {
      for (int x = -half; x <= half; ++x) {
        const double w = std::exp(-(x * x + y * y) / (2.0 * spread * spread));
        Eigen::Matrix<double, 6, 1> row;
        row << x * x, x * y, y * y, x, y, 1.0;
        normal += w * row * row.transpose();
        rhs += w * row * static_cast<double>(patch.at<float>(y + half, x + half));
      }
    }
    const Eigen::Matrix<double, 6, 1> q = core::SolveSymmetric(normal, rhs);
    const double a = q[0], b = q[1], c = q[2], d = q[3], e = q[4];
    // ∇z = 0: [2a b; b 2c] (x, y) = −(d, e); a saddle needs det = 4ac − b² < 0.
    const double det = 4.0 * a * c - b * b;
    if (!(det < 0.0)) return false;
    const double dx = (b * e - 2.0 * c * d) / det, dy = (b * d - 2.0 * a * e) / det;
    if (!std::isfinite(dx) || !std::isfinite(dy)) return false;
    point->x += static_cast<float>(dx);
    point->y += static_cast<float>(dy);
    if (std::hypot(dx, dy) < options.epsilon_px) break;
  }
  return true;
}

}  // namespace

void CornerRefinementOptions::Validate() const {
  core::CheckRules(*this, "CornerRefinementOptions");
  core::RequireOption(half_window_px >= min_half_window_px, "CornerRefinementOptions",
                      "half_window_px", half_window_px, ">= min_half_window_px");
}

RefinedCorners RefineCorners(const cv::Mat& image, std::span<const cv::Point2f> seeds,
                             const CornerRefinementOptions& options) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("RefineCorners: empty image");
  RefinedCorners out{.corners = std::vector<cv::Point2f>(seeds.begin(), seeds.end())};
  if (seeds.size() < 2) return out;
  cv::Mat blurred = ToGrayFloat(image);
  cv::GaussianBlur(blurred, blurred, cv::Size(0, 0), options.blur_sigma_px);
  double shift_sum = 0.0;
  int refined = 0;
  for (size_t i = 0; i < seeds.size(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < seeds.size(); ++j) {
      if (j != i) nearest = std::min(nearest, static_cast<double>(cv::norm(seeds[i] - seeds[j])));
    }
    const int half =
        std::max(options.min_half_window_px,
                 std::min(options.half_window_px,
                          static_cast<int>(std::floor(options.max_window_fraction * nearest))));
    const cv::Point2f seed = seeds[i];
    // The window (and the step of a fit) must lie inside the image: getRectSubPix replicates the
    // border otherwise.
    const double margin = half + options.max_shift_px + 1.0;
    cv::Point2f corner = seed;
    if (seed.x - margin < 0.0 || seed.y - margin < 0.0 || seed.x + margin > blurred.cols - 1.0 ||
        seed.y + margin > blurred.rows - 1.0 || !FitSaddle(blurred, half, options, &corner)) {
      ++out.kept_seeds;
      continue;
    }
    const double shift = cv::norm(corner - seed);
    if (!(shift <= options.max_shift_px)) {
      ++out.kept_seeds;
      continue;
    }
    out.corners[i] = corner;
    shift_sum += shift;
    ++refined;
  }
  out.mean_shift_px = refined > 0 ? shift_sum / refined : 0.0;
  return out;
}

}  // namespace omnilrf::calibration
