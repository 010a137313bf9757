#include "experiments/tables/lrf_common.h"

#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {

StationaryRun RunStationary(const std::string& scene_name, const std::string& sensor_name,
                            int scans, std::uint64_t base_seed) {
  const world::Scene scene = world::LoadScene(scene_name);
  StationaryRun run;
  run.scene = scene.name();
  run.sensor = sensor_name.empty() ? scene.sensor() : sensor_name;
  run.sensor_height_meters = scene.sensor_height_meters();
  const sensors::LrfSimulator simulator(sensors::LrfSpec::ByName(run.sensor));
  core::Rng rng(core::DeriveSeed(base_seed, "stationary/" + run.scene + "/" + run.sensor,
                                 static_cast<std::uint64_t>(scans)));
  run.scans.reserve(static_cast<size_t>(scans));
  for (int i = 0; i < scans; ++i) {
    run.scans.push_back(simulator.Simulate(scene, scene.sensor_pose(), scene.sensor_height_meters(),
                                           i * simulator.spec().scan_time_seconds, rng));
  }
  run.returns_per_beam = metrics::ReturnCountsPerBeam(run.scans);
  run.acceptance = metrics::SummarizeAcceptance(run.returns_per_beam, scans);
  return run;
}

io::Table AcceptanceTable(const metrics::AcceptanceSummary& a) {
  io::Table table;
  table.columns = {"measurement number (of " + std::to_string(a.scans) + " scans)",
                   "angles (of " + std::to_string(a.beams) + ")", "share (%)"};
  const std::string labels[3] = {"0", "1-" + std::to_string(a.scans - 1), std::to_string(a.scans)};
  for (int row = 0; row < 3; ++row) {
    table.AddRow(
        {labels[row], std::int64_t{a.beam_counts[static_cast<size_t>(row)]}, a.SharePercent(row)});
  }
  return table;
}

}  // namespace omnilrf::experiments::tables
