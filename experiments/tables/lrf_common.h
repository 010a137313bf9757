// Shared measurement code of the laser experiments (thesis §5.2.1): a stationary LRF in a scene
// takes N scans; the tables count returns per beam and the figures compute Eq. 5.2 errors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "experiments/io/result_table.h"
#include "experiments/metrics/lrf_accuracy.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/lrf_spec.h"

namespace omnilrf::experiments::tables {

struct StationaryRun {
  std::string scene;
  std::string sensor;
  double sensor_height_meters = 0.0;
  std::vector<sensors::LaserScan> scans;
  std::vector<int> returns_per_beam;
  metrics::AcceptanceSummary acceptance;
};

// `scans` scans of `sensor_name` at the scene's measurement pose. An empty sensor name takes the
// scene's own sensor. The seed is derived from (base_seed, scene, sensor) only, so every
// experiment that measures the same setup (a table, its figure, Table 5.3) sees the same scans.
StationaryRun RunStationary(const std::string& scene_name, const std::string& sensor_name,
                            int scans, std::uint64_t base_seed);

// Tables 5.1/5.2: rows "0", "1-99", "100" (for N = 100 scans) with beam counts and shares.
io::Table AcceptanceTable(const metrics::AcceptanceSummary& acceptance);

}  // namespace omnilrf::experiments::tables
