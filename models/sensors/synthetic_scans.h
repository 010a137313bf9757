// Analytic 2D worlds for solver tests and benchmarks: walls as segments, scans by exact ray
// casting (no noise unless asked). Independent of models/world and of the LRF simulator's
// physics, so solver tests and benchmarks depend on neither.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "models/core/pose2.h"
#include "models/core/rng.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::sensors::synthetic {

struct Segment {
  Eigen::Vector2d a, b;
};

// A closed polygon's edges.
inline std::vector<Segment> Polygon(const std::vector<Eigen::Vector2d>& corners) {
  std::vector<Segment> walls;
  for (size_t k = 0; k < corners.size(); ++k) {
    walls.push_back({corners[k], corners[(k + 1) % corners.size()]});
  }
  return walls;
}

// An L-shaped 10 m × 8 m room with a pillar and a cabinet: no symmetry, so the match is unique.
inline std::vector<Segment> LRoom() {
  std::vector<Segment> walls = Polygon({{-3, -3}, {7, -3}, {7, 1}, {2, 1}, {2, 5}, {-3, 5}});
  for (const Segment& s : Polygon({{3.5, -1.2}, {4.1, -1.2}, {4.1, -0.6}, {3.5, -0.6}})) {
    walls.push_back(s);
  }
  for (const Segment& s : Polygon({{-2.6, 2.0}, {-2.0, 2.0}, {-2.0, 3.6}, {-2.6, 3.6}})) {
    walls.push_back(s);
  }
  return walls;
}

// A featureless corridor 2 m wide and 200 m long: nothing constrains motion along x.
inline std::vector<Segment> Corridor() { return {{{-100, -1}, {100, -1}}, {{-100, 1}, {100, 1}}}; }

struct ScanSpec {
  int beams = 181;
  double angle_min = -std::numbers::pi / 2;
  double angle_increment = std::numbers::pi / 180;
  double range_max = 20.0;
  double noise_stddev = 0.0;
};

// The scan seen from `sensor_pose` (world frame), ranges to the nearest wall along each beam.
inline sensors::LaserScan CastScan(const std::vector<Segment>& walls,
                                   const core::Pose2& sensor_pose, const ScanSpec& spec = {},
                                   std::uint64_t seed = 1) {
  core::Rng rng(seed);
  sensors::LaserScan scan;
  scan.angle_min = spec.angle_min;
  scan.angle_increment = spec.angle_increment;
  scan.range_min = 0.02;
  scan.range_max = spec.range_max;
  for (int i = 0; i < spec.beams; ++i) {
    const double angle = sensor_pose.theta() + spec.angle_min + i * spec.angle_increment;
    const Eigen::Vector2d o = sensor_pose.translation();
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double denom = d.x() * e.y() - d.y() * e.x();
      if (std::abs(denom) < 1e-12) continue;
      const Eigen::Vector2d ao = w.a - o;
      const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
      const double u = (ao.x() * d.y() - ao.y() * d.x()) / denom;
      if (t > 1e-9 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    if (best > spec.range_max) best = std::numeric_limits<double>::infinity();
    if (std::isfinite(best) && spec.noise_stddev > 0.0) best += rng.Normal(0.0, spec.noise_stddev);
    scan.ranges.push_back(best);
  }
  return scan;
}

// A reference scan from `reference_pose` and a source scan from reference_pose * relative:
// a matcher should return `relative`.
struct ScanPair {
  std::vector<Eigen::Vector2d> reference;
  std::vector<Eigen::Vector2d> source;
  core::Pose2 truth;
};
inline ScanPair MakePair(const std::vector<Segment>& walls, const core::Pose2& reference_pose,
                         const core::Pose2& relative, const ScanSpec& spec = {}) {
  ScanPair pair;
  pair.reference = CastScan(walls, reference_pose, spec, 1).ToPoints();
  pair.source = CastScan(walls, reference_pose * relative, spec, 2).ToPoints();
  pair.truth = relative;
  return pair;
}

}  // namespace omnilrf::sensors::synthetic
