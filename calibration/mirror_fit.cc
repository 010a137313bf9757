#include "calibration/mirror_fit.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "models/camera/image_ops.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {}  // namespace

void MirrorFitOptions::Validate() const {
  const auto fail = [](const std::string& field, double value, const char* rule) {
    throw core::InvalidOptions("MirrorFitOptions::" + field + " = " + std::to_string(value) + "; " +
                               rule);
  };
  if (!(px_per_mm > 0.0) || !std::isfinite(px_per_mm)) {
    fail("px_per_mm", px_per_mm, "must be finite and > 0");
  }
  if (!(canny_low >= 0.0 && canny_high >= canny_low)) {
    fail("canny_high", canny_high, "needs 0 <= canny_low <= canny_high");
  }
  if (!(smoothing_sigma_px >= 0.0)) fail("smoothing_sigma_px", smoothing_sigma_px, "must be >= 0");
  if (top_margin_px < 0) fail("top_margin_px", top_margin_px, "must be >= 0");
  if (!(max_residual_rms_px > 0.0)) {
    fail("max_residual_rms_px", max_residual_rms_px, "must be > 0");
  }
  fit.Validate();
}

MirrorFit FitMirrorProfile(const cv::Mat& image, const MirrorFitOptions& options) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("FitMirrorProfile: empty image");
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  gray.convertTo(gray, CV_8U);
  cv::Rect region = options.region.value_or(cv::Rect(0, 0, gray.cols, gray.rows));
  region &= cv::Rect(0, 0, gray.cols, gray.rows);
  if (region.area() == 0) throw core::InvalidInput("FitMirrorProfile: the region is empty");
  cv::Mat smooth;
  if (options.smoothing_sigma_px > 0.0) {
    cv::GaussianBlur(gray, smooth, cv::Size(), options.smoothing_sigma_px);
  } else {
    smooth = gray;
  }
  cv::Mat edges;
  cv::Canny(smooth, edges, options.canny_low, options.canny_high, 3, true);
  cv::Mat gx, gy, magnitude;
  cv::Sobel(smooth, gx, CV_32F, 1, 0);
  cv::Sobel(smooth, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, magnitude);
  std::vector<cv::Point> pixels;
  int top = region.y + region.height;
  for (int v = region.y; v < region.y + region.height; ++v) {
    for (int u = region.x; u < region.x + region.width; ++u) {
      if (edges.at<std::uint8_t>(v, u)) {
        pixels.emplace_back(u, v);
        top = std::min(top, v);
      }
    }
  }
  MirrorFit fit;
  for (const cv::Point& p : pixels) {
    if (p.y < top + options.top_margin_px) continue;
    Eigen::Vector2d point(p.x, p.y);
    if (options.subpixel) {
      const Eigen::Vector2d g(gx.at<float>(p), gy.at<float>(p));
      if (g.norm() > 0.0) {
        const Eigen::Vector2d n = g.normalized();
        const double m0 = camera::SampleBilinear(magnitude, p.x - n.x(), p.y - n.y());
        const double m1 = magnitude.at<float>(p);
        const double m2 = camera::SampleBilinear(magnitude, p.x + n.x(), p.y + n.y());
        const double denominator = m0 - 2.0 * m1 + m2;
        if (denominator < 0.0) {
          const double offset = 0.5 * (m0 - m2) / denominator;
          if (std::abs(offset) <= 1.0) point += offset * n;
        }
      }
    }
    fit.edge_points_px.push_back(point);
  }
  if (fit.edge_points_px.size() < 20) {
    throw core::Error("FitMirrorProfile: only " + std::to_string(fit.edge_points_px.size()) +
                      " edge points on the mirror; need >= 20 (is the mirror in the region?)");
  }
  fit.hyperbola = FitHyperbola(fit.edge_points_px, options.fit);
  if (fit.hyperbola.residual_rms > options.max_residual_rms_px) {
    throw core::Error("the edges are not one hyperbola (Sampson RMS " +
                      std::to_string(fit.hyperbola.residual_rms) + " px > " +
                      std::to_string(options.max_residual_rms_px) +
                      " px); select the mirror with --region");
  }
  fit.b_mm = fit.hyperbola.transverse_semi_axis / options.px_per_mm;
  fit.a_mm = fit.hyperbola.conjugate_semi_axis / options.px_per_mm;
  fit.c_mm = std::hypot(fit.a_mm, fit.b_mm);
  return fit;
}

cv::Mat DrawMirrorOverlay(const cv::Mat& image, const MirrorFit& fit) {
  cv::Mat overlay;
  if (image.channels() == 1) {
    cv::cvtColor(image, overlay, cv::COLOR_GRAY2BGR);
  } else {
    overlay = image.clone();
  }
  for (const auto& p : fit.edge_points_px) {
    cv::circle(
        overlay,
        cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))), 1,
        cv::Scalar(0, 255, 0), -1);
  }
  // The fitted branch through the points: x = centre + a sinh(t) (conjugate), b cosh(t) along the
  // transverse axis, on the side of the points.
  const HyperbolaFit& h = fit.hyperbola;
  const Eigen::Vector2d t_axis = h.transverse_axis;
  const Eigen::Vector2d c_axis(-t_axis.y(), t_axis.x());
  double side = 0.0;
  for (const auto& p : fit.edge_points_px) side += (p - h.centre).dot(t_axis);
  const double sign = side >= 0.0 ? 1.0 : -1.0;
  std::vector<cv::Point> curve;
  for (double t = -2.5; t <= 2.5; t += 0.01) {
    const Eigen::Vector2d q = h.centre + sign * h.transverse_semi_axis * std::cosh(t) * t_axis +
                              h.conjugate_semi_axis * std::sinh(t) * c_axis;
    curve.emplace_back(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
  }
  cv::polylines(overlay, curve, false, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  return overlay;
}

}  // namespace omnilrf::calibration
