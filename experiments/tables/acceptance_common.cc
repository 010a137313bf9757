#include "experiments/tables/acceptance_common.h"

#include <cmath>
#include <filesystem>

#include "experiments/figures/plot.h"
#include "experiments/tables/lrf_common.h"
#include "models/core/angles.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables::acceptance {
namespace {

StationaryRun Measure(const AcceptanceSetup& setup, const RunContext& context) {
  return RunStationary(setup.scene, setup.sensor, kScans, context.seed);
}

nlohmann::json Config(const StationaryRun& run) {
  return {{"scene", run.scene},
          {"sensor", run.sensor},
          {"sensor_height_meters", run.sensor_height_meters},
          {"scans", kScans},
          {"beams", run.acceptance.beams}};
}

}  // namespace

io::Table ThesisAcceptance(const std::string& beams_label, std::array<int, 3> counts,
                           std::array<double, 3> shares) {
  io::Table t;
  t.columns = {"measurement number (of 100 data)", beams_label, "share (%)"};
  const char* labels[3] = {"0", "1-99", "100"};
  for (size_t r = 0; r < 3; ++r)
    t.AddRow({std::string(labels[r]), std::int64_t{counts[r]}, shares[r]});
  return t;
}

io::ResultTable AcceptanceResult(const AcceptanceSetup& setup, const RunContext& context) {
  const StationaryRun run = Measure(setup, context);
  io::ResultTable result;
  result.table = AcceptanceTable(run.acceptance);
  result.config = Config(run);
  result.seeds = {context.seed};
  return result;
}

io::ResultTable AcceptancePerAngle(const std::string& id, const AcceptanceSetup& setup,
                                   const RunContext& context, const std::string& title) {
  const StationaryRun run = Measure(setup, context);
  io::ResultTable result;
  result.table.columns = {"beam", "angle (deg)", "returns (of 100 scans)", "share (%)"};
  figures::PlotSeries bars{.label = "returns per angle",
                           .style = figures::PlotSeries::Style::kBars};
  const auto& scan = run.scans.front();
  for (size_t i = 0; i < run.returns_per_beam.size(); ++i) {
    const double angle = core::RadiansToDegrees(scan.BeamAngle(i));
    const int returns = run.returns_per_beam[i];
    result.table.AddRow({std::int64_t(i), angle, std::int64_t{returns}, 100.0 * returns / kScans});
    bars.x.push_back(angle);
    bars.y.push_back(100.0 * returns / kScans);
  }
  const std::string figure = id + "-acceptance.png";
  figures::WritePlotPng(
      (std::filesystem::path(context.out_dir) / figure).string(),
      figures::PlotSpec{.title = title,
                        .x_label = "beam angle (deg, 0 = ahead, counter-clockwise)",
                        .y_label = "acceptance (% of 100 scans)",
                        .series = {bars},
                        .y_min = 0.0,
                        .y_max = 105.0});
  result.figures = {figure};
  result.figure_captions = {title + " — " + run.sensor + " in " + run.scene + ", " +
                            std::to_string(run.acceptance.beams) + " beams, 100 scans"};
  result.config = Config(run);
  result.seeds = {context.seed};
  return result;
}

}  // namespace omnilrf::experiments::tables::acceptance
