// Differential-drive robot and its wheel odometry, with the error sources of real encoders
// (thesis §3.2 and §5.3–5.4: the Pioneer 3-DX whose slipping encoders PSO scan matching corrects).
//
// Kinematics: a motion increment of the robot centre (Δs along the heading, Δθ) moves the
// wheels by d_l = Δs − Δθ·b/2 and d_r = Δs + Δθ·b/2 (b the wheel base); odometry inverts this
// with its *nominal* geometry, Δs = (d_l + d_r)/2, Δθ = (d_r − d_l)/b, and integrates each
// step as an exact arc, its chord along the mid heading (Siegwart & Nourbakhsh 2004, §5.2.4).
//
// Error model (Borenstein & Feng 1996, "Measurement and correction of systematic odometry errors
// in mobile robots", IEEE T-RA 12(6): unequal wheel diameters E_d and an uncertain effective
// wheel base E_b are the dominant systematic errors; the random part follows the odometry motion
// model of Thrun, Burgard & Fox 2005, §5.4, whose variance grows with distance and rotation):
//  - wheel radius scales: a real radius r·k makes the encoder report d/k for a travel d;
//  - wheel base scale: the real effective base is b·k_b while odometry divides by b;
//  - turn skid: when the wheels counter-rotate they scrub and skid, so the encoders report more
//    turning travel than the ground saw. The reported turning part is (1 + f·w)·Δθ·b/2 with
//    w = |Δθ b/2| / (|Δs| + |Δθ b/2|): w = 1 for a point turn, ≈ b/2R on an arc of radius R, 0
//    straight; f = turn_skid_fraction (+ per-run jitter). This is what makes point turns (the
//    square path) far worse than arcs (the circle path) on the same floor;
//  - random slip per wheel: σ = k_d·√|d_wheel| per step, and a heading slip σ = k_θ·√|Δθ|.
// Both random terms scale with √(step), so the accumulated variance does not depend on the
// integration step.
//
// Deterministic for a given seed (core::Rng). Value types; an instance is not thread-safe.
#pragma once

#include <cstdint>

#include "models/core/pose2.h"
#include "models/core/rng.h"

namespace omnilrf::world {

struct DifferentialDriveGeometry {
  // Pioneer 3-DX: 195 mm diameter pneumatic wheels (Adept MobileRobots, P3-DX datasheet).
  double wheel_radius_meters = 0.0975;
  // Pioneer 3-DX: the wheel contact points are 33 cm apart (datasheet "swing radius" 26 cm
  // includes the body; 0.33 m is the track used in ARIA's kinematics).
  double wheel_base_meters = 0.33;
  static DifferentialDriveGeometry Pioneer3Dx() { return {}; }
  // Throws core::InvalidOptions("DifferentialDriveGeometry::wheel_base_meters = 0; must be > 0").
  void Validate() const;
};

struct OdometryErrorOptions {
  // Real left / right wheel radius over the nominal one (UMBmark E_d); 1 = perfect. Tyre
  // pressure and load make pneumatic wheels differ by a few tenths of a percent.
  double left_wheel_radius_scale = 1.0;
  double right_wheel_radius_scale = 1.0;
  // Real effective wheel base over the nominal one (UMBmark E_b); the contact patch of a wide
  // tyre makes it uncertain by ~1 %.
  double wheel_base_scale = 1.0;
  // Systematic skid of counter-rotating wheels, as a fraction of the turning travel at a point
  // turn (see the file comment); dimensionless. Carpet and a caster make it several percent.
  double turn_skid_fraction = 0.0;
  // Per-run standard deviation of turn_skid_fraction (the floor and the tyres differ per run).
  double turn_skid_fraction_sigma = 0.0;
  // Random slip of each wheel, σ = k·√|travel| per step; meters per √meter.
  double wheel_slip_sigma_per_sqrt_meter = 0.0;
  // Random heading slip, σ = k·√|Δθ| per step; radians per √radian.
  double heading_slip_sigma_per_sqrt_radian = 0.0;

  // Perfect odometry (the reported motion is the true motion).
  static OdometryErrorOptions None() { return {}; }
  // The Pioneer 3-DX on the Ming-Da 4F floor, set so that the simulated Encoder rows of thesis
  // Tables 5.7/5.8 land near 0.0788 m (circle) and 0.3814 m (square); see the .cc for the
  // measured values.
  static OdometryErrorOptions Pioneer3DxMingDa4F();
  // The same robot on a slippery floor nobody tuned on: the effective wheel base 3 % short and
  // three times the random slip (the check that one set of localiser defaults holds on odometry
  // that slips, in simulation and on the real logs' odometry, pipelines::WithSlippingOdometry).
  static OdometryErrorOptions SlipperyFloor();
  // Throws core::InvalidOptions naming the field, e.g.
  // "OdometryErrorOptions::wheel_base_scale = 0; must be > 0".
  void Validate() const;
};

// Integrates the wheel odometry of a robot whose true motion is given step by step.
class WheelOdometry {
 public:
  // `start` is the odometry frame's initial pose (usually the true start pose). The per-run
  // skid jitter is drawn here from `seed`.
  WheelOdometry(const DifferentialDriveGeometry& geometry, const OdometryErrorOptions& errors,
                const core::Pose2& start, std::uint64_t seed);

  // Advances by the true motion from `truth_from` to `truth_to` (consecutive poses of a
  // densely sampled path: the step is taken as one arc). Returns the new odometry pose.
  const core::Pose2& Step(const core::Pose2& truth_from, const core::Pose2& truth_to);

  const core::Pose2& pose() const { return pose_; }
  // The skid fraction drawn for this run.
  double turn_skid_fraction() const { return turn_skid_fraction_; }

 private:
  DifferentialDriveGeometry geometry_;
  OdometryErrorOptions errors_;
  core::Pose2 pose_;
  core::Rng rng_;
  double turn_skid_fraction_ = 0.0;
};

}  // namespace omnilrf::world
