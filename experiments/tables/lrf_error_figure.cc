#include "experiments/tables/lrf_error_figure.h"

#include <filesystem>

#include "experiments/figures/plot.h"
#include "experiments/metrics/lrf_accuracy.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables::lrf_error {
namespace {

constexpr double kSensorHeightMeters = 0.60;  // the thesis measured in the 60 cm plane

}  // namespace

io::ResultTable ErrorAgainstDistance(const ErrorSetup& setup, const RunContext& context) {
  const std::vector<int> sample_counts =
      context.quick ? std::vector<int>{100, 650} : std::vector<int>{100, 200, 300, 400, 500, 650};
  const sensors::LrfSimulator simulator(sensors::LrfSpec::ByName(setup.sensor));
  io::ResultTable result;
  result.table.columns = {"distance (m)"};
  for (int n : sample_counts)
    result.table.columns.push_back("error, " + std::to_string(n) + " samples (%)");
  result.table.columns.push_back("returned (% of 650 shots)");
  std::vector<figures::PlotSeries> series;
  for (int n : sample_counts) {
    series.push_back({.label = std::to_string(n) + " samples",
                      .style = figures::PlotSeries::Style::kLineMarkers});
  }
  for (size_t d = 0; d < setup.distances_meters.size(); ++d) {
    const double distance = setup.distances_meters[d];
    const world::Scene wall = world::MakeWallScene(distance);
    std::vector<io::Cell> row{distance};
    int returned_of_650 = 0;
    for (size_t k = 0; k < sample_counts.size(); ++k) {
      // Independent draws per (distance, sample count), seeded from their values.
      core::Rng rng(core::DeriveSeed(context.seed, setup.id + "/" + std::to_string(d),
                                     static_cast<std::uint64_t>(sample_counts[k])));
      std::vector<double> readings;
      for (int s = 0; s < sample_counts[k]; ++s) {
        const double r =
            simulator.SimulateBeam(wall, Eigen::Vector2d::Zero(), 0.0, kSensorHeightMeters, rng);
        if (std::isfinite(r)) readings.push_back(r);
      }
      if (sample_counts[k] == 650) returned_of_650 = static_cast<int>(readings.size());
      const double error = metrics::RelativeErrorPercent(readings);
      row.push_back(error);
      series[k].x.push_back(distance);
      series[k].y.push_back(error);
    }
    row.push_back(100.0 * returned_of_650 / 650.0);
    result.table.AddRow(std::move(row));
    context.progress(static_cast<double>(d + 1) /
                     static_cast<double>(setup.distances_meters.size()));
  }
  const std::string figure = setup.id + "-error.png";
  figures::WritePlotPng((std::filesystem::path(context.out_dir) / figure).string(),
                        figures::PlotSpec{.title = setup.title,
                                          .x_label = "distance to a matte wall (m)",
                                          .y_label = "error, Eq. 5.2 (%)",
                                          .series = series,
                                          .y_min = 0.0});
  result.figures = {figure};
  result.figure_captions = {setup.title + " (" + setup.sensor +
                            ", sensor at 0.60 m, beam along "
                            "the wall normal)"};
  result.config = {{"sensor", setup.sensor},
                   {"sensor_height_meters", kSensorHeightMeters},
                   {"distances_meters", setup.distances_meters},
                   {"sample_counts", sample_counts},
                   {"wall_material", "matte"}};
  result.seeds = {context.seed};
  result.notes = {
      "Eq. 5.2 as printed, Σ(data − mean)/n · 100 %/mean, is identically zero; we compute the "
      "mean absolute deviation relative to the mean, Σ|data − mean|/n · 100 %/mean. For Gaussian "
      "noise this is 0.80 σ/r."};
  return result;
}

std::vector<double> Range(double from, double to, double step) {
  std::vector<double> values;
  for (int i = 0; from + i * step <= to + 1e-9; ++i) values.push_back(from + i * step);
  return values;
}

}  // namespace omnilrf::experiments::tables::lrf_error
