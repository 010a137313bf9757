#include "models/sensors/lrf_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "models/core/error.h"

namespace omnilrf::sensors {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Below this two-way transmittance the beam is considered stopped.
constexpr double kOpaqueTransmittance = 1e-6;
// Ranges are clamped to this before 1/r², so a surface touching the sensor stays finite.
constexpr double kMinimumEchoRangeMeters = 1e-3;

// The echo of one surface, or of several merged ones, within one beam.
struct Echo {
  int surface_id;
  double depth_meters;  // energy-weighted mean depth (while accumulating: Σ energy · depth)
  double energy;
  double min_depth_meters;
  double max_depth_meters;
};

// Accumulates an echo of `surface_id` (depth summed energy-weighted; divided out later).
void AddEcho(int surface_id, double depth_meters, double energy, std::vector<Echo>* echoes) {
  for (Echo& echo : *echoes) {
    if (echo.surface_id == surface_id) {
      echo.energy += energy;
      echo.depth_meters += energy * depth_meters;
      echo.min_depth_meters = std::min(echo.min_depth_meters, depth_meters);
      echo.max_depth_meters = std::max(echo.max_depth_meters, depth_meters);
      return;
    }
  }
  echoes->push_back({surface_id, energy * depth_meters, energy, depth_meters, depth_meters});
}

}  // namespace

struct LrfSimulator::Scratch {
  std::vector<SurfaceHit> hits;
  std::vector<Echo> echoes;
  std::vector<Echo> merged;
};

void LrfSimulatorOptions::Validate() const {
  if (sub_rays_per_beam < 1 || sub_rays_per_beam > 64) {
    throw core::InvalidOptions("LrfSimulatorOptions::sub_rays_per_beam = " +
                               std::to_string(sub_rays_per_beam) + "; must be in [1, 64]");
  }
}

LrfSimulator::LrfSimulator(LrfSpec spec, LrfSimulatorOptions options)
    : spec_(std::move(spec)), options_(options) {
  spec_.Validate();
  options_.Validate();
  threshold_ = spec_.DetectionThreshold();
  // Far enough that noise can bring an echo just beyond range_max back into range.
  trace_range_meters_ = spec_.range_max_meters +
                        5.0 * spec_.RangeSigmaMeters(spec_.range_max_meters) +
                        spec_.mixed_pixel_depth_threshold_meters;
}

LaserScan LrfSimulator::Simulate(const RayTracer& world, const core::Pose2& sensor_pose,
                                 double sensor_height_meters, double time_seconds,
                                 core::Rng& rng) const {
  LaserScan scan = MakeEmptyScan(spec_, time_seconds);
  Scratch scratch;
  const Eigen::Vector2d origin = sensor_pose.translation();
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    scan.ranges[i] = SimulateBeam(world, origin, sensor_pose.theta() + scan.BeamAngle(i),
                                  sensor_height_meters, rng, &scratch);
  }
  return scan;
}

double LrfSimulator::SimulateBeam(const RayTracer& world, const Eigen::Vector2d& origin,
                                  double bearing_radians, double sensor_height_meters,
                                  core::Rng& rng) const {
  Scratch scratch;
  return SimulateBeam(world, origin, bearing_radians, sensor_height_meters, rng, &scratch);
}

