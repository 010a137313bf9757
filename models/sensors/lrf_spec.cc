#include "models/sensors/lrf_spec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::sensors {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const char* rule) {
  std::ostringstream message;
  message << "LrfSpec::" << field << " = " << value << "; " << rule;
  throw core::InvalidOptions(message.str());
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, value, "must be finite");
}

}  // namespace

std::string_view ToString(MixedPixelMode mode) {
  switch (mode) {
    case MixedPixelMode::kFirstStrongEcho:
      return "first-strong-echo";
    case MixedPixelMode::kUnstable:
      return "unstable";
  }
  return "unknown";
}

LrfSpec LrfSpec::Lms100() {
  LrfSpec spec;
  spec.name = "lms100";
  spec.angle_min_radians = core::DegreesToRadians(-90.0);
  spec.angle_increment_radians = core::DegreesToRadians(0.5);
  spec.beam_count = 361;
  spec.range_min_meters = 0.05;
  spec.range_max_meters = 20.0;
  spec.scan_time_seconds = 0.020;
  // Datasheet statistical error 12 mm (1σ) plus 0.3 % of the range: with this the thesis'
  // Eq. 5.2 error of a flat wall at 0.5–5 m averages ≈ 0.8 % (thesis: 0.81 %, max 2.33 %).
  spec.range_sigma_constant_meters = 0.012;
  spec.range_sigma_per_meter = 0.003;
  // Datasheet: 18 m at 10 % remission.
  spec.detection_reference_reflectance = 0.10;
  spec.detection_reference_range_meters = 18.0;
  // Assumed; only matters for echoes near the threshold (edges of a glass pane's specular lobe).
  spec.signal_fluctuation_log_sigma = 0.25;
  // Assumed ≈ 0.7°, of the order of the LMS1xx light spot (~ 0.12 m at 10 m).
  spec.beam_divergence_radians = 0.012;
  spec.mixed_pixel_mode = MixedPixelMode::kFirstStrongEcho;
  spec.mixed_pixel_depth_threshold_meters = 0.05;
  return spec;
}

LrfSpec LrfSpec::Urg04lx() {
  LrfSpec spec;
  spec.name = "urg04lx";
  // 1024 steps per revolution; the device measures steps 44..725, step 384 straight ahead.
  spec.angle_increment_radians = 2.0 * core::kPi / 1024.0;
  spec.angle_min_radians = -340.0 * spec.angle_increment_radians;
  spec.beam_count = 682;
  spec.range_min_meters = 0.02;
  spec.range_max_meters = 4.0;
  spec.scan_time_seconds = 0.100;
  // Datasheet ±10 mm up to 1 m and ±1 % beyond, read as ≈ 1σ at 1 m and ≈ 2σ at 4 m; gives a
  // flat-wall Eq. 5.2 error of ≈ 0.55 % over 0.5–5 m (thesis: mean 0.56 %).
  spec.range_sigma_constant_meters = 0.005;
  spec.range_sigma_per_meter = 0.004;
  // White paper (≈ 90 %) is seen to ≈ 5.6 m (the UG01's detection limit) although only 4 m are
  // reported: matte walls near 4 m are seen reliably, dark furniture only within ≈ 1–2 m.
  spec.detection_reference_reflectance = 0.90;
  spec.detection_reference_range_meters = 5.6;
  // Assumed; a darker or more oblique surface than ≈ 0.75× the threshold is never seen, one
  // above ≈ 1.35× always (±3σ).
  spec.signal_fluctuation_log_sigma = 0.10;
  // Assumed ≈ 0.6°, wider than the 0.35° step, so an edge is seen by one or two beams.
  spec.beam_divergence_radians = 0.010;
  spec.mixed_pixel_mode = MixedPixelMode::kUnstable;
  spec.mixed_pixel_depth_threshold_meters = 0.05;
  spec.mixed_pixel_interpolate_probability = 0.3;
  spec.mixed_pixel_drop_probability = 0.3;
  return spec;
}

std::vector<std::string> LrfSpec::KnownNames() { return {"lms100", "urg04lx"}; }

LrfSpec LrfSpec::ByName(std::string_view name) {
  if (name == "lms100") return Lms100();
  if (name == "urg04lx") return Urg04lx();
  std::string known;
  for (const std::string& n : KnownNames()) known += (known.empty() ? "" : ", ") + n;
  throw core::InvalidInput("unknown LRF '" + std::string(name) + "'; known: " + known);
}

double LrfSpec::DetectionThreshold() const {
  return detection_reference_reflectance /
         (detection_reference_range_meters * detection_reference_range_meters);
}

