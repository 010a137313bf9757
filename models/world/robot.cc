#include "models/world/robot.h"

#include <cmath>
#include <sstream>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::world {
namespace {

template <typename T>
[[noreturn]] void Fail(const char* field, T value, const char* rule) {
  std::ostringstream message;
  message << field << " = " << value << "; must be " << rule;
  throw core::InvalidOptions(message.str());
}

void RequirePositive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) Fail(field, value, "finite and > 0");
}

void RequireNonNegative(const char* field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) Fail(field, value, "finite and >= 0");
}

}  // namespace

void DifferentialDriveGeometry::Validate() const {
  RequirePositive("DifferentialDriveGeometry::wheel_radius_meters", wheel_radius_meters);
  RequirePositive("DifferentialDriveGeometry::wheel_base_meters", wheel_base_meters);
}

// Measured with the table-5.7 / table-5.8 paths (scans every 0.15 s, seeds 100..115, odometry
// alone): Encoder mean error 0.077 ± 0.017 m on the circle (thesis 0.0788) and 0.385 ± 0.023 m
// on the square (thesis 0.3814), ± being the spread over seeds. The square's error comes mostly
// from the skid of its four point turns (≈ 13° of heading over-reported in 360°); on the circle
// the skid weight is only b/2R / (1 + b/2R) ≈ 0.19, partly offset by a slightly short effective
// wheel base, and the unequal wheel radii bend both paths.
OdometryErrorOptions OdometryErrorOptions::Pioneer3DxMingDa4F() {
  return {.left_wheel_radius_scale = 1.002,
          .right_wheel_radius_scale = 0.998,
          .wheel_base_scale = 0.993,
          .turn_skid_fraction = 0.145,
          .turn_skid_fraction_sigma = 0.01,
          .wheel_slip_sigma_per_sqrt_meter = 0.003,
          .heading_slip_sigma_per_sqrt_radian = 0.01};
}

OdometryErrorOptions OdometryErrorOptions::SlipperyFloor() {
  OdometryErrorOptions errors = Pioneer3DxMingDa4F();
  errors.wheel_base_scale = 0.97;
  errors.wheel_slip_sigma_per_sqrt_meter = 0.01;
  errors.heading_slip_sigma_per_sqrt_radian = 0.03;
  return errors;
}

void OdometryErrorOptions::Validate() const {
  RequirePositive("OdometryErrorOptions::left_wheel_radius_scale", left_wheel_radius_scale);
  RequirePositive("OdometryErrorOptions::right_wheel_radius_scale", right_wheel_radius_scale);
  RequirePositive("OdometryErrorOptions::wheel_base_scale", wheel_base_scale);
  if (!(turn_skid_fraction > -1.0 && turn_skid_fraction < 1.0)) {
    Fail("OdometryErrorOptions::turn_skid_fraction", turn_skid_fraction, "in (-1, 1)");
  }
  RequireNonNegative("OdometryErrorOptions::turn_skid_fraction_sigma", turn_skid_fraction_sigma);
  RequireNonNegative("OdometryErrorOptions::wheel_slip_sigma_per_sqrt_meter",
                     wheel_slip_sigma_per_sqrt_meter);
  RequireNonNegative("OdometryErrorOptions::heading_slip_sigma_per_sqrt_radian",
                     heading_slip_sigma_per_sqrt_radian);
}

WheelOdometry::WheelOdometry(const DifferentialDriveGeometry& geometry,
                             const OdometryErrorOptions& errors, const core::Pose2& start,
                             std::uint64_t seed)
    : geometry_(geometry), errors_(errors), pose_(start), rng_(seed) {
  geometry_.Validate();
  errors_.Validate();
  turn_skid_fraction_ =
      errors_.turn_skid_fraction + errors_.turn_skid_fraction_sigma * rng_.Normal();
}

const core::Pose2& WheelOdometry::Step(const core::Pose2& truth_from, const core::Pose2& truth_to) {
  const core::Pose2 delta = core::Pose2::Between(truth_from, truth_to);
  const double turn = delta.theta();
  // Arc length of the step from its chord (exact for a circular arc).
  const double chord = std::hypot(delta.x(), delta.y());
  const double half = 0.5 * turn;
  const double arc_factor = std::abs(half) > 1e-9 ? half / std::sin(half) : 1.0;
  const double forward = std::copysign(chord * arc_factor, delta.x() == 0.0 ? 1.0 : delta.x());

  // True wheel travel on the ground, with the real wheel base.
  const double real_base = geometry_.wheel_base_meters * errors_.wheel_base_scale;
  double turning = 0.5 * turn * real_base;
  // Skid of counter-rotating wheels: the encoders see more turning than the ground did.
  const double scrub = std::abs(forward) + std::abs(turning);
  if (scrub > 0.0) turning *= 1.0 + turn_skid_fraction_ * std::abs(turning) / scrub;
  double left = forward - turning;
  double right = forward + turning;
  // Random slip per wheel, then the systematic radius error as the encoder reports it.
  const double slip = errors_.wheel_slip_sigma_per_sqrt_meter;
  if (slip > 0.0) {
    left += slip * std::sqrt(std::abs(left)) * rng_.Normal();
    right += slip * std::sqrt(std::abs(right)) * rng_.Normal();
  }
  left /= errors_.left_wheel_radius_scale;
  right /= errors_.right_wheel_radius_scale;

  // Odometry with the nominal geometry, integrated along the arc.
  const double ds = 0.5 * (left + right);
  double dtheta = (right - left) / geometry_.wheel_base_meters;
  const double heading_slip = errors_.heading_slip_sigma_per_sqrt_radian;
  if (heading_slip > 0.0) dtheta += heading_slip * std::sqrt(std::abs(turn)) * rng_.Normal();
  // Exact arc integration: the chord 2R sin(Δθ/2) along the mid heading.
  const double mid = pose_.theta() + 0.5 * dtheta;
  const double step = std::abs(dtheta) > 1e-12 ? ds * std::sin(0.5 * dtheta) / (0.5 * dtheta) : ds;
  pose_ = core::Pose2(pose_.x() + step * std::cos(mid), pose_.y() + step * std::sin(mid),
                      pose_.theta() + dtheta);
  return pose_;
}

}  // namespace omnilrf::world