double LrfSimulator::SimulateBeam(const RayTracer& world, const Eigen::Vector2d& origin,
                                  double bearing_radians, double sensor_height_meters,
                                  core::Rng& rng, Scratch* scratch) const {
  std::vector<SurfaceHit>* hits = &scratch->hits;
  std::vector<Echo>* echoes = &scratch->echoes;
  const int sub_rays = options_.sub_rays_per_beam;
  const double share = 1.0 / static_cast<double>(sub_rays);
  echoes->clear();
  for (int k = 0; k < sub_rays; ++k) {
    // Sub-rays at the centres of equal slices of the footprint.
    const double offset =
        sub_rays == 1 ? 0.0 : spec_.beam_divergence_radians * ((k + 0.5) * share - 0.5);
    const double angle = bearing_radians + offset;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    world.TraceRay(origin, direction, sensor_height_meters, trace_range_meters_, hits);
    double two_way_transmittance = 1.0;
    for (const SurfaceHit& hit : *hits) {
      const double r = std::max(hit.distance_meters, kMinimumEchoRangeMeters);
      const double energy = two_way_transmittance *
                            hit.optics.EffectiveReflectance(hit.incidence_radians) / (r * r) *
                            share;
      if (energy > 0.0) AddEcho(hit.surface_id, hit.distance_meters, energy, echoes);
      two_way_transmittance *= hit.optics.transmittance * hit.optics.transmittance;
      if (two_way_transmittance < kOpaqueTransmittance) break;
    }
  }
  if (echoes->empty()) return kInfinity;
  for (Echo& echo : *echoes) echo.depth_meters /= echo.energy;
  std::sort(echoes->begin(), echoes->end(),
            [](const Echo& a, const Echo& b) { return a.min_depth_meters < b.min_depth_meters; });

  // Merge surfaces whose depth ranges touch (within the threshold).
  std::vector<Echo>& merged = scratch->merged;
  merged.clear();
  const double gap = spec_.mixed_pixel_depth_threshold_meters;
  size_t begin = 0;
  while (begin < echoes->size()) {
    Echo echo = (*echoes)[begin];
    echo.depth_meters *= echo.energy;
    size_t end = begin + 1;
    for (; end < echoes->size() && (*echoes)[end].min_depth_meters <= echo.max_depth_meters + gap;
         ++end) {
      const Echo& next = (*echoes)[end];
      echo.energy += next.energy;
      echo.depth_meters += next.energy * next.depth_meters;
      echo.max_depth_meters = std::max(echo.max_depth_meters, next.max_depth_meters);
    }
    echo.depth_meters /= echo.energy;
    merged.push_back(echo);
    begin = end;
  }

  const double log_sigma =
      options_.add_signal_fluctuation ? spec_.signal_fluctuation_log_sigma : 0.0;
  const auto fluctuation = [&] {
    return log_sigma > 0.0 ? std::exp(log_sigma * rng.Normal()) : 1.0;
  };
  double depth = kInfinity;
  if (spec_.mixed_pixel_mode == MixedPixelMode::kFirstStrongEcho) {
    // Each echo is evaluated on its own; the nearest one above the threshold wins.
    for (const Echo& echo : merged) {
      if (echo.energy * fluctuation() >= threshold_) {
        depth = echo.depth_meters;
        break;
      }
    }
    if (depth == kInfinity) return kInfinity;
  } else {
    // The receiver sees the sum of the echoes.
    double total = 0.0;
    for (const Echo& echo : merged) total += echo.energy;
    if (total * fluctuation() < threshold_) return kInfinity;
    double strongest = 0.0;
    for (const Echo& echo : merged) strongest = std::max(strongest, echo.energy);
    const double significant = std::min(spec_.mixed_pixel_min_energy_fraction * total, strongest);
    double near_depth = kInfinity;
    double far_depth = -kInfinity;
    double significant_total = 0.0;
    for (const Echo& echo : merged) {
      if (echo.energy < significant) continue;
      near_depth = std::min(near_depth, echo.depth_meters);
      far_depth = std::max(far_depth, echo.depth_meters);
      significant_total += echo.energy;
    }
    depth = near_depth;
    if (far_depth > near_depth) {
      const double u = rng.Uniform();
      if (u < spec_.mixed_pixel_drop_probability) return kInfinity;
      if (u < spec_.mixed_pixel_drop_probability + spec_.mixed_pixel_interpolate_probability) {
        depth = near_depth + rng.Uniform() * (far_depth - near_depth);
      } else {
        // One of the depths, in proportion to its echo energy.
        double pick = rng.Uniform() * significant_total;
        for (const Echo& echo : merged) {
          if (echo.energy < significant) continue;
          depth = echo.depth_meters;
          pick -= echo.energy;
          if (pick < 0.0) break;
        }
      }
    }
  }

  double range = depth;
  if (options_.add_range_noise) range += spec_.RangeSigmaMeters(depth) * rng.Normal();
  if (!(range >= spec_.range_min_meters && range <= spec_.range_max_meters)) return kInfinity;
  return range;
}

}  // namespace omnilrf::sensors
