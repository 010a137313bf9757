#include "models/world/walkers.h"

#include <algorithm>
#include <cmath>

#include "models/core/error.h"

namespace omnilrf::world {
namespace {

constexpr double kWalkerHeightMeters = 1.7;

}  // namespace

void Walker::Validate() const {
  if (waypoints_meters.size() < 2) {
    throw core::InvalidInput("Walker: needs >= 2 waypoints, has " +
                             std::to_string(waypoints_meters.size()));
  }
  for (const Eigen::Vector2d& p : waypoints_meters) {
    if (!p.allFinite()) throw core::InvalidInput("Walker: waypoint is not finite");
  }
  if (!(speed_meters_per_second > 0.0) || !std::isfinite(speed_meters_per_second)) {
    throw core::InvalidInput("Walker: speed_meters_per_second = " +
                             std::to_string(speed_meters_per_second) + "; must be > 0");
  }
  if (!(radius_meters > 0.0) || !std::isfinite(radius_meters)) {
    throw core::InvalidInput("Walker: radius_meters = " + std::to_string(radius_meters) +
                             "; must be > 0");
  }
  if (!std::isfinite(start_time_seconds)) {
    throw core::InvalidInput("Walker: start_time_seconds is not finite");
  }
}

std::optional<Eigen::Vector2d> Walker::PositionAt(double time_seconds) const {
  if (time_seconds < start_time_seconds || waypoints_meters.size() < 2) return std::nullopt;
  double distance = (time_seconds - start_time_seconds) * speed_meters_per_second;
  for (size_t k = 1; k < waypoints_meters.size(); ++k) {
    const Eigen::Vector2d leg = waypoints_meters[k] - waypoints_meters[k - 1];
    const double length = leg.norm();
    if (distance <= length) {
      return length > 0.0 ? Eigen::Vector2d(waypoints_meters[k - 1] + leg * (distance / length))
                          : waypoints_meters[k];
    }
    distance -= length;
  }
  return std::nullopt;
}

WalkersInScene::WalkersInScene(const sensors::RayTracer& base, std::span<const Walker> walkers,
                               double time_seconds)
    : base_(base) {
  for (const Walker& walker : walkers) {
    walker.Validate();
    if (const auto center = walker.PositionAt(time_seconds)) {
      circles_.emplace_back(*center, walker.radius_meters);
      optics_.push_back(walker.optics);
    }
  }
}

void WalkersInScene::TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                              double height_meters, double max_range_meters,
                              std::vector<sensors::SurfaceHit>* hits) const {
  base_.TraceRay(origin, direction, height_meters, max_range_meters, hits);
  if (height_meters < 0.0 || height_meters > kWalkerHeightMeters) return;
  bool added = false;
  for (size_t k = 0; k < circles_.size(); ++k) {
    const auto& [center, radius] = circles_[k];
    // |o + t d − c|² = r² with |d| = 1.
    const Eigen::Vector2d oc = origin - center;
    const double b = oc.dot(direction);
    const double c = oc.squaredNorm() - radius * radius;
    const double discriminant = b * b - c;
    if (discriminant < 0.0) continue;
    const double root = std::sqrt(discriminant);
    // From outside the entry point; from inside the exit point.
    const double t = c > 0.0 ? -b - root : -b + root;
    if (t < 0.0 || t > max_range_meters) continue;
    const Eigen::Vector2d normal = (origin + t * direction - center) / radius;
    const double cos_incidence = std::min(1.0, std::abs(normal.dot(direction)));
    hits->push_back({.distance_meters = t,
                     .incidence_radians = std::acos(cos_incidence),
                     .surface_id = kWalkerSurfaceIdBase + static_cast<int>(k),
                     .optics = optics_[k]});
    added = true;
  }
  if (added) {
    std::sort(hits->begin(), hits->end(),
              [](const sensors::SurfaceHit& a, const sensors::SurfaceHit& b) {
                return a.distance_meters < b.distance_meters;
              });
  }
}

std::vector<bool> WalkerBeamMask(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                                 std::span<const Walker> walkers, double tolerance_meters) {
  std::vector<bool> mask(scan.size(), false);
  std::vector<std::pair<Eigen::Vector2d, double>> present;
  for (const Walker& walker : walkers) {
    if (const auto center = walker.PositionAt(scan.time)) {
      present.emplace_back(*center, walker.radius_meters + tolerance_meters);
    }
  }
  if (present.empty()) return mask;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i)) continue;
    const Eigen::Vector2d p = sensor_pose.TransformPoint(scan.Point(i));
    for (const auto& [center, reach] : present) {
      if ((p - center).norm() <= reach) {
        mask[i] = true;
        break;
      }
    }
  }
  return mask;
}

}  // namespace omnilrf::world
