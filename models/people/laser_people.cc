#include "models/people/laser_people.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "models/core/error.h"

namespace omnilrf::people {
namespace {

PersonCandidate FromClusters(const sensors::LaserScan& scan, const sensors::LaserCluster& a,
                             const sensors::LaserCluster* b, int legs) {
  PersonCandidate p;
  p.position = b == nullptr ? a.centroid : 0.5 * (a.centroid + b->centroid);
  p.range_meters = p.position.norm();
  p.first_beam = a.first_beam;
  p.last_beam = b == nullptr ? a.last_beam : b->last_beam;
  p.bearing_min_radians = scan.BeamAngle(static_cast<size_t>(p.first_beam));
  p.bearing_max_radians = scan.BeamAngle(static_cast<size_t>(p.last_beam));
  p.legs = legs;
  return p;
}

// True when no valid point of `scan` outside beams [first − 2, last + 2] lies within `radius` of
// `position`.
bool InFreeSpace(const sensors::LaserScan& scan, const PersonCandidate& p, double radius) {
  const double r2 = radius * radius;
  for (size_t i = 0; i < scan.size(); ++i) {
    const int beam = static_cast<int>(i);
    if ((beam >= p.first_beam - 2 && beam <= p.last_beam + 2) || !scan.IsValid(i)) continue;
    // Cheap reject by range before the point itself.
    const double dr = scan.ranges[i] - p.range_meters;
    if (dr * dr > r2) continue;
    if ((scan.Point(i) - p.position).squaredNorm() < r2) return false;
  }
  return true;
}

}  // namespace

void LaserPeopleOptions::Validate() const {
  segmentation.Validate();
  core::CheckRules(*this, "detector");
  if (!(max_leg_width_meters > min_leg_width_meters)) {
    throw core::InvalidOptions(
        "detector: max_leg_width_m = " + core::internal::FormatOptionValue(max_leg_width_meters) +
        " m; must be > min_leg_width_m");
  }
  if (!(max_person_width_meters >= max_leg_width_meters)) {
    throw core::InvalidOptions("detector: max_person_width_m = " +
                               core::internal::FormatOptionValue(max_person_width_meters) +
                               " m; must be >= max_leg_width_m");
  }
}

LaserPeopleOptions LegHeightOptions() {
  LaserPeopleOptions o;
  o.wide_clusters = false;
  o.max_leg_width_meters = 0.18;
  o.clearance_meters = 0.4;
  return o;
}

std::vector<PersonCandidate> DetectPeople(const sensors::LaserScan& scan,
                                          const LaserPeopleOptions& options) {
  options.Validate();
  std::vector<sensors::LaserCluster> legs, wide;
  for (const sensors::LaserCluster& c : sensors::SegmentScan(scan, options.segmentation)) {
    if (c.points < options.min_points || c.range_meters > options.max_range_meters) continue;
    if (c.width_meters >= options.min_leg_width_meters &&
        c.width_meters <= options.max_leg_width_meters) {
      legs.push_back(c);
    } else if (options.wide_clusters && c.width_meters > options.max_leg_width_meters &&
               c.width_meters <= options.max_person_width_meters) {
      wide.push_back(c);
    }
  }
  std::vector<PersonCandidate> people;
  std::vector<bool> used(legs.size(), false);
  // Arms join their torso: the nearest torso within reach takes a leg-sized cluster.
  std::vector<std::pair<int, int>> torso_beams;
  for (const sensors::LaserCluster& c : wide) torso_beams.emplace_back(c.first_beam, c.last_beam);
  for (size_t i = 0; i < legs.size() && options.max_arm_distance_meters > 0.0; ++i) {
    size_t torso = wide.size();
    double best = options.max_arm_distance_meters;
    for (size_t k = 0; k < wide.size(); ++k) {
      const double d = (legs[i].centroid - wide[k].centroid).norm();
      const bool beside =
          std::abs(legs[i].range_meters - wide[k].range_meters) <= options.max_arm_depth_meters;
      if (d <= best && beside) {
        best = d;
        torso = k;
      }
    }
    if (torso == wide.size()) continue;
    used[i] = true;
    torso_beams[torso].first = std::min(torso_beams[torso].first, legs[i].first_beam);
    torso_beams[torso].second = std::max(torso_beams[torso].second, legs[i].last_beam);
  }
  // Pair each leg with its nearest unused neighbour in beam order (legs are adjacent clusters or
  // separated by one occluder at most).
  for (size_t i = 0; i < legs.size(); ++i) {
    if (used[i]) continue;
    size_t best = legs.size();
    double best_distance = options.max_leg_pair_distance_meters;
    for (size_t j = i + 1; j < legs.size() && j <= i + 2; ++j) {
      const double d = (legs[j].centroid - legs[i].centroid).norm();
      if (!used[j] && d <= best_distance) {
        best = j;
        best_distance = d;
      }
    }
    if (best < legs.size()) {
      used[best] = true;
      people.push_back(FromClusters(scan, legs[i], &legs[best], 2));
    } else {
      people.push_back(FromClusters(scan, legs[i], nullptr, 1));
    }
    used[i] = true;
  }
  for (size_t k = 0; k < wide.size(); ++k) {
    PersonCandidate p = FromClusters(scan, wide[k], nullptr, 0);
    // The box spans the arms too; the position stays the torso's.
    p.first_beam = torso_beams[k].first;
    p.last_beam = torso_beams[k].second;
    p.bearing_min_radians = scan.BeamAngle(static_cast<size_t>(p.first_beam));
    p.bearing_max_radians = scan.BeamAngle(static_cast<size_t>(p.last_beam));
    people.push_back(p);
  }
  if (options.clearance_meters > 0.0) {
    std::erase_if(people, [&](const PersonCandidate& p) {
      return !InFreeSpace(scan, p, options.clearance_meters);
    });
  }
  std::sort(people.begin(), people.end(), [](const PersonCandidate& a, const PersonCandidate& b) {
    return a.first_beam < b.first_beam;
  });
  return people;
}

std::vector<bool> CandidateBeamMask(size_t beams, const std::vector<PersonCandidate>& candidates) {
  std::vector<bool> mask(beams, false);
  for (const PersonCandidate& c : candidates) {
    for (int i = c.first_beam; i <= c.last_beam; ++i) mask[static_cast<size_t>(i)] = true;
  }
  return mask;
}

}  // namespace omnilrf::people
