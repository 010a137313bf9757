#include "models/world/walkers.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "models/core/error.h"

namespace omnilrf::world {
void WalkerBody::Validate() const {
  const auto fail = [](const char* field, double value, const char* rule) {
    throw core::InvalidInput(std::string("WalkerBody::") + field + " = " + std::to_string(value) +
                             "; " + rule);
  };
  const auto positive = [&](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) fail(field, value, "must be finite and > 0");
  };
  positive("stride_length_meters", stride_length_meters);
  positive("hip_height_meters", hip_height_meters);
  positive("head_radius_meters", head_radius_meters);
  positive("leg_radius_meters", leg_radius_meters);
  positive("hip_half_width_meters", hip_half_width_meters);
  positive("arm_radius_meters", arm_radius_meters);
  positive("hand_length_meters", hand_length_meters);
  if (!(shoulder_height_meters > hip_height_meters)) {
    fail("shoulder_height_meters", shoulder_height_meters, "must exceed hip_height_meters");
  }
  if (!(head_top_meters > shoulder_height_meters) || !std::isfinite(head_top_meters)) {
    fail("head_top_meters", head_top_meters, "must exceed shoulder_height_meters");
  }
  if (!(arm_length_meters > hand_length_meters && arm_length_meters < shoulder_height_meters)) {
    fail("arm_length_meters", arm_length_meters,
         "must lie between hand_length_meters and shoulder_height_meters");
  }
  if (!(foot_swing_meters >= 0.0 && foot_swing_meters < hip_height_meters)) {
    fail("foot_swing_meters", foot_swing_meters, "must be in [0, hip_height_meters)");
  }
  if (!(hand_swing_meters >= 0.0 && hand_swing_meters < arm_length_meters)) {
    fail("hand_swing_meters", hand_swing_meters, "must be in [0, arm_length_meters)");
  }
  if (leg_segments < 1 || leg_segments > 16) fail("leg_segments", leg_segments, "must be 1..16");
  if (arm_segments < 2 || arm_segments > 16) fail("arm_segments", arm_segments, "must be 2..16");
}

std::vector<BodyPart> BodyParts(const WalkerPose& pose, const WalkerBody& body,
                                double torso_half_width) {
  const Eigen::Vector2d forward(std::cos(pose.heading_radians), std::sin(pose.heading_radians));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const double swing = std::sin(pose.gait_phase_radians) * pose.gait_amplitude;
  std::vector<BodyPart> parts;
  parts.reserve(2 * (body.leg_segments + 1 + body.arm_segments) + 3);
  // Legs: pendulums from the hips; the left foot is ahead when sin(phase) > 0.
  constexpr double kShoeTopMeters = 0.08;
  for (const double side : {1.0, -1.0}) {
    const double foot = side * swing * body.foot_swing_meters;
    const auto at = [&](double z) {
      return Eigen::Vector2d(pose.position + side * body.hip_half_width_meters * left +
                             forward * foot * (body.hip_height_meters - z) /
                                 body.hip_height_meters);
    };
    parts.push_back({BodyPartKind::kShoe, at(0.5 * kShoeTopMeters), body.leg_radius_meters + 0.01,
                     0.0, kShoeTopMeters});
    const double step = (body.hip_height_meters - kShoeTopMeters) / body.leg_segments;
    for (int s = 0; s < body.leg_segments; ++s) {
      const double bottom = kShoeTopMeters + s * step;
      parts.push_back({BodyPartKind::kLeg, at(bottom + 0.5 * step), body.leg_radius_meters, bottom,
                       bottom + step});
    }
  }
  // Torso: two overlapping cylinders side by side (a flattened body ~0.22 m deep).
  const double torso_radius = std::min(0.11, torso_half_width);
  for (const double side : {1.0, -1.0}) {
    parts.push_back({BodyPartKind::kTorso,
                     pose.position + side * (torso_half_width - torso_radius) * left, torso_radius,
                     body.hip_height_meters - 0.1, body.shoulder_height_meters});
  }
  // Arms: pendulums from the shoulders, swinging opposite to the leg of their side.
  const double hand_bottom = body.shoulder_height_meters - body.arm_length_meters;
  for (const double side : {1.0, -1.0}) {
    const double hand = -side * swing * body.hand_swing_meters;
    const auto at = [&](double z) {
      return Eigen::Vector2d(
          pose.position + side * (torso_half_width + body.arm_radius_meters) * left +
          forward * hand * (body.shoulder_height_meters - z) / body.arm_length_meters);
    };
    parts.push_back({BodyPartKind::kHand, at(hand_bottom + 0.5 * body.hand_length_meters),
                     body.arm_radius_meters, hand_bottom, hand_bottom + body.hand_length_meters});
    const double arm_bottom = hand_bottom + body.hand_length_meters;
    const double step = (body.shoulder_height_meters - arm_bottom) / (body.arm_segments - 1);
    for (int s = 0; s + 1 < body.arm_segments; ++s) {
      const double bottom = arm_bottom + s * step;
      parts.push_back({BodyPartKind::kArm, at(bottom + 0.5 * step), body.arm_radius_meters, bottom,
                       bottom + step});
    }
  }
  parts.push_back({BodyPartKind::kHead, pose.position, body.head_radius_meters,
                   body.shoulder_height_meters, body.head_top_meters});
  return parts;
}

Walker Walker::Still(const WalkerPose& pose) {
  Walker walker;
  walker.waypoints_meters = {pose.position, pose.position + Eigen::Vector2d(1e-4, 0.0)};
  walker.still = pose;
  return walker;
}

