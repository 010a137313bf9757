#include "models/sensors/laser_scan.h"

#include <cmath>

namespace omnilrf::sensors {

bool LaserScan::IsValid(size_t i) const {
  const double r = ranges[i];
  return std::isfinite(r) && r >= range_min && r <= range_max;
}

size_t LaserScan::ValidCount() const {
  size_t n = 0;
  for (size_t i = 0; i < ranges.size(); ++i) n += IsValid(i) ? 1 : 0;
  return n;
}

Eigen::Vector2d LaserScan::Point(size_t i) const {
  const double a = BeamAngle(i);
  return {ranges[i] * std::cos(a), ranges[i] * std::sin(a)};
}

std::vector<Eigen::Vector2d> LaserScan::ToPoints() const {
  std::vector<Eigen::Vector2d> points;
  points.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (IsValid(i)) points.push_back(Point(i));
  }
  return points;
}

}  // namespace omnilrf::sensors
