// real-basin-logs: the convergence basin of the default scan matchers on every CARMEN log in the
// data folder (data_dir/carmen/*.log, *.log.gz) — the shared logs and any a user adds — each at
// the stride that gives it at least kMinPairsForStride pairs, so a log nobody tuned on is measured
// the same way as intel and aces. One row per log and solver: grid average, the (1 m, 30°) cell,
// the ceiling (success started at the truth), the median time per pair, and the gap to
// `correlative`'s grid average on the same pairs. Without --full each log gives its first
// kSamplePairs pairs at that stride (labelled), so the main job stays quick.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/figures/plot.h"
#include "experiments/io/carmen_log.h"
#include "experiments/tables/real_basin.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

constexpr int kMinPairsForStride = 200;  // --full: the stride leaves at least this many pairs
constexpr int kSamplePairs = 40;         // the default run: the first pairs at that stride
constexpr int kQuickSamplePairs = 6;
constexpr double kFastMsPerPair = 0.5;    // issue 21's time bound per pair
constexpr double kGridAverageGap = 0.01;  // … and grid-average gap to correlative

bool IsCarmenLog(const fs::path& path) {
  const std::string name = path.filename().string();
  return name.ends_with(".log") || name.ends_with(".log.gz");
}

// The logs of data_dir/carmen, by name.
std::vector<fs::path> CarmenLogs(const fs::path& folder) {
  std::vector<fs::path> logs;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && IsCarmenLog(entry.path())) logs.push_back(entry.path());
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

// The largest stride whose pairs (i, i+1), i = 0, k, 2k, … number at least kMinPairsForStride (1
// when the log has fewer scans).
int StrideFor(size_t scans) {
  if (scans < 2) return 1;
  return std::max(1, static_cast<int>((scans - 1) / kMinPairsForStride));
}

