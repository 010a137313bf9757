#include "models/world/scenario.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::world {

void ScenarioOptions::Validate() const {
  path_options.Validate();
  geometry.Validate();
  odometry.Validate();
  lrf.Validate();
  lrf_options.Validate();
  if (!(sensor_height_meters > 0.0) || !std::isfinite(sensor_height_meters)) {
    std::ostringstream message;
    message << "ScenarioOptions::sensor_height_meters = " << sensor_height_meters
            << "; must be finite and > 0";
    throw core::InvalidOptions(message.str());
  }
  if (!(scan_period_seconds > 0.0) || !std::isfinite(scan_period_seconds)) {
    std::ostringstream message;
    message << "ScenarioOptions::scan_period_seconds = " << scan_period_seconds
            << "; must be finite and > 0";
    throw core::InvalidOptions(message.str());
  }
}

ScenarioRun RunScenario(const sensors::RayTracer& scene, const ScenarioOptions& options,
                        std::uint64_t seed, std::span<const Walker> walkers) {
  options.Validate();
  const std::vector<PathSample> path = MakeScenarioPath(options.path, options.path_options);
  WheelOdometry odometry(options.geometry, options.odometry, path.front().pose,
                         core::DeriveSeed(seed, "odometry"));
  const sensors::LrfSimulator lrf(options.lrf, options.lrf_options);
  core::Rng lrf_rng(core::DeriveSeed(seed, "lrf"));

  ScenarioRun run;
  run.odometry_turn_skid_fraction = odometry.turn_skid_fraction();
  double next_scan_time = path.front().time_seconds;
  const double epsilon = 1e-9;
  for (size_t k = 0; k < path.size(); ++k) {
    if (k > 0) odometry.Step(path[k - 1].pose, path[k].pose);
    const double time = path[k].time_seconds;
    if (time + epsilon < next_scan_time) continue;
    next_scan_time += options.scan_period_seconds;
    ScenarioFrame frame;
    frame.time_seconds = time;
    frame.truth = path[k].pose;
    frame.odometry = odometry.pose();
    if (walkers.empty()) {
      frame.scan = lrf.Simulate(scene, frame.truth, options.sensor_height_meters, time, lrf_rng);
      frame.walker_beams.assign(frame.scan.size(), false);
    } else {
      const WalkersInScene with_walkers(scene, walkers, time);
      frame.scan =
          lrf.Simulate(with_walkers, frame.truth, options.sensor_height_meters, time, lrf_rng);
      frame.walker_beams =
          WalkerBeamMask(frame.scan, frame.truth, walkers, 0.1, options.sensor_height_meters);
    }
    run.frames.push_back(std::move(frame));
  }
  return run;
}

std::vector<double> PositionErrors(std::span<const core::Pose2> estimate,
                                   std::span<const core::Pose2> truth) {
  if (estimate.size() != truth.size()) {
    throw core::InvalidInput("PositionErrors: " + std::to_string(estimate.size()) +
                             " estimates for " + std::to_string(truth.size()) + " true poses");
  }
  std::vector<double> errors(estimate.size());
  for (size_t i = 0; i < estimate.size(); ++i) {
    errors[i] = estimate[i].TranslationDistance(truth[i]);
  }
  return errors;
}

ErrorSummary SummarizeErrors(std::span<const double> errors) {
  ErrorSummary summary;
  if (errors.empty()) return summary;
  double sum = 0.0;
  for (double e : errors) {
    sum += e;
    summary.max_meters = std::max(summary.max_meters, e);
  }
  summary.mean_meters = sum / static_cast<double>(errors.size());
  double squares = 0.0;
  for (double e : errors) squares += (e - summary.mean_meters) * (e - summary.mean_meters);
  summary.sd_meters = std::sqrt(squares / static_cast<double>(errors.size()));
  return summary;
}

}  // namespace omnilrf::world
