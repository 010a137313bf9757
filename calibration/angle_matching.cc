#include "calibration/angle_matching.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/sensors/segmentation.h"

namespace omnilrf::calibration {

void ScanCornerOptions::Validate() const {
  if (!(near_edge_widening_degrees >= 0.0)) {
    throw core::InvalidOptions("ScanCornerOptions: near_edge_widening_degrees = " +
                               std::to_string(near_edge_widening_degrees) + "; must be >= 0");
  }
  if (!(max_range_meters > 0.0) || !(angular_delta_meters > 0.0)) {
    throw core::InvalidOptions(
        "ScanCornerOptions: max_range_meters = " + std::to_string(max_range_meters) +
        ", angular_delta_meters = " + std::to_string(angular_delta_meters) + "; both must be > 0");
  }
}

void AngleMatchOptions::Validate() const {
  if (!(search_degrees > 0.0 && bin_degrees > 0.0 && vote_window_degrees >= 0.0 &&
        first_tolerance_degrees > 0.0 && final_tolerance_degrees > 0.0 && min_pairs >= 1)) {
    throw core::InvalidOptions(
        "AngleMatchOptions: search, bin and tolerances must be > 0 (window >= 0, min_pairs >= 1)");
  }
}

std::vector<double> ScanCornerDegrees(const sensors::LaserScan& scan,
                                      const ScanCornerOptions& options) {
  options.Validate();
  std::vector<double> corners;
  const auto clusters = sensors::SegmentScan(scan);
  const auto point = [&](int i) {
    return Eigen::Vector2d(scan.ranges[i] * std::cos(scan.BeamAngle(i)),
                           scan.ranges[i] * std::sin(scan.BeamAngle(i)));
  };
  for (size_t k = 0; k + 1 < clusters.size(); ++k) {
    const int a = clusters[k].last_beam, b = clusters[k + 1].first_beam;
    if (b != a + 1) continue;  // invalid beams between: no edge position
    if (std::min(scan.ranges[a], scan.ranges[b]) > options.max_range_meters) continue;
    const double midpoint = core::RadiansToDegrees(0.5 * (scan.BeamAngle(a) + scan.BeamAngle(b)));
    const double towards_near = scan.ranges[a] < scan.ranges[b] ? -1.0 : 1.0;  // a below b
    corners.push_back(midpoint + towards_near * options.near_edge_widening_degrees);
  }
  std::function<void(int, int)> split = [&](int first, int last) {
    if (last - first < 4) return;
    const Eigen::Vector2d p = point(first);
    const Eigen::Vector2d chord = (point(last) - p).normalized();
    int best = -1;
    double best_distance = options.angular_delta_meters;
    for (int i = first + 2; i <= last - 2; ++i) {
      const Eigen::Vector2d v = point(i) - p;
      const double distance = std::abs(v.x() * chord.y() - v.y() * chord.x());
      if (distance > best_distance) {
        best_distance = distance;
        best = i;
      }
    }
    if (best < 0) return;
    if (scan.ranges[best] <= options.max_range_meters) {
      corners.push_back(core::RadiansToDegrees(scan.BeamAngle(best)));
    }
    split(first, best);
    split(best, last);
  };
  for (const auto& c : clusters) split(c.first_beam, c.last_beam);
  std::sort(corners.begin(), corners.end());
  return corners;
}

AngleMatch MatchAngles(std::span<const AngleFeatures> views, const AngleMatchOptions& options) {
  options.Validate();
  const int bins =
      static_cast<int>(std::lround(2.0 * options.search_degrees / options.bin_degrees));
  std::vector<double> votes(bins + 1, 0.0);
  for (const AngleFeatures& view : views) {
    for (double c : view.lrf_degrees) {
      for (double l : view.camera_degrees) {
        const double d = WrapDegrees(c - l);
        // A triangular vote: a box would give a plateau whose first bin (the lowest offset it
        // covers) wins, a bias of up to the window when few pairs agree.
        for (int b = 0; b <= bins; ++b) {
          const double distance = std::abs(d - (-options.search_degrees + options.bin_degrees * b));
          if (distance <= options.vote_window_degrees) {
            votes[b] += options.vote_window_degrees > 0.0
                            ? 1.0 - distance / (options.vote_window_degrees + options.bin_degrees)
                            : 1.0;
          }
        }
      }
    }
  }
  AngleMatch match;
  match.voted_offset_degrees =
      -options.search_degrees +
      options.bin_degrees *
          static_cast<double>(std::max_element(votes.begin(), votes.end()) - votes.begin());
  const auto pair_up = [&](double offset, double tolerance) {
    std::vector<AnglePair> pairs;
    for (const AngleFeatures& view : views) {
      for (double c : view.lrf_degrees) {
        double best = tolerance, best_line = 0.0;
        bool found = false;
        for (double l : view.camera_degrees) {
          const double residual = std::abs(WrapDegrees(c - l - offset));
          if (residual <= best) {
            best = residual;
            best_line = l;
            found = true;
          }
        }
        if (found) pairs.push_back({c, best_line});
      }
    }
    if (static_cast<int>(pairs.size()) < options.min_pairs) {
      throw core::InvalidInput("MatchAngles: " + std::to_string(pairs.size()) +
                               " LRF corners have an image line within " +
                               std::to_string(tolerance) + " deg of the offset " +
                               std::to_string(offset) +
                               " deg; need >= " + std::to_string(options.min_pairs));
    }
    return pairs;
  };
  match.pairs = pair_up(match.voted_offset_degrees, options.first_tolerance_degrees);
  match.offset = FitRotationOffset(match.pairs);
  match.pairs = pair_up(match.offset.offset_degrees, options.final_tolerance_degrees);
  match.offset = FitRotationOffset(match.pairs);
  return match;
}

}  // namespace omnilrf::calibration