double LrfSpec::RangeSigmaMeters(double range_meters) const {
  return range_sigma_constant_meters + range_sigma_per_meter * range_meters;
}

double LrfSpec::angle_max_radians() const {
  return angle_min_radians + angle_increment_radians * static_cast<double>(beam_count - 1);
}

void LrfSpec::Validate() const {
  if (name.empty()) throw core::InvalidOptions("LrfSpec::name is empty; must name the sensor");
  RequireFinite("angle_min_radians", angle_min_radians);
  RequireFinite("angle_increment_radians", angle_increment_radians);
  if (!(angle_increment_radians > 0.0)) {
    Fail("angle_increment_radians", angle_increment_radians, "must be > 0");
  }
  if (beam_count < 1) Fail("beam_count", beam_count, "must be >= 1");
  if (angle_increment_radians * (beam_count - 1) > 2.0 * core::kPi + 1e-9) {
    Fail("beam_count", beam_count, "field of view must not exceed 360°");
  }
  RequireFinite("range_min_meters", range_min_meters);
  RequireFinite("range_max_meters", range_max_meters);
  if (range_min_meters < 0.0) Fail("range_min_meters", range_min_meters, "must be >= 0");
  if (!(range_max_meters > range_min_meters)) {
    Fail("range_max_meters", range_max_meters, "must be > range_min_meters");
  }
  if (!(scan_time_seconds >= 0.0)) Fail("scan_time_seconds", scan_time_seconds, "must be >= 0");
  if (!(range_sigma_constant_meters >= 0.0)) {
    Fail("range_sigma_constant_meters", range_sigma_constant_meters, "must be >= 0");
  }
  if (!(range_sigma_per_meter >= 0.0)) {
    Fail("range_sigma_per_meter", range_sigma_per_meter, "must be >= 0");
  }
  if (!(detection_reference_reflectance > 0.0) || !std::isfinite(detection_reference_reflectance)) {
    Fail("detection_reference_reflectance", detection_reference_reflectance, "must be > 0");
  }
  if (!(detection_reference_range_meters > 0.0) ||
      !std::isfinite(detection_reference_range_meters)) {
    Fail("detection_reference_range_meters", detection_reference_range_meters, "must be > 0");
  }
  if (!(signal_fluctuation_log_sigma >= 0.0) || !std::isfinite(signal_fluctuation_log_sigma)) {
    Fail("signal_fluctuation_log_sigma", signal_fluctuation_log_sigma, "must be >= 0");
  }
  if (!(beam_divergence_radians >= 0.0) || beam_divergence_radians > 0.5) {
    Fail("beam_divergence_radians", beam_divergence_radians, "must be in [0, 0.5]");
  }
  if (!(mixed_pixel_depth_threshold_meters > 0.0)) {
    Fail("mixed_pixel_depth_threshold_meters", mixed_pixel_depth_threshold_meters, "must be > 0");
  }
  if (!(mixed_pixel_min_energy_fraction > 0.0 && mixed_pixel_min_energy_fraction <= 0.5)) {
    Fail("mixed_pixel_min_energy_fraction", mixed_pixel_min_energy_fraction, "must be in (0, 0.5]");
  }
  if (!(mixed_pixel_interpolate_probability >= 0.0 && mixed_pixel_interpolate_probability <= 1.0)) {
    Fail("mixed_pixel_interpolate_probability", mixed_pixel_interpolate_probability,
         "must be in [0, 1]");
  }
  if (!(mixed_pixel_drop_probability >= 0.0 && mixed_pixel_drop_probability <= 1.0)) {
    Fail("mixed_pixel_drop_probability", mixed_pixel_drop_probability, "must be in [0, 1]");
  }
  if (mixed_pixel_interpolate_probability + mixed_pixel_drop_probability > 1.0 + 1e-12) {
    Fail("mixed_pixel_drop_probability", mixed_pixel_drop_probability,
         "plus mixed_pixel_interpolate_probability must be <= 1");
  }
}

LaserScan MakeEmptyScan(const LrfSpec& spec, double time_seconds) {
  LaserScan scan;
  scan.angle_min = spec.angle_min_radians;
  scan.angle_increment = spec.angle_increment_radians;
  scan.range_min = spec.range_min_meters;
  scan.range_max = spec.range_max_meters;
  scan.time = time_seconds;
  scan.ranges.assign(static_cast<size_t>(std::max(spec.beam_count, 0)),
                     std::numeric_limits<double>::infinity());
  return scan;
}

}  // namespace omnilrf::sensors
