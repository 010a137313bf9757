#include "experiments/sweep/merge_passes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "experiments/metrics/basin_json.h"

namespace omnilrf::experiments::sweep::merge_passes {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFar = "success at (1.0 m, 30 deg)";
constexpr const char* kNear = "success at (0.3 m, 10 deg)";

double RateAt(const metrics::BasinSolverResult& result, double t_m, double r_deg) {
  const metrics::BasinCell* c = result.Cell(t_m, r_deg);
  return c ? c->success_rate : std::nan("");
}

// "k=v,k2=w" → [(k, v), (k2, w)].
std::vector<std::pair<std::string, std::string>> SplitOptions(const std::string& options) {
  std::vector<std::pair<std::string, std::string>> out;
  size_t start = 0;
  while (start < options.size()) {
    size_t end = options.find(',', start);
    if (end == std::string::npos) end = options.size();
    const std::string item = options.substr(start, end - start);
    const size_t eq = item.find('=');
    out.push_back({item.substr(0, eq), eq == std::string::npos ? "" : item.substr(eq + 1)});
    start = end + 1;
  }
  return out;
}

bool ParseDouble(const std::string& text, double* value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

// Room on both sides, so that the first and last configuration are not drawn on the frame,
// and room above the data for the legend (drawn in the top right corner).
void SetFigureLimits(figures::PlotSpec* figure) {
  double x_low = 1e300, x_high = -1e300, y_low = 1e300, y_high = -1e300;
  for (const figures::PlotSeries& series : figure->series) {
    for (size_t k = 0; k < series.x.size(); ++k) {
      x_low = std::min(x_low, series.x[k]);
      x_high = std::max(x_high, series.x[k]);
      y_low = std::min(y_low, series.y[k]);
      y_high = std::max(y_high, series.y[k]);
    }
  }
  if (x_low > x_high) return;
  const double x_margin = x_high > x_low ? 0.06 * (x_high - x_low) : 1.0;
  figure->x_min = x_low - x_margin;
  figure->x_max = x_high + x_margin;
  const double y_span = std::max(y_high - y_low, 0.02);
  figure->y_min = y_low - 0.1 * y_span;
  figure->y_max = y_high + (0.15 + 0.09 * static_cast<double>(figure->series.size())) * y_span;
}

}  // namespace

std::vector<metrics::BasinSolverResult> TaskResults(const CollectedSweep& sweep) {
  std::vector<metrics::BasinSolverResult> results;
  for (size_t k = 0; k < sweep.tasks.size(); ++k) {
    results.push_back(
        metrics::BasinResultFromJson(sweep.documents[k].at("result"), sweep.files[k]));
  }
  return results;
}

TaskRows TaskTables(const CollectedSweep& sweep,
                    const std::vector<metrics::BasinSolverResult>& results) {
  TaskRows out;
  out.trials.columns = {"task",
                        "log",
                        "stride",
                        "solver",
                        "options",
                        "seed",
                        "pairs",
                        "grid average (success rate, 36 cells)",
                        kFar,
                        kNear,
                        "matches that threw"};
  out.timing.columns = {"task", "threads", "task wall time (s)", "median time per match (ms)",
                        "mean time per match (ms)"};
  for (size_t k = 0; k < sweep.tasks.size(); ++k) {
    const SweepTask& t = sweep.tasks[k];
    const metrics::BasinSolverResult& r = results[k];
    out.trials.AddRow({t.id, t.log, std::int64_t{t.stride}, t.solver, t.options,
                       static_cast<std::int64_t>(t.seed), std::int64_t{r.pairs}, r.grid_average,
                       RateAt(r, 1.0, 30.0), RateAt(r, 0.3, 10.0), std::int64_t{r.errors}});
    const nlohmann::json& task_timing =
        sweep.documents[k].value("timing", nlohmann::json::object());
    const double seconds = task_timing.value("wall_time_seconds", 0.0);
    out.total_seconds += seconds;
    out.timing.AddRow({t.id, task_timing.value("threads", std::int64_t{0}), seconds,
                       r.median_ms_per_pair, r.mean_ms_per_pair});
    if (r.errors > 0) {
      out.failures.push_back(
          t.id + ": " + std::to_string(r.errors) + " of " +
          std::to_string(r.pairs * static_cast<int>(r.cells.size())) +
          " matches threw; first: " + sweep.documents[k].value("first_error", std::string("?")));
    }
  }
  return out;
}

std::vector<Configuration> GroupConfigurations(const std::vector<SweepTask>& tasks) {
  std::vector<Configuration> groups;
  for (size_t k = 0; k < tasks.size(); ++k) {
    const SweepTask& t = tasks[k];
    if (groups.empty() || groups.back().log != t.log || groups.back().solver != t.solver ||
        groups.back().options != t.options) {
      groups.push_back({t.log, t.solver, t.options, {}});
    }
    groups.back().tasks.push_back(k);
  }
  return groups;
}

io::Table SummaryTable(const std::vector<SweepTask>& tasks,
                       const std::vector<metrics::BasinSolverResult>& results,
                       const std::vector<Configuration>& configurations) {
  io::Table summary;
  summary.columns = {"log",
                     "stride",
                     "solver",
                     "options",
                     "seeds",
                     "pairs",
                     "grid average (mean over seeds)",
                     "grid average (std over seeds)",
                     "grid average (min over seeds)",
                     "grid average (max over seeds)",
                     std::string(kFar) + " (mean over seeds)",
                     std::string(kNear) + " (mean over seeds)",
                     "matches that threw"};
  for (const Configuration& g : configurations) {
    double sum = 0.0, far = 0.0, near = 0.0, low = 1e300, high = -1e300;
    std::int64_t errors = 0;
    for (size_t k : g.tasks) {
      sum += results[k].grid_average;
      far += RateAt(results[k], 1.0, 30.0);
      near += RateAt(results[k], 0.3, 10.0);
      low = std::min(low, results[k].grid_average);
      high = std::max(high, results[k].grid_average);
      errors += results[k].errors;
    }
    const double n = static_cast<double>(g.tasks.size());
    const double mean = sum / n;
    double squares = 0.0;
    for (size_t k : g.tasks)
      squares += (results[k].grid_average - mean) * (results[k].grid_average - mean);
    const double stddev = g.tasks.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
    const SweepTask& first = tasks[g.tasks.front()];
    summary.AddRow({g.log, std::int64_t{first.stride}, g.solver, g.options,
                    static_cast<std::int64_t>(g.tasks.size()),
                    std::int64_t{results[g.tasks.front()].pairs}, mean, stddev, low, high, far / n,
                    near / n, errors});
  }
  return summary;
}

SweepAxis SweptOption(const std::vector<Configuration>& configurations,
                      const std::vector<size_t>& members) {
  SweepAxis axis;
  if (members.size() > 1) {
    const auto first_options = SplitOptions(configurations[members[0]].options);
    for (size_t o = 0; o < first_options.size() && axis.key.empty(); ++o) {
      std::vector<double> values;
      bool numeric = true, varies = false;
      for (size_t gi : members) {
        const auto options = SplitOptions(configurations[gi].options);
        double v = 0.0;
        if (o >= options.size() || options[o].first != first_options[o].first ||
            !ParseDouble(options[o].second, &v)) {
          numeric = false;
          break;
        }
        varies |= !values.empty() && v != values.front();
        values.push_back(v);
      }
      if (numeric && varies) {
        axis.key = first_options[o].first;
        axis.values = values;
      }
    }
  }
  if (axis.key.empty()) {
    axis.key = "configuration (number)";
    for (size_t m = 0; m < members.size(); ++m) axis.values.push_back(static_cast<double>(m + 1));
  }
  return axis;
}

figures::PlotSpec SweepFigure(const SweepSpec& spec,
                              const std::vector<Configuration>& configurations,
                              const std::vector<metrics::BasinSolverResult>& results) {
  figures::PlotSpec figure;
  figure.title = "Sweep: grid average per configuration (" + std::to_string(spec.seeds.size()) +
                 " seeds each)";
  figure.y_label = "grid average (success rate)";
  std::string x_label;
  std::map<std::pair<std::string, std::string>, std::vector<size_t>> series_groups;
  std::vector<std::pair<std::string, std::string>> series_order;
  for (size_t gi = 0; gi < configurations.size(); ++gi) {
    const std::pair<std::string, std::string> key{configurations[gi].log,
                                                  configurations[gi].solver};
    if (!series_groups.count(key)) series_order.push_back(key);
    series_groups[key].push_back(gi);
  }
  bool mixed_axes = false;
  for (const auto& key : series_order) {
    const std::vector<size_t>& members = series_groups[key];
    const SweepAxis axis = SweptOption(configurations, members);
    if (!x_label.empty() && x_label != axis.key) mixed_axes = true;
    x_label = axis.key;
    const std::string label = fs::path(key.first).filename().string() + " " + key.second;
    figures::PlotSeries mean_series{.label = label + " (mean)",
                                    .style = figures::PlotSeries::Style::kLineMarkers};
    figures::PlotSeries seed_series{.label = label + " (each seed)",
                                    .style = figures::PlotSeries::Style::kMarkers};
    for (size_t m = 0; m < members.size(); ++m) {
      const Configuration& g = configurations[members[m]];
      double sum = 0.0;
      for (size_t k : g.tasks) {
        seed_series.x.push_back(axis.values[m]);
        seed_series.y.push_back(results[k].grid_average);
        sum += results[k].grid_average;
      }
      mean_series.x.push_back(axis.values[m]);
      mean_series.y.push_back(sum / static_cast<double>(g.tasks.size()));
    }
    figure.series.push_back(std::move(mean_series));
    figure.series.push_back(std::move(seed_series));
  }
  figure.x_label = mixed_axes ? "swept option (see sweep.md)" : x_label;
  SetFigureLimits(&figure);
  return figure;
}

io::ResultTable ResultsOf(const CollectedSweep& sweep, io::Table summary, io::Table trials,
                          bool any_failure) {
  io::ResultTable r;
  r.id = "sweep";
  r.title = "Sweep of the convergence basin: " + std::to_string(sweep.tasks.size()) +
            " tasks (spec " + sweep.spec.Hash() + ")";
  r.table = std::move(summary);
  r.trials = std::move(trials);
  r.config = sweep.spec.ToJson();
  r.config["spec_hash"] = sweep.spec.Hash();
  r.seeds = sweep.spec.seeds;
  r.figures = {"sweep-grid-average.png"};
  r.figure_captions = {
      "Grid average (mean success rate over the 36 cells of initial error) "
      "per configuration; markers: each seed, line: their mean"};
  r.notes = {
      "Convergence-basin protocol of ../shared/data/README.md (experiments/metrics/basin.h) per "
      "task; each task is seeded from its own seed (core::DeriveSeed per trial), so the numbers "
      "do not depend on how the sweep was split, on the thread count or on the machine.",
      "Timing (wall time per task, time per match) is in sweep-timing.json and sweep-timing.csv, "
      "kept apart so that runs can be compared byte for byte."};
  r.status = any_failure ? "ok (matches that threw: see sweep.md)" : "ok";
  return r;
}

io::ResultTable TimingOf(const SweepSpec& spec, io::Table timing, double total_seconds) {
  io::ResultTable tr;
  tr.id = "sweep-timing";
  tr.title = "Sweep timing per task (not reproducible: machine and load dependent)";
  tr.table = std::move(timing);
  tr.config = {{"spec_hash", spec.Hash()}};
  tr.seeds = spec.seeds;
  tr.notes = {
      "Wall time of each task as run (threads as given by --threads); time per match "
      "includes preparing the reference."};
  tr.timing_columns = {"task wall time (s)", "median time per match (ms)",
                       "mean time per match (ms)"};
  tr.wall_time_seconds = total_seconds;
  return tr;
}

std::string SweepMarkdown(const io::ResultTable& results,
                          const std::vector<std::string>& failures) {
  const io::ResultTable& r = results;
  std::string md = "# " + r.title + "\n\n";
  for (const std::string& note : r.notes) md += note + "\n\n";
  md += "## Grid average over seeds\n\n" + io::TableToMarkdown(r.table) + "\n";
  md += "![" + r.figure_captions[0] + "](" + r.figures[0] + ")\n\n";
  md += "## Tasks\n\n" + io::TableToMarkdown(*r.trials) + "\n";
  md += "## Failures\n\n";
  if (failures.empty()) md += "No match threw.\n";
  for (const std::string& line : failures) md += "- " + line + "\n";
  return md;
}

}  // namespace omnilrf::experiments::sweep::merge_passes
