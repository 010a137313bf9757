#include "calibration/angle_matching.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>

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

namespace {

// The total-least-squares line through scan points [from, to]: a point on it and its direction.
std::pair<Eigen::Vector2d, Eigen::Vector2d> FitScanLine(const sensors::LaserScan& scan, int from,
                                                        int to) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> points;
  for (int i = from; i <= to; ++i) {
    points.emplace_back(scan.ranges[i] * std::cos(scan.BeamAngle(i)),
                        scan.ranges[i] * std::sin(scan.BeamAngle(i)));
    mean += points.back();
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  return {mean, solver.eigenvectors().col(1)};  // the larger eigenvalue's vector
}

// The bearing of an angular point at beam `corner` of segment [first, last]: where the lines
// fitted to the faces on either side meet (the beams next to the corner left out: their
// footprints straddle both faces), when both faces have enough points and the meeting point's
// bearing is within one beam of the corner beam; the corner beam's own bearing otherwise.
double RefinedCornerAngle(const sensors::LaserScan& scan, int first, int corner, int last) {
  constexpr int kGap = 2, kFacePoints = 8, kMinFacePoints = 3;
  const int left_to = corner - kGap, left_from = std::max(first, corner - kGap - kFacePoints + 1);
  const int right_from = corner + kGap, right_to = std::min(last, corner + kGap + kFacePoints - 1);
  const double beam = scan.BeamAngle(corner);
  if (left_to - left_from + 1 < kMinFacePoints || right_to - right_from + 1 < kMinFacePoints) {
    return beam;
  }
  const auto [p, u] = FitScanLine(scan, left_from, left_to);
  const auto [q, w] = FitScanLine(scan, right_from, right_to);
  const double cross = u.x() * w.y() - u.y() * w.x();
  if (std::abs(cross) < std::sin(core::DegreesToRadians(10.0))) return beam;  // nearly parallel
  const Eigen::Vector2d d = q - p;
  const Eigen::Vector2d meet = p + u * ((d.x() * w.y() - d.y() * w.x()) / cross);
  const double bearing = std::atan2(meet.y(), meet.x());
  return std::abs(bearing - beam) <= std::abs(scan.angle_increment) ? bearing : beam;
}

}  // namespace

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
      corners.push_back(core::RadiansToDegrees(options.refine_angular_points
                                                   ? RefinedCornerAngle(scan, first, best, last)
                                                   : scan.BeamAngle(best)));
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
  // Each corner with its nearest line within `tolerance` of `offset`, kept only when the corner
  // is also that line's nearest corner (two corners a beam apart would both take one line).
  const auto pair_up = [&](double offset, double tolerance) {
    std::vector<AnglePair> pairs;
    const auto nearest = [&](double from, const std::vector<double>& to, double sign) {
      double best = tolerance;
      std::optional<double> found;
      for (double x : to) {
        const double residual = std::abs(WrapDegrees(sign * (from - x) - offset));
        if (residual <= best) {
          best = residual;
          found = x;
        }
      }
      return found;
    };
    for (const AngleFeatures& view : views) {
      for (double c : view.lrf_degrees) {
        const std::optional<double> line = nearest(c, view.camera_degrees, 1.0);
        if (!line) continue;
        if (options.one_to_one && nearest(*line, view.lrf_degrees, -1.0) != c) continue;
        pairs.push_back({c, *line});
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
