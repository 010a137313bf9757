// The rig file's members from the calibration steps' results (rig.h): one conversion each.
#include <cmath>
#include <numbers>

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

RigDistancePixel DistancePixelFromCamera(const CentralCalibration& camera,
                                         double lrf_below_viewpoint_m, double min_m, double max_m,
                                         int degree, int samples) {
  if (!(min_m > 0.0 && max_m > min_m && std::isfinite(max_m)) || samples < degree + 1 ||
      !std::isfinite(lrf_below_viewpoint_m)) {
    throw core::InvalidInput(
        "DistancePixelFromCamera: need 0 < min_m < max_m, a finite LRF "
        "height and at least degree + 1 samples");
  }
  const auto model = MakeCentralModel(camera.model);
  const Eigen::Vector2d centre = camera.PrincipalPointPx();
  std::vector<double> distances, radii;
  constexpr int kAzimuths = 36;
  for (int k = 0; k < samples; ++k) {
    const double d = min_m + (max_m - min_m) * k / (samples - 1);
    double sum = 0.0;
    for (int j = 0; j < kAzimuths; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / kAzimuths;
      // The model's +z is the direction the principal point sees.
      Eigen::Vector2d pixel;
      if (!model->Project(
              camera.parameters,
              Eigen::Vector3d(d * std::cos(phi), d * std::sin(phi), lrf_below_viewpoint_m),
              &pixel)) {
        throw core::InvalidInput("DistancePixelFromCamera: the " + camera.model +
                                 " camera does not image the scan plane at " + std::to_string(d) +
                                 " m");
      }
      sum += (pixel - centre).norm();
    }
    distances.push_back(d);
    radii.push_back(sum / kAzimuths);
  }
  return DistancePixelFromFit(FitPolynomial(distances, radii, {.degree = degree}));
}

std::optional<MirrorShape> HyperbolicMirrorShapeFromXi(double xi) {
  if (!(xi > 0.0 && xi < 1.0)) return std::nullopt;
  // With t = a²/b²: c² = b²(1 + t), 4p² = a⁴/b² = b² t², so ξ² = (1 + t) / (1 + t + t²/4), i.e.
  // (ξ²/4) t² + (ξ² − 1) t + (ξ² − 1) = 0, whose positive root is t.
  const double q = 1.0 - xi * xi;
  const double t = (q + std::sqrt(q * q + xi * xi * q)) / (0.5 * xi * xi);
  return MirrorShape{.a_over_b = std::sqrt(t), .c_over_b = std::sqrt(1.0 + t)};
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
