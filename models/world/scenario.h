// A simulated localisation run (thesis §5.3–5.4): a Pioneer 3-DX drives a scenario path through
// a scene, its wheel odometry slips (robot.h), and its LMS-100 scans at a fixed period while
// walkers (optional) cross the scene. Each frame carries the true pose, the odometry pose, the
// scan and the walkers' truth mask, so any localiser can be scored against the truth with Eq.
// 5.5/5.6.
//
// The LRF sits at the robot centre facing forward (the thesis mounts the LMS-100 at 0.90 m on
// the P3-DX's top plate). Deterministic for a given seed: the odometry and the LRF use streams
// derived from it with core::DeriveSeed.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/lrf_simulator.h"
#include "models/sensors/lrf_spec.h"
#include "models/sensors/ray_tracer.h"
#include "models/world/paths.h"
#include "models/world/robot.h"
#include "models/world/walkers.h"

namespace omnilrf::world {

struct ScenarioOptions {
  ScenarioPathKind path = ScenarioPathKind::kCircle;
  ScenarioPathOptions path_options;
  DifferentialDriveGeometry geometry = DifferentialDriveGeometry::Pioneer3Dx();
  OdometryErrorOptions odometry = OdometryErrorOptions::Pioneer3DxMingDa4F();
  sensors::LrfSpec lrf = sensors::LrfSpec::Lms100();
  // One sub-ray per beam: mixed pixels matter little here and cost 5× the ray casting.
  sensors::LrfSimulatorOptions lrf_options{.sub_rays_per_beam = 1};
  // The thesis mounts the LMS-100 at 0.90 m.
  double sensor_height_meters = 0.9;
  // 0.15 s between scans of the moving robot (the thesis logs a scan every 0.1–0.2 s; the
  // LMS-100 itself runs at 50 Hz, far faster than needed).
  double scan_period_seconds = 0.15;
  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

struct ScenarioFrame {
  double time_seconds = 0.0;
  core::Pose2 truth;     // robot (= sensor) pose, world frame
  core::Pose2 odometry;  // wheel odometry, world frame (starts at the true start)
  sensors::LaserScan scan;
  std::vector<bool> walker_beams;  // per beam: the beam ends on a walker (truth mask)
};

struct ScenarioRun {
  std::vector<ScenarioFrame> frames;
  double odometry_turn_skid_fraction = 0.0;  // drawn for this run
};

// Drives the path, scanning at t = 0 and every scan_period_seconds after (on path samples).
ScenarioRun RunScenario(const sensors::RayTracer& scene, const ScenarioOptions& options,
                        std::uint64_t seed, std::span<const Walker> walkers = {});

// Eq. 5.5: m_i = |(x_i, y_i) − (x_truth, y_truth)| per pose. Sizes must match (InvalidInput).
std::vector<double> PositionErrors(std::span<const core::Pose2> estimate,
                                   std::span<const core::Pose2> truth);

struct ErrorSummary {
  double mean_meters = 0.0;
  // Population SD (divide by N). The thesis' Eq. 5.6 as printed lacks the square inside the sum
  // (√(Σ(m_i − m̄)/N), which is always 0); we use the standard √(Σ(m_i − m̄)²/N).
  double sd_meters = 0.0;
  double max_meters = 0.0;
};
ErrorSummary SummarizeErrors(std::span<const double> errors);

}  // namespace omnilrf::world
