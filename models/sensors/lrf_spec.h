// Physical description of a 2D laser range finder (LRF): scan geometry, range limits, range
// noise, detection (how much light a surface must send back to be seen), per-shot signal
// fluctuation and beam footprint / mixed-pixel behaviour. LrfSimulator turns a spec plus a
// RayTracer into LaserScans.
//
// Thesis §3.1 (LRF principle and its limits on glass) and §5.2.1 / Table 5.3 (LMS-100 vs
// URG-04LX-UG01: range, field of view, resolution, acceptance rate, errors, scan time).
// Datasheets: SICK LMS100 (operating range 0.5–20 m; 18 m at 10 % reflectivity; statistical
// error 12 mm 1σ), Hokuyo URG-04LX (60–4095 mm on white paper; ±10 mm up to 1 m, ±1 % beyond;
// 0.352° = 360°/1024 steps; 100 ms per scan).
//
// Deviations from the thesis: the thesis rounds the URG-04LX resolution to 0.36° and the header
// of its Table 5.2 says "361 angle" although its counts add up to 682 beams (253 + 55 + 374);
// we use the device's real geometry (682 beams at 2π/1024 rad, steps 44..725 around step 384).
// The thesis quotes 0.02 m as the URG minimum range (the UG01 variant's value) together with the
// URG-04LX accuracy; we follow the thesis for range_min and the URG-04LX datasheet for noise.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "models/sensors/laser_scan.h"

namespace omnilrf::sensors {

// How a beam whose footprint straddles surfaces at different depths (an edge or a corner) is
// reported.
enum class MixedPixelMode {
  // Pulsed time-of-flight with echo evaluation (LMS-100): the nearest echo strong enough to be
  // detected wins, so edges are stable.
  kFirstStrongEcho,
  // Phase-shift ranging (URG-04LX): the receiver measures the blend of all echoes, detected when
  // their total is strong enough; when the footprint straddles depths, from shot to shot the
  // reading is one of the depths, a value in between, or dropped (thesis Fig. 5.7 c/d).
  kUnstable,
};

std::string_view ToString(MixedPixelMode mode);

struct LrfSpec {
  // Preset name ("lms100", "urg04lx") or a user label; appears in messages and result files.
  std::string name = "custom";

  // --- Scan geometry (ROS LaserScan convention: counter-clockwise, 0 = sensor x axis). ---
  // Angle of beam 0; the datasheet's start angle of the field of view.
  double angle_min_radians = 0.0;
  // Angular step between beams; the device's angular resolution.
  double angle_increment_radians = 0.0;
  // Beams per scan; with angle_min and the increment this fixes the field of view.
  int beam_count = 0;

  // --- Range limits. ---
  // Shorter readings are discarded by the device (receiver blinded / optical cross-talk).
  double range_min_meters = 0.0;
  // Longer readings are not reported (the datasheet's operating range).
  double range_max_meters = 0.0;

  // Time of one revolution; consecutive scans are this far apart in time.
  double scan_time_seconds = 0.0;

  // --- Range noise: σ(r) = range_sigma_constant_meters + range_sigma_per_meter · r. ---
  // Distance-independent timing jitter of the receiver.
  double range_sigma_constant_meters = 0.0;
  // Noise that grows with distance (weaker echo, lower signal-to-noise ratio); dimensionless.
  double range_sigma_per_meter = 0.0;

  // --- Detection. The returned signal of a surface is taken as ρ_eff(θ) · T / r², where ρ_eff is
  // its effective reflectance at incidence θ (Lambertian ρ_d·cosθ plus a specular lobe), T the
  // two-way transmittance of what the beam crossed and r the range. A shot is detected when the
  // (fluctuated) signal reaches the signal of the datasheet's reference target at its rated
  // range: threshold = detection_reference_reflectance / detection_reference_range_meters². ---
  // Reflectance of the datasheet's reference target (0.10 for the LMS-100's "10 % remission").
  double detection_reference_reflectance = 0.1;
  // Range at which that target is still detected (18 m for the LMS-100).
  double detection_reference_range_meters = 1.0;
  // σ of the natural log of the per-shot signal (speckle, laser power and receiver gain
  // fluctuation): makes surfaces near the detection threshold return intermittently.
  double signal_fluctuation_log_sigma = 0.0;

  // --- Footprint and mixed pixels. ---
  // Full divergence angle of the beam; the footprint at range r is about r · divergence wide.
  double beam_divergence_radians = 0.0;
  MixedPixelMode mixed_pixel_mode = MixedPixelMode::kFirstStrongEcho;
  // Echoes within this depth of each other inside one footprint count as one surface (an oblique
  // wall); farther apart they are separate echoes (an edge in front of a background).
  double mixed_pixel_depth_threshold_meters = 0.05;
  // kUnstable only: the footprint is a mixed pixel when at least two echoes at different depths
  // each carry this fraction of the beam's total echo energy; weaker echoes are drowned out.
  double mixed_pixel_min_energy_fraction = 0.1;
  // kUnstable only: per shot, probability that a mixed pixel reads a value interpolated between
  // the nearest and farthest depth (the blended phase of the two echoes).
  double mixed_pixel_interpolate_probability = 0.0;
  // kUnstable only: per shot, probability that a mixed pixel is dropped (amplitude of the blended
  // signal too inconsistent; the device reports an error code). The remainder reads one of the
  // depths, chosen in proportion to their echo energy.
  double mixed_pixel_drop_probability = 0.0;

  // SICK LMS-100 as used in the thesis: 180° at 0.5° (361 beams, −90°..+90°), 0.05–20 m,
  // 20 ms per scan, detection 18 m at 10 % reflectivity, stable at edges.
  static LrfSpec Lms100();
  // Hokuyo URG-04LX(-UG01) as used in the thesis: 240° as 682 beams at 2π/1024 rad
  // (≈ 0.352°, the thesis' 0.36°), 0.02–4 m, 100 ms per scan, unstable at edges.
  static LrfSpec Urg04lx();
  // "lms100" or "urg04lx" (case-sensitive); throws core::InvalidInput listing the known names.
  static LrfSpec ByName(std::string_view name);
  static std::vector<std::string> KnownNames();

  // The signal a surface must return to be detected, in (reflectance / m²).
  double DetectionThreshold() const;
  // σ of the range noise at `range_meters`.
  double RangeSigmaMeters(double range_meters) const;
  double angle_max_radians() const;

  // Throws core::InvalidOptions naming the field, its value and the broken rule.
  void Validate() const;
};

// A scan with this spec's geometry and every range set to +infinity (no return).
LaserScan MakeEmptyScan(const LrfSpec& spec, double time_seconds = 0.0);

}  // namespace omnilrf::sensors
