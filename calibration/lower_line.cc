#include "calibration/lower_line.h"

#include <cmath>
#include <limits>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::calibration {

void LowerLineModel::Validate() const {
  const auto fail = [](const std::string& field, double value) {
    throw core::InvalidOptions("LowerLineModel::" + field + " = " + std::to_string(value) +
                               "; must be finite and > 0");
  };
  if (!(a_mm > 0.0) || !std::isfinite(a_mm)) fail("a_mm", a_mm);
  if (!(b_mm > 0.0) || !std::isfinite(b_mm)) fail("b_mm", b_mm);
  if (!(horizon_radius_px > 0.0) || !std::isfinite(horizon_radius_px)) {
    fail("horizon_radius_px", horizon_radius_px);
  }
  if (!(viewpoint_height_meters > 0.0)) fail("viewpoint_height_meters", viewpoint_height_meters);
  if (!centre_px.allFinite() || !std::isfinite(rotation_offset_degrees)) {
    throw core::InvalidOptions("LowerLineModel: centre and rotation offset must be finite");
  }
}

camera::HyperbolicCamera LowerLineModel::Camera() const {
  camera::HyperbolicCamera camera;
  camera.a_mm = a_mm;
  camera.b_mm = b_mm;
  camera.centre_px = centre_px;
  camera.focal_length_px = horizon_radius_px * 2.0 * b_mm * camera.c_mm() / (a_mm * a_mm);
  return camera;
}

double LowerLineModel::RadiusPx(double distance_meters, double height_meters) const {
  const camera::HyperbolicCamera camera = Camera();
  const auto pixel = camera.Project(
      Eigen::Vector3d(distance_meters, 0.0, height_meters - viewpoint_height_meters));
  return pixel ? pixel->x() - camera.centre_px.x() : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector2d LowerLineModel::Pixel(double range_meters, double lrf_angle_radians,
                                      double height_meters) const {
  const double azimuth = lrf_angle_radians - core::DegreesToRadians(rotation_offset_degrees);
  const double r = RadiusPx(range_meters, height_meters);
  return centre_px + r * Eigen::Vector2d(std::cos(azimuth), std::sin(azimuth));
}

}  // namespace omnilrf::calibration
