// Table 5.3 (thesis §5.2.1): properties of the URG-04LX-UG01 and the LMS-100, each measured from
// the simulator where it can be measured: range limits by sweeping a matte wall, field of view
// and resolution from a simulated scan, the full ratio from the Table 5.1/5.2 runs, errors as the
// per-beam Eq. 5.2 error of 100 scans in the NCSLab (where the URG's corners show), scan time
// from the time stamps of consecutive scans.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments/metrics/lrf_accuracy.h"
#include "experiments/tables/lrf_common.h"
#include "experiments/tables/registry_entries.h"
#include "models/core/angles.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr double kSensorHeightMeters = 0.60;

struct Properties {
  double range_min_meters = NAN;
  double range_max_meters = NAN;
  double field_of_view_degrees = NAN;
  double resolution_degrees = NAN;
  double full_ratio_percent = NAN;
  double max_error_percent = NAN;
  double mean_error_percent = NAN;
  double scan_time_ms = NAN;
};

// Smallest and largest distance of a matte wall returned in at least half of `shots` shots,
// on a 1 cm grid from 1 cm to 30 m.
std::pair<double, double> MeasureRangeLimits(const sensors::LrfSimulator& simulator, int shots,
                                             core::Rng& rng) {
  double lo = NAN, hi = NAN;
  for (int cm = 1; cm <= 3000; ++cm) {
    const double distance = cm / 100.0;
    const world::Scene wall = world::MakeWallScene(distance);
    int returned = 0;
    for (int s = 0; s < shots; ++s) {
      returned += std::isfinite(simulator.SimulateBeam(wall, Eigen::Vector2d::Zero(), 0.0,
                                                       kSensorHeightMeters, rng))
                      ? 1
                      : 0;
    }
    if (2 * returned >= shots) {
      if (std::isnan(lo)) lo = distance;
      hi = distance;
    }
  }
  return {lo, hi};
}

Properties Measure(const std::string& sensor, const std::string& acceptance_scene,
                   const RunContext& context) {
  Properties p;
  const sensors::LrfSimulator simulator(sensors::LrfSpec::ByName(sensor));
  core::Rng rng(core::DeriveSeed(context.seed, "table-5.3/range/" + sensor));
  std::tie(p.range_min_meters, p.range_max_meters) =
      MeasureRangeLimits(simulator, context.quick ? 5 : 20, rng);

  const StationaryRun acceptance = RunStationary(acceptance_scene, sensor, 100, context.seed);
  const auto& scan = acceptance.scans.front();
  p.field_of_view_degrees = core::RadiansToDegrees(scan.angle_max() - scan.angle_min);
  p.resolution_degrees = core::RadiansToDegrees(scan.angle_increment);
  p.full_ratio_percent = acceptance.acceptance.SharePercent(2);
  p.scan_time_ms = 1000.0 * (acceptance.scans[1].time - acceptance.scans[0].time);

  const StationaryRun lab = RunStationary("ncslab", sensor, 100, context.seed);
  const std::vector<double> errors = metrics::RelativeErrorPerBeam(lab.scans, 50);
  double sum = 0.0, max = 0.0;
  int n = 0;
  for (double e : errors) {
    if (!std::isfinite(e)) continue;
    sum += e;
    max = std::max(max, e);
    ++n;
  }
  p.max_error_percent = max;
  p.mean_error_percent = n ? sum / n : NAN;
  return p;
}

std::string RangeText(const Properties& p) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2f m ~ %.2f m", p.range_min_meters, p.range_max_meters);
  return buffer;
}

}  // namespace

Experiment Table53() {
  return {
      "table-5.3", "Properties of the two laser range finders, measured from the simulator",
      [](const RunContext& context) {
        const Properties urg = Measure("urg04lx", "ncslab", context);
        const Properties lms = Measure("lms100", "ming-da-2f", context);
        io::ResultTable r;
        r.table.columns = {"item", "URG-04LX-UG01", "LMS100"};
        r.table.AddRow({std::string("measurement range"), RangeText(urg), RangeText(lms)});
        r.table.AddRow({std::string("measurement angle (deg)"), urg.field_of_view_degrees,
                        lms.field_of_view_degrees});
        r.table.AddRow(
            {std::string("resolution (deg)"), urg.resolution_degrees, lms.resolution_degrees});
        r.table.AddRow({std::string("measurement full ratio (%)"), urg.full_ratio_percent,
                        lms.full_ratio_percent});
        r.table.AddRow(
            {std::string("maximum error (%)"), urg.max_error_percent, lms.max_error_percent});
        r.table.AddRow(
            {std::string("mean error (%)"), urg.mean_error_percent, lms.mean_error_percent});
        r.table.AddRow({std::string("scan time (ms)"), urg.scan_time_ms, lms.scan_time_ms});
        io::Table thesis;
        thesis.columns = {"URG-04LX-UG01", "item", "LMS100"};
        thesis.AddRow({std::string("0.02 m ~ 4 m"), std::string("Measurement Range"),
                       std::string("0.05 m ~ 20 m")});
        thesis.AddRow({std::string("240°"), std::string("Measurement Angle"), std::string("180°")});
        thesis.AddRow({std::string("0.36°"), std::string("Resolution"), std::string("0.5°")});
        thesis.AddRow({54.8, std::string("Measurement Full Ratio (%)"), 95.6});
        thesis.AddRow({40.02, std::string("Maximum Error (%)"), 2.33});
        thesis.AddRow({0.56, std::string("Mean Error (%)"), 0.81});
        thesis.AddRow({std::string("100 msec"), std::string("Scan Time"), std::string("20 msec")});
        r.thesis = thesis;
        r.thesis_source = "thesis Table 5.3";
        r.config = {{"range_sweep",
                     "matte wall, 1 cm steps from 0.01 m to 30 m, returned in "
                     ">= half of the shots"},
                    {"full_ratio_scenes", {{"urg04lx", "ncslab"}, {"lms100", "ming-da-2f"}}},
                    {"error_scene", "ncslab"},
                    {"error_scans", 100},
                    {"error_min_returns_per_beam", 50}};
        r.seeds = {context.seed};
        r.notes = {
            "Measurement range: the nearest and farthest matte wall returned in at least half "
            "of the shots (so the far limit is the device's range cut, 4 m / 20 m, for a "
            "bright enough wall).",
            "Full ratio: share of beams returned by all 100 scans, in the Table 5.2 (URG, "
            "NCSLab) and Table 5.1 (LMS-100, glass hall) setups.",
            "Errors: per beam, the Eq. 5.2 error of its readings over 100 scans in the NCSLab "
            "(beams returned at least 50 times); maximum and mean over beams. The URG's "
            "maximum comes from mixed pixels at corners and edges, as in the thesis.",
            "The URG's resolution is its real 360°/1024 = 0.352° (thesis: 0.36°), over 681 "
            "steps = 239.6°."};
        return r;
      }};
}

}  // namespace omnilrf::experiments::tables