io::ResultTable RunOnEveryLog(const RunContext& context) {
  const std::string folder = "carmen";
  if (!RealDataPresent(context, folder)) return RealDataNotFound(context, folder);
  const std::vector<fs::path> logs = CarmenLogs(fs::path(context.data_dir) / folder);
  if (logs.empty()) return RealDataNotFound(context, folder + "/*.log.gz");

  io::ResultTable r;
  r.table.columns = {"log",
                     "scans",
                     "stride",
                     "pairs",
                     "solver",
                     "grid average (success rate, 36 cells)",
                     "success at (1.0 m, 30 deg)",
                     "success started at the truth (0 m, 0 deg): the ceiling",
                     "median time per pair (ms)",
                     "grid average minus correlative's",
                     "within 0.01 of correlative at <= 0.5 ms per pair"};
  r.timing_columns = {"median time per pair (ms)",
                      "within 0.01 of correlative at <= 0.5 ms per pair"};
  const std::vector<real_basin::SolverSpec>& specs = real_basin::DefaultSolvers();
  std::vector<figures::PlotSeries> series(specs.size());
  for (size_t k = 0; k < specs.size(); ++k) {
    series[k] = {.label = specs[k].name, .style = figures::PlotSeries::Style::kMarkers};
  }
  nlohmann::json per_log = nlohmann::json::array();
  std::vector<double> ceilings;  // per log: the best solver's success started at the truth
  const int max_pairs = context.quick ? kQuickSamplePairs : context.full ? 0 : kSamplePairs;
  for (size_t l = 0; l < logs.size(); ++l) {
    const std::string file = folder + "/" + logs[l].filename().string();
    const io::CarmenLog carmen = io::ReadCarmenLog(logs[l].string());
    const std::vector<metrics::PosedScan> scans = metrics::PosedScansOf(carmen);
    metrics::BasinProtocol protocol;
    protocol.stride = StrideFor(scans.size());
    protocol.seed = context.seed;
    protocol.max_pairs = max_pairs;
    const std::vector<metrics::BasinPair> pairs = metrics::MakeBasinPairs(scans, protocol);
    if (pairs.empty()) {
      r.notes.push_back(file + ": fewer than two scans with poses, no pair to match (skipped).");
      continue;
    }
    const std::vector<metrics::BasinSolverResult> results =
        real_basin::RunSolvers(specs, pairs, protocol, [&](double fraction) {
          context.progress((static_cast<double>(l) + fraction) / static_cast<double>(logs.size()));
        });
    const auto correlative = std::find_if(results.begin(), results.end(),
                                          [](const auto& s) { return s.name == "correlative"; });
    double ceiling = 0.0;
    for (size_t k = 0; k < results.size(); ++k) {
      const metrics::BasinSolverResult& s = results[k];
      const double gap =
          correlative == results.end() ? std::nan("") : s.grid_average - correlative->grid_average;
      const bool fast_and_accurate =
          s.median_ms_per_pair <= kFastMsPerPair && gap >= -kGridAverageGap;
      r.table.AddRow({file, static_cast<std::int64_t>(scans.size()), std::int64_t{protocol.stride},
                      static_cast<std::int64_t>(pairs.size()), s.name, s.grid_average,
                      real_basin::RateAt(s, 1.0, 30.0), real_basin::RateAt(s, 0.0, 0.0),
                      s.median_ms_per_pair, gap, std::string(fast_and_accurate ? "yes" : "no")});
      series[k].x.push_back(static_cast<double>(ceilings.size() + 1));
      series[k].y.push_back(s.grid_average);
      ceiling = std::max(ceiling, real_basin::RateAt(s, 0.0, 0.0));
    }
    ceilings.push_back(ceiling);
    per_log.push_back({{"log", file},
                       {"scans", scans.size()},
                       {"stride", protocol.stride},
                       {"pairs", pairs.size()}});
  }

  // No timing in the figure: its bytes, like the table's non-timing cells, are the seed's alone.
  std::vector<double> log_numbers(ceilings.size());
  for (size_t l = 0; l < log_numbers.size(); ++l) log_numbers[l] = static_cast<double>(l + 1);
  series.push_back({.label = "ceiling (best solver started at the truth)",
                    .x = log_numbers,
                    .y = ceilings,
                    .style = figures::PlotSeries::Style::kLine});
  const std::string figure = "real-basin-logs-grid-average.png";
  figures::PlotSpec plot{.title = "Basin on every CARMEN log: grid average per solver",
                         .x_label = "log (number in the table's order)",
                         .y_label = "grid average (success rate)",
                         .series = series,
                         .x_min = 0.5,
                         .x_max = static_cast<double>(log_numbers.size()) + 0.5,
                         .y_min = 0.0,
                         .y_max = 1.0};
  figures::WritePlotPng((fs::path(context.out_dir) / figure).string(), plot);
  r.figures = {figure};
  std::string names;
  for (size_t l = 0; l < per_log.size(); ++l) {
    names += (l ? ", " : "") + std::to_string(l + 1) + " = " + per_log[l]["log"].get<std::string>();
  }
  r.figure_captions = {"Each default solver's grid average on each log (" + names +
                       "), and the best ceiling (success started at the truth)"};
  r.notes = {"Every *.log / *.log.gz in " + folder +
                 "/ of the data folder, in name order; the protocol of real-basin-intel "
                 "(experiments/metrics/basin.h) with the stride chosen per log from its scan count "
                 "alone: the largest stride that leaves at least " +
                 std::to_string(kMinPairsForStride) +
                 " pairs (i, i+1), i = 0, stride, ... — no setting is chosen per log.",
             "Time per pair: median wall time of one match on one thread, reference preparation "
             "included, so the time column depends on the machine and its load; the last column is "
             "issue 21's bound (within " +
                 std::to_string(kGridAverageGap).substr(0, 4) +
                 " of correlative's grid average at <= " +
                 std::to_string(kFastMsPerPair).substr(0, 3) + " ms per pair)."};
  if (!context.full) {
    r.notes.push_back("Not --full: only the first " + std::to_string(max_pairs) +
                      " pairs of each log at that stride — a sample, not the reported figures "
                      "(`omnilrf reproduce --only real-basin-logs --full`).");
  }
  r.config = {{"folder", folder},
              {"logs", per_log},
              {"min_pairs_for_stride", kMinPairsForStride},
              {"max_pairs", max_pairs},
              {"solvers", [&] {
                 nlohmann::json list = nlohmann::json::array();
                 for (const real_basin::SolverSpec& s : specs) list.push_back(s.name);
                 return list;
               }()}};
  r.seeds = {context.seed};
  return r;
}

}  // namespace

Experiment RealBasinLogs() {
  return {"real-basin-logs",
          "Convergence basin of the default scan matchers on every CARMEN log in the data folder",
          RunOnEveryLog, /*cost_seconds=*/30};
}

}  // namespace omnilrf::experiments::tables
