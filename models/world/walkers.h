// Pedestrians for the LRF: each walker is a vertical circle of radius ~0.2 m (a torso at the
// scan height of 0.9 m) walking a polyline at constant speed. WalkersInScene decorates any
// sensors::RayTracer (usually a Scene) with the walkers' circles at one instant, so the LRF
// simulator sees them without the scene being copied or edited (thesis §3.3.2 and §5.3.3: the
// pedestrians of Figs. 5.23/5.24 that the dynamic map must tell from static structure).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/ray_tracer.h"

namespace omnilrf::world {

struct Walker {
  // The polyline walked, world frame, >= 2 points.
  std::vector<Eigen::Vector2d> waypoints_meters;
  // 1.0 m/s: a relaxed indoor walking pace (1.2–1.4 m/s outdoors).
  double speed_meters_per_second = 1.0;
  // The walker appears at the first waypoint at this time and disappears at the last one.
  double start_time_seconds = 0.0;
  // A torso at 0.9 m seen from the side: ~0.4 m across.
  double radius_meters = 0.2;
  // Clothing: dark fabric, still well above the LMS-100's detection threshold at 10 m.
  sensors::SurfaceOptics optics{.diffuse_reflectance = 0.3};

  // The centre at `time_seconds`, or nullopt before the start or after the end of the walk.
  std::optional<Eigen::Vector2d> PositionAt(double time_seconds) const;
  // Throws core::InvalidInput naming the problem (fewer than 2 waypoints, non-positive speed or
  // radius, non-finite numbers).
  void Validate() const;
};

// `base` with the walkers' circles at `time_seconds` (walkers span the floor to 1.7 m). Holds
// references: `base` and `walkers` must outlive it. Thread-safe like `base`.
class WalkersInScene final : public sensors::RayTracer {
 public:
  WalkersInScene(const sensors::RayTracer& base, std::span<const Walker> walkers,
                 double time_seconds);
  void TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                double height_meters, double max_range_meters,
                std::vector<sensors::SurfaceHit>* hits) const override;
  // Centres and radii of the walkers present at this instant.
  const std::vector<std::pair<Eigen::Vector2d, double>>& circles() const { return circles_; }

  // Surface ids of walkers start here (scene ids are far below).
  static constexpr int kWalkerSurfaceIdBase = 1 << 28;

 private:
  const sensors::RayTracer& base_;
  std::vector<std::pair<Eigen::Vector2d, double>> circles_;
  std::vector<sensors::SurfaceOptics> optics_;
};

// Per beam of `scan` taken at `sensor_pose`: true when its end point lies on a walker present at
// the scan's time (within the walker's radius + `tolerance_meters` of its centre). The truth mask
// that stands in for the pedestrian detector (thesis §4.3.4).
std::vector<bool> WalkerBeamMask(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                                 std::span<const Walker> walkers, double tolerance_meters = 0.1);

}  // namespace omnilrf::world
