// The rig file's members from the calibration steps' results (rig.h): one conversion each.
#include <cmath>

#include "calibration/rig.h"
#include "models/core/error.h"

namespace omnilrf::calibration {

RigCentre RigCentre::Combine(std::string feature, std::vector<RigCentreImage> images) {
  if (images.empty()) throw core::InvalidInput("RigCentre::Combine: no image");
  RigCentre c{.feature = std::move(feature), .images = std::move(images)};
  const double n = static_cast<double>(c.images.size());
  double rms_sq = 0.0;
  for (const RigCentreImage& image : c.images) {
    c.centre_px += image.centre_px / n;
    c.radius_px += image.radius_px / n;
    rms_sq += image.residual_rms_px * image.residual_rms_px / n;
  }
  Eigen::Vector2d var = Eigen::Vector2d::Zero();
  for (const RigCentreImage& image : c.images) {
    var += (image.centre_px - c.centre_px).cwiseAbs2() / n;
  }
  c.spread_px = var.cwiseSqrt();
  c.residual_rms_px = std::sqrt(rms_sq);
  if (c.images.size() == 1) {  // exactly the image's own values
    c.centre_px = c.images.front().centre_px;
    c.radius_px = c.images.front().radius_px;
    c.residual_rms_px = c.images.front().residual_rms_px;
  }
  return c;
}

RigCentreImage CentreImageFromFit(std::string image, const CircleFitResult& fit) {
  return RigCentreImage{.image = std::move(image),
                        .centre_px = fit.circle.centre_px,
                        .centre_stddev_px = fit.centre_stddev_px,
                        .radius_px = fit.circle.radius_px,
                        .radius_stddev_px = fit.radius_stddev_px,
                        .residual_rms_px = fit.residual_rms_px,
                        .points = static_cast<int>(fit.residuals_px.size())};
}

RigMirror MirrorFromFit(const MirrorFit& fit, double px_per_mm, std::string image) {
  return RigMirror{.a_mm = fit.a_mm,
                   .b_mm = fit.b_mm,
                   .c_mm = fit.c_mm,
                   .conic = fit.hyperbola.conic,
                   .centre_px = fit.hyperbola.centre,
                   .residual_rms_px = fit.hyperbola.residual_rms,
                   .edge_points = static_cast<int>(fit.edge_points_px.size()),
                   .px_per_mm = px_per_mm,
                   .image = std::move(image)};
}

RigDistancePixel DistancePixelFromFit(const PolynomialFit& fit) {
  return RigDistancePixel{.degree = static_cast<int>(fit.coefficients.size()) - 1,
                          .coefficients = fit.coefficients,
                          .coefficient_stddev = fit.coefficient_stddev,
                          .residual_rms_px = fit.residual_rms,
                          .max_abs_residual_px = fit.max_abs_residual,
                          .pairs = static_cast<int>(fit.residuals.size())};
}

RigRotation RotationFromFit(const RotationOffset& offset) {
  return RigRotation{.offset_degrees = offset.offset_degrees,
                     .standard_error_degrees = offset.standard_error_degrees,
                     .stddev_degrees = offset.stddev_degrees,
                     .arithmetic_mean_degrees = offset.arithmetic_mean_degrees,
                     .differences_degrees = offset.differences_degrees,
                     .pairs = static_cast<int>(offset.differences_degrees.size())};
}

RigHorizon HorizonFromMeasurement(const HorizonRadius& horizon, std::string image,
                                  const Eigen::Vector2d& centre_px) {
  return RigHorizon{.image = std::move(image),
                    .centre_px = centre_px,
                    .radius_px = horizon.radius_px,
                    .mean_abs_difference_px = horizon.mean_abs_difference_px,
                    .max_abs_difference_px = horizon.max_abs_difference_px,
                    .error_percent = horizon.error_percent,
                    .azimuths = horizon.azimuths,
                    .measured = static_cast<int>(horizon.radii_px.size())};
}

}  // namespace omnilrf::calibration