double Walker::ReachMeters() const {
  const double legs = std::hypot(body.hip_half_width_meters, body.foot_swing_meters) +
                      body.leg_radius_meters + 0.01;
  const double arms = std::hypot(radius_meters + body.arm_radius_meters, body.hand_swing_meters) +
                      body.arm_radius_meters;
  return std::max({radius_meters, legs, arms, body.head_radius_meters});
}

std::optional<double> Walker::SurfaceDistance(double time_seconds, const Eigen::Vector2d& point,
                                              double height_meters,
                                              std::span<const BodyPartKind> kinds) const {
  const auto pose = PoseAt(time_seconds);
  if (!pose) return std::nullopt;
  std::optional<double> nearest;
  for (const BodyPart& part : BodyParts(*pose, body, radius_meters)) {
    if (height_meters < part.bottom_meters || height_meters > part.top_meters) continue;
    if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), part.kind) == kinds.end()) {
      continue;
    }
    const double d = std::max(0.0, (point - part.center_meters).norm() - part.radius_meters);
    if (!nearest || d < *nearest) nearest = d;
  }
  return nearest;
}

void Walker::Validate() const {
  body.Validate();
  if (still) {
    if (!still->position.allFinite() || !std::isfinite(still->heading_radians) ||
        !std::isfinite(still->gait_phase_radians) ||
        !(still->gait_amplitude >= 0.0 && still->gait_amplitude <= 1.0)) {
      throw core::InvalidInput(
          "Walker: still pose needs a finite position, heading and phase and an amplitude in "
          "[0, 1]");
    }
  }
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
  if (!std::isfinite(start_time_seconds) || !std::isfinite(gait_phase_offset_radians)) {
    throw core::InvalidInput(
        "Walker: start_time_seconds or gait_phase_offset_radians is not finite");
  }
}

std::optional<Eigen::Vector2d> Walker::PositionAt(double time_seconds) const {
  const auto pose = PoseAt(time_seconds);
  if (!pose) return std::nullopt;
  return pose->position;
}

std::optional<WalkerPose> Walker::PoseAt(double time_seconds) const {
  if (still) return *still;
  if (time_seconds < start_time_seconds || waypoints_meters.size() < 2) return std::nullopt;
  const double walked = (time_seconds - start_time_seconds) * speed_meters_per_second;
  const double phase =
      gait_phase_offset_radians + 2.0 * std::numbers::pi * walked / body.stride_length_meters;
  double distance = walked;
  double heading = 0.0;
  for (size_t k = 1; k < waypoints_meters.size(); ++k) {
    const Eigen::Vector2d leg = waypoints_meters[k] - waypoints_meters[k - 1];
    const double length = leg.norm();
    if (length > 0.0) heading = std::atan2(leg.y(), leg.x());
    if (distance <= length) {
      const Eigen::Vector2d at =
          length > 0.0 ? Eigen::Vector2d(waypoints_meters[k - 1] + leg * (distance / length))
                       : waypoints_meters[k];
      return WalkerPose{.position = at,
                        .heading_radians = heading,
                        .gait_phase_radians = phase,
                        .gait_amplitude = 1.0};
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
    if (const auto pose = walker.PoseAt(time_seconds)) {
      circles_.emplace_back(pose->position, walker.ReachMeters());
      parts_.push_back(BodyParts(*pose, walker.body, walker.radius_meters));
      optics_.push_back(walker.optics);
    }
  }
}

void WalkersInScene::TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                              double height_meters, double max_range_meters,
                              std::vector<sensors::SurfaceHit>* hits) const {
  base_.TraceRay(origin, direction, height_meters, max_range_meters, hits);
  bool added = false;
  // |o + t d − c|² = r² with |d| = 1: the nearest t >= 0 (from inside, the exit), if any.
  const auto cross = [&](const Eigen::Vector2d& center, double radius) -> std::optional<double> {
    const Eigen::Vector2d oc = origin - center;
    const double b = oc.dot(direction);
    const double c = oc.squaredNorm() - radius * radius;
    const double discriminant = b * b - c;
    if (discriminant < 0.0) return std::nullopt;
    const double root = std::sqrt(discriminant);
    const double t = c > 0.0 ? -b - root : -b + root;
    if (t < 0.0 || t > max_range_meters) return std::nullopt;
    return t;
  };
  for (size_t k = 0; k < circles_.size(); ++k) {
    if (!cross(circles_[k].first, circles_[k].second)) continue;
    // The walker's first surface at this height (one return per walker: the LRF's beam ends on
    // the nearest limb; a part behind it on the same walker is hidden).
    double best = max_range_meters + 1.0;
    Eigen::Vector2d normal = Eigen::Vector2d::Zero();
    for (const BodyPart& part : parts_[k]) {
      if (height_meters < part.bottom_meters || height_meters > part.top_meters) continue;
      const auto t = cross(part.center_meters, part.radius_meters);
      if (!t || *t >= best) continue;
      best = *t;
      normal = (origin + *t * direction - part.center_meters) / part.radius_meters;
    }
    if (best > max_range_meters) continue;
    const double cos_incidence = std::min(1.0, std::abs(normal.dot(direction)));
    hits->push_back({.distance_meters = best,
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
                                 std::span<const Walker> walkers, double tolerance_meters,
                                 double height_meters) {
  std::vector<bool> mask(scan.size(), false);
  std::vector<const Walker*> present;
  for (const Walker& walker : walkers) {
    if (walker.PositionAt(scan.time)) present.push_back(&walker);
  }
  if (present.empty()) return mask;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i)) continue;
    const Eigen::Vector2d p = sensor_pose.TransformPoint(scan.Point(i));
    for (const Walker* walker : present) {
      const auto d = walker->SurfaceDistance(scan.time, p, height_meters);
      if (d && *d <= tolerance_meters) {
        mask[i] = true;
        break;
      }
    }
  }
  return mask;
}

}  // namespace omnilrf::world
