#include "calibration/rotation_offset.h"

#include <cmath>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::calibration {

double WrapDegrees(double degrees) {
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped <= -180.0) wrapped += 360.0;
  if (wrapped > 180.0) wrapped -= 360.0;
  return wrapped;
}

RotationOffset FitRotationOffset(std::span<const AnglePair> pairs) {
  if (pairs.empty()) throw core::InvalidInput("FitRotationOffset: no angle pairs");
  RotationOffset result;
  double sum_cos = 0.0, sum_sin = 0.0, sum = 0.0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!std::isfinite(pairs[i].lrf_degrees) || !std::isfinite(pairs[i].camera_degrees)) {
      throw core::InvalidInput("FitRotationOffset: pair " + std::to_string(i) + " is not finite");
    }
    const double d = WrapDegrees(pairs[i].lrf_degrees - pairs[i].camera_degrees);
    result.differences_degrees.push_back(d);
    sum_cos += std::cos(core::DegreesToRadians(d));
    sum_sin += std::sin(core::DegreesToRadians(d));
    sum += d;
  }
  const double n = static_cast<double>(pairs.size());
  const double resultant = std::hypot(sum_cos, sum_sin) / n;
  if (!(resultant > 1e-9)) {
    throw core::InvalidInput("FitRotationOffset: the differences cancel out (no mean direction)");
  }
  result.offset_degrees = WrapDegrees(core::RadiansToDegrees(std::atan2(sum_sin, sum_cos)));
  result.arithmetic_mean_degrees = sum / n;
  // Circular standard deviation sqrt(−2 ln R̄) (Mardia & Jupp 2000, Eq. 2.3.11).
  result.stddev_degrees =
      core::RadiansToDegrees(std::sqrt(std::max(0.0, -2.0 * std::log(std::min(1.0, resultant)))));
  result.standard_error_degrees = result.stddev_degrees / std::sqrt(n);
  for (double d : result.differences_degrees) {
    result.residuals_degrees.push_back(WrapDegrees(d - result.offset_degrees));
  }
  return result;
}

}  // namespace omnilrf::calibration
