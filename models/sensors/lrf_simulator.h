// Ray-cast simulation of a 2D LRF (thesis §3.1: time-of-flight ranging and its limits on glass;
// §5.2.1: acceptance rate and range error of the LMS-100 and URG-04LX).
//
// Each beam is cast as `sub_rays_per_beam` rays spread across its footprint (the spec's beam
// divergence). Along each sub-ray the surfaces are walked nearest first: every surface sends back
// an echo of strength ρ_eff(θ) · T / r² (SurfaceOptics::EffectiveReflectance; T is the two-way
// transmittance of the glass crossed before it) and the beam continues through it only in
// proportion to its transmittance, so an opaque surface ends the sub-ray and glass at oblique
// incidence lets the surface behind it answer. The echoes of one surface merge (an oblique wall
// stretches the pulse but stays one echo), and so do surfaces whose depths lie within
// mixed_pixel_depth_threshold of each other (a concave corner); the depth of a merged echo is
// its energy-weighted mean. kFirstStrongEcho (LMS-100): each merged echo is detected when its
// energy, times a per-shot log-normal fluctuation, reaches the spec's detection threshold, and
// the nearest detected echo is the reading. kUnstable (URG-04LX): the summed energy is tested;
// when two or more echoes at different depths each carry a significant share of it (an edge or a
// corner), the reading is per shot one of them, a value in between, or nothing. Gaussian range
// noise σ(r) is added; readings outside
// [range_min, range_max] and beams without a detected echo are +infinity.
//
// Deviations: no multipath (a mirror-reflected beam is not followed), no motion during a scan,
// no sensor-internal systematic bias. Deterministic for a given Rng state; Simulate is const and
// thread-safe as long as each thread passes its own Rng.
#pragma once

#include <vector>

#include "models/core/pose2.h"
#include "models/core/rng.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/lrf_spec.h"
#include "models/sensors/ray_tracer.h"

namespace omnilrf::sensors {

struct LrfSimulatorOptions {
  // Rays per beam across the footprint; 1 turns mixed pixels off (an infinitely thin beam).
  // 5 resolves an edge to a fifth of the footprint at 5× the ray-casting cost.
  int sub_rays_per_beam = 5;
  // Off gives the noise-free range of the selected echo (geometry checks).
  bool add_range_noise = true;
  // Off makes detection a deterministic threshold test.
  bool add_signal_fluctuation = true;

  // Throws core::InvalidOptions, e.g. "LrfSimulatorOptions::sub_rays_per_beam = 0; must be >= 1".
  void Validate() const;
};

class LrfSimulator {
 public:
  // Validates both; throws core::InvalidOptions.
  explicit LrfSimulator(LrfSpec spec, LrfSimulatorOptions options = {});

  const LrfSpec& spec() const { return spec_; }
  const LrfSimulatorOptions& options() const { return options_; }

  // One scan taken at `sensor_pose` (world frame; beams relative to its heading) in the plane
  // `sensor_height_meters` above the floor, stamped `time_seconds`.
  LaserScan Simulate(const RayTracer& world, const core::Pose2& sensor_pose,
                     double sensor_height_meters, double time_seconds, core::Rng& rng) const;

  // The reading of one beam pointing at `bearing_radians` in the world frame: a range in
  // [range_min, range_max] or +infinity.
  double SimulateBeam(const RayTracer& world, const Eigen::Vector2d& origin, double bearing_radians,
                      double sensor_height_meters, core::Rng& rng) const;

 private:
  struct Scratch;  // per-scan buffers, defined in the .cc
  double SimulateBeam(const RayTracer& world, const Eigen::Vector2d& origin, double bearing_radians,
                      double sensor_height_meters, core::Rng& rng, Scratch* scratch) const;

  LrfSpec spec_;
  LrfSimulatorOptions options_;
  double threshold_;
  double trace_range_meters_;
};

}  // namespace omnilrf::sensors
