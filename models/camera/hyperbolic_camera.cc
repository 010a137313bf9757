#include "models/camera/hyperbolic_camera.h"

#include <cmath>
#include <string>

#include "models/core/error.h"

namespace omnilrf::camera {

double HyperbolicCamera::c_mm() const { return std::sqrt(a_mm * a_mm + b_mm * b_mm); }

void HyperbolicCamera::Validate() const {
  const auto fail = [](const std::string& field, double value, const std::string& rule) {
    throw core::InvalidOptions("HyperbolicCamera::" + field + " = " + std::to_string(value) + "; " +
                               rule);
  };
  if (!(a_mm > 0.0) || !std::isfinite(a_mm)) fail("a_mm", a_mm, "must be finite and > 0");
  if (!(b_mm > 0.0) || !std::isfinite(b_mm)) fail("b_mm", b_mm, "must be finite and > 0");
  if (!(focal_length_px > 0.0) || !std::isfinite(focal_length_px)) {
    fail("focal_length_px", focal_length_px, "must be finite and > 0");
  }
  if (!centre_px.allFinite()) fail("centre_px", centre_px.x(), "must be finite");
  if (width_px <= 0) fail("width_px", width_px, "must be > 0");
  if (height_px <= 0) fail("height_px", height_px, "must be > 0");
  if (!(inner_radius_px >= 0.0)) fail("inner_radius_px", inner_radius_px, "must be >= 0");
  if (!(rim_radius_px > inner_radius_px)) {
    fail("rim_radius_px", rim_radius_px, "must exceed inner_radius_px");
  }
  if (!(rim_radius_px < focal_length_px * a_mm / b_mm)) {
    fail("rim_radius_px", rim_radius_px,
         "must be below the asymptote radius f a/b = " +
             std::to_string(focal_length_px * a_mm / b_mm));
  }
}

std::optional<Eigen::Vector2d> HyperbolicCamera::Project(const Eigen::Vector3d& point) const {
  const double norm = point.norm();
  if (!(norm > 0.0)) return std::nullopt;
  const Eigen::Vector3d v = point / norm;
  const double c = c_mm();
  const double denominator = b_mm - c * v.z();
  if (!(denominator > 0.0)) return std::nullopt;
  const double lambda = a_mm * a_mm / denominator;
  // M relative to F' = M_F + (0, 0, 2c).
  const double depth = 2.0 * c + lambda * v.z();
  return Eigen::Vector2d(centre_px.x() + focal_length_px * lambda * v.x() / depth,
                         centre_px.y() + focal_length_px * lambda * v.y() / depth);
}

std::optional<Eigen::Vector3d> HyperbolicCamera::BackProject(const Eigen::Vector2d& pixel) const {
  const double x = (pixel.x() - centre_px.x()) / focal_length_px;
  const double y = (pixel.y() - centre_px.y()) / focal_length_px;
  const double c = c_mm();
  const double denominator = c - b_mm * std::sqrt(1.0 + x * x + y * y);
  if (!(denominator > 0.0)) return std::nullopt;
  const double s = a_mm * a_mm / denominator;
  // M − F = F' + s (x, y, 1) − F = (s x, s y, s − 2c).
  return Eigen::Vector3d(s * x, s * y, s - 2.0 * c).normalized();
}

std::optional<double> HyperbolicCamera::RadiusAtElevationPx(double elevation_radians) const {
  const auto pixel =
      Project(Eigen::Vector3d(std::cos(elevation_radians), 0.0, std::sin(elevation_radians)));
  if (!pixel) return std::nullopt;
  return pixel->x() - centre_px.x();
}

double HyperbolicCamera::HorizonRadiusPx() const {
  return focal_length_px * a_mm * a_mm / (2.0 * b_mm * c_mm());
}

bool HyperbolicCamera::SeesWorld(const Eigen::Vector2d& pixel) const {
  const double r = (pixel - centre_px).norm();
  return r >= inner_radius_px && r <= rim_radius_px;
}

}  // namespace omnilrf::camera
