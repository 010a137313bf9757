#include "models/sensors/segmentation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/core/error.h"

namespace omnilrf::sensors {
namespace {

LaserCluster MakeCluster(const LaserScan& scan, int first, int last) {
  LaserCluster c;
  c.first_beam = first;
  c.last_beam = last;
  for (int i = first; i <= last; ++i) {
    c.centroid += scan.Point(static_cast<size_t>(i));
    ++c.points;
  }
  c.centroid /= static_cast<double>(c.points);
  c.width_meters =
      (scan.Point(static_cast<size_t>(last)) - scan.Point(static_cast<size_t>(first))).norm();
  c.range_meters = c.centroid.norm();
  return c;
}

}  // namespace

void SegmentationOptions::Validate() const { core::CheckRules(*this, "segmentation"); }

double BreakPointThreshold(double r_i, double r_next, double angle_increment,
                           const SegmentationOptions& options) {
  const double beta = options.beta_degrees * std::numbers::pi / 180.0;
  const double da = std::abs(angle_increment);
  const double denominator = std::sin(std::max(beta - da, 1e-6));
  return options.c0_meters + options.c1 * std::min(r_i, r_next) * std::sin(da) / denominator;
}

std::vector<LaserCluster> SegmentScan(const LaserScan& scan, const SegmentationOptions& options) {
  options.Validate();
  std::vector<LaserCluster> clusters;
  const int n = static_cast<int>(scan.size());
  int first = -1, previous = -1;
  const double cos_da = std::cos(scan.angle_increment);
  for (int i = 0; i <= n; ++i) {
    const bool valid = i < n && scan.IsValid(static_cast<size_t>(i));
    bool split = !valid;
    if (valid && previous >= 0) {
      const double a = scan.ranges[static_cast<size_t>(previous)];
      const double b = scan.ranges[static_cast<size_t>(i)];
      const double d = std::sqrt(std::max(0.0, a * a + b * b - 2.0 * a * b * cos_da));
      split = previous != i - 1 || d > BreakPointThreshold(a, b, scan.angle_increment, options);
    }
    if (split && first >= 0) {
      clusters.push_back(MakeCluster(scan, first, previous));
      first = -1;
    }
    if (valid) {
      if (first < 0) first = i;
      previous = i;
    } else {
      previous = -1;
    }
  }
  return clusters;
}

}  // namespace omnilrf::sensors
