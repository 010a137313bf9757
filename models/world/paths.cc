#include "models/world/paths.h"

#include <cmath>
#include <sstream>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::world {
namespace {

void RequirePositive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream message;
    message << "ScenarioPathOptions::" << field << " = " << value << "; must be finite and > 0";
    throw core::InvalidOptions(message.str());
  }
}

// Piecewise motion: a segment drives straight, turns in place, or follows an arc.
struct Segment {
  double duration_seconds;
  double speed;      // m/s
  double turn_rate;  // rad/s
};

core::Pose2 Advance(const core::Pose2& pose, double speed, double turn_rate, double dt) {
  const double dtheta = turn_rate * dt;
  const double ds = speed * dt;
  const double mid = pose.theta() + 0.5 * dtheta;
  // Exact arc: chord length 2R sin(dθ/2) along the mid heading.
  const double chord = std::abs(dtheta) > 1e-12 ? ds * std::sin(0.5 * dtheta) / (0.5 * dtheta) : ds;
  return core::Pose2(pose.x() + chord * std::cos(mid), pose.y() + chord * std::sin(mid),
                     pose.theta() + dtheta);
}

}  // namespace

std::string_view ToString(ScenarioPathKind kind) {
  switch (kind) {
    case ScenarioPathKind::kStraight:
      return "straight";
    case ScenarioPathKind::kCircle:
      return "circle";
    case ScenarioPathKind::kSquare:
      return "square";
  }
  return "?";
}

ScenarioPathKind ScenarioPathKindFromString(std::string_view name) {
  for (ScenarioPathKind kind :
       {ScenarioPathKind::kStraight, ScenarioPathKind::kCircle, ScenarioPathKind::kSquare}) {
    if (ToString(kind) == name) return kind;
  }
  throw core::InvalidInput("unknown path '" + std::string(name) +
                           "'; known: straight, circle, square");
}

void ScenarioPathOptions::Validate() const {
  if (!std::isfinite(start_x_meters) || !std::isfinite(start_y_meters)) {
    throw core::InvalidOptions("ScenarioPathOptions::start_x_meters/start_y_meters must be finite");
  }
  RequirePositive("speed_meters_per_second", speed_meters_per_second);
  RequirePositive("turn_rate_radians_per_second", turn_rate_radians_per_second);
  RequirePositive("straight_length_meters", straight_length_meters);
  RequirePositive("circle_radius_meters", circle_radius_meters);
  RequirePositive("square_side_meters", square_side_meters);
  RequirePositive("sample_period_seconds", sample_period_seconds);
  if (laps < 1) {
    throw core::InvalidOptions("ScenarioPathOptions::laps = " + std::to_string(laps) +
                               "; must be >= 1");
  }
}

std::vector<PathSample> MakeScenarioPath(ScenarioPathKind kind,
                                         const ScenarioPathOptions& options) {
  options.Validate();
  const double v = options.speed_meters_per_second;
  const double w = options.turn_rate_radians_per_second;
  std::vector<Segment> segments;
  switch (kind) {
    case ScenarioPathKind::kStraight:
      segments.push_back({options.straight_length_meters / v, v, 0.0});
      break;
    case ScenarioPathKind::kCircle: {
      const double radius = options.circle_radius_meters;
      segments.push_back({options.laps * 2.0 * core::kPi * radius / v, v, v / radius});
      break;
    }
    case ScenarioPathKind::kSquare:
      for (int side = 0; side < 4 * options.laps; ++side) {
        segments.push_back({options.square_side_meters / v, v, 0.0});
        segments.push_back({0.5 * core::kPi / w, 0.0, w});
      }
      break;
  }
  const double dt = options.sample_period_seconds;
  std::vector<PathSample> path;
  core::Pose2 pose(options.start_x_meters, options.start_y_meters, 0.0);
  double time = 0.0;
  path.push_back({time, pose});
  for (const Segment& segment : segments) {
    double remaining = segment.duration_seconds;
    while (remaining > 1e-9) {
      const double step = std::min(dt, remaining);
      pose = Advance(pose, segment.speed, segment.turn_rate, step);
      time += step;
      remaining -= step;
      // Merge a sliver shorter than a tenth of a period into the previous sample.
      if (step < 0.1 * dt && path.size() > 1) {
        path.back() = {time, pose};
      } else {
        path.push_back({time, pose});
      }
    }
  }
  return path;
}

}  // namespace omnilrf::world
