#include "experiments/sweep/merge.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "experiments/io/atomic_file.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/sweep/run.h"
#include "models/core/error.h"

namespace omnilrf::experiments::sweep {
namespace fs = std::filesystem;
namespace {

nlohmann::json ParseJsonFile(const std::string& path) {
  try {
    return nlohmann::json::parse(io::ReadFile(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw core::DataError(path, 0, std::string("not JSON: ") + e.what());
  }
}

std::string ListIds(const std::vector<std::string>& ids) {
  std::string text;
  const size_t shown = std::min<size_t>(ids.size(), 10);
  for (size_t k = 0; k < shown; ++k) text += (k ? ", " : "") + ids[k];
  if (ids.size() > shown) text += " and " + std::to_string(ids.size() - shown) + " more";
  return text;
}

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

}  // namespace

CollectedSweep CollectTasks(const std::vector<std::string>& dirs,
                            const std::function<void(double)>& progress) {
  if (dirs.empty()) throw core::InvalidOptions("merge: no folder given");
  std::vector<std::string> files;
  std::optional<SweepSpec> spec;
  std::string spec_source;
  std::set<fs::path> seen_dirs;
  for (const std::string& dir : dirs) {
    if (!fs::is_directory(dir)) throw core::DataError(dir, 0, "not a folder");
    if (!seen_dirs.insert(fs::weakly_canonical(dir)).second) {
      throw core::DataError(dir, 0, "folder given twice");
    }
    const std::string spec_file = SpecFilePath(dir);
    if (fs::is_regular_file(spec_file)) {
      SweepSpec s = SweepSpec::Load(spec_file);
      if (!spec) {
        spec = std::move(s);
        spec_source = spec_file;
      } else if (s.Hash() != spec->Hash()) {
        throw core::DataError(spec_file, 0,
                              "another sweep than " + spec_source + " (spec hash " + s.Hash() +
                                  ", expected " + spec->Hash() + ")");
      }
    }
    std::vector<std::string> dir_files;
    const fs::path tasks_dir = fs::path(dir) / "tasks";
    if (fs::is_directory(tasks_dir)) {
      for (const fs::directory_entry& entry : fs::directory_iterator(tasks_dir)) {
        const std::string name = entry.path().filename().string();
        // Skip the temporaries of a writer still at work (atomic_file.h names them ".*").
        if (entry.is_regular_file() && entry.path().extension() == ".json" && name[0] != '.') {
          dir_files.push_back(entry.path().string());
        }
      }
    }
    std::sort(dir_files.begin(), dir_files.end());
    files.insert(files.end(), dir_files.begin(), dir_files.end());
  }

  std::vector<nlohmann::json> documents(files.size());
  std::map<std::string, size_t> by_id;  // task id → index into files
  for (size_t k = 0; k < files.size(); ++k) {
    const std::string& file = files[k];
    nlohmann::json document = ParseJsonFile(file);
    if (!document.is_object() || document.value("format", "") != kTaskFormat) {
      throw core::DataError(file, 0,
                            std::string("not a sweep task file (format ") + kTaskFormat + ")");
    }
    if (!document.contains("spec") || !document.contains("id") || !document.contains("result")) {
      throw core::DataError(file, 0, "a sweep task file needs 'id', 'spec' and 'result'");
    }
    const SweepSpec task_spec = SweepSpec::FromJson(document["spec"], file);
    if (!spec) {
      spec = task_spec;
      spec_source = file;
    } else if (task_spec.Hash() != spec->Hash()) {
      throw core::DataError(file, 0,
                            "a task of another sweep than " + spec_source + " (spec hash " +
                                task_spec.Hash() + ", expected " + spec->Hash() + ")");
    }
    const std::string id = document["id"].is_string() ? document["id"].get<std::string>() : "";
    if (fs::path(file).stem().string() != id) {
      throw core::DataError(file, 0, "holds task '" + id + "', not the one its name says");
    }
    if (const auto it = by_id.find(id); it != by_id.end()) {
      throw core::DataError(
          file, 0, "task " + id + " is present twice: " + files[it->second] + " and " + file);
    }
    by_id[id] = k;
    documents[k] = std::move(document);
    if (progress) progress(static_cast<double>(k + 1) / static_cast<double>(files.size()));
  }
  if (!spec) {
    std::string list;
    for (const std::string& dir : dirs) list += (list.empty() ? "" : " ") + dir;
    throw core::DataError(list, 0, "no sweep-spec.json and no tasks/*.json: nothing to merge");
  }

  CollectedSweep sweep;
  sweep.spec = *spec;
  sweep.tasks = ExpandTasks(sweep.spec);
  std::vector<std::string> missing;
  std::set<std::string> known;
  for (const SweepTask& task : sweep.tasks) {
    known.insert(task.id);
    const auto it = by_id.find(task.id);
    if (it == by_id.end()) {
      missing.push_back(task.id);
      continue;
    }
    sweep.documents.push_back(documents[it->second]);
    sweep.files.push_back(files[it->second]);
  }
  for (const auto& [id, k] : by_id) {
    if (!known.count(id)) throw core::DataError(files[k], 0, "task " + id + " is not in the sweep");
  }
  if (!missing.empty()) {
    throw core::DataError(
        spec_source, 0,
        std::to_string(missing.size()) + " of " + std::to_string(sweep.tasks.size()) +
            " tasks missing: " + ListIds(missing) + " (run each with `omnilrf sweep --spec " +
            (fs::path(spec_source).filename() == "sweep-spec.json" ? spec_source : "SPEC") +
            " --task ID`, or its --shard again)");
  }
  return sweep;
}

SweepTables BuildSweepTables(const CollectedSweep& sweep) {
  SweepTables out;
  std::vector<metrics::BasinSolverResult> results;
  for (size_t k = 0; k < sweep.tasks.size(); ++k) {
    results.push_back(
        metrics::BasinResultFromJson(sweep.documents[k].at("result"), sweep.files[k]));
  }
  const char* kFar = "success at (1.0 m, 30 deg)";
  const char* kNear = "success at (0.3 m, 10 deg)";

  io::Table trials;
  trials.columns = {"task",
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
  io::Table timing;
  timing.columns = {"task", "threads", "task wall time (s)", "median time per match (ms)",
                    "mean time per match (ms)"};
  double total_seconds = 0.0;
  for (size_t k = 0; k < sweep.tasks.size(); ++k) {
    const SweepTask& t = sweep.tasks[k];
    const metrics::BasinSolverResult& r = results[k];
    trials.AddRow({t.id, t.log, std::int64_t{t.stride}, t.solver, t.options,
                   static_cast<std::int64_t>(t.seed), std::int64_t{r.pairs}, r.grid_average,
                   RateAt(r, 1.0, 30.0), RateAt(r, 0.3, 10.0), std::int64_t{r.errors}});
    const nlohmann::json& task_timing =
        sweep.documents[k].value("timing", nlohmann::json::object());
    const double seconds = task_timing.value("wall_time_seconds", 0.0);
    total_seconds += seconds;
    timing.AddRow({t.id, task_timing.value("threads", std::int64_t{0}), seconds,
                   r.median_ms_per_pair, r.mean_ms_per_pair});
    if (r.errors > 0) {
      out.failures.push_back(
          t.id + ": " + std::to_string(r.errors) + " of " +
          std::to_string(r.pairs * static_cast<int>(r.cells.size())) +
          " matches threw; first: " + sweep.documents[k].value("first_error", std::string("?")));
    }
  }

  // One summary row per (log, solver configuration): the spec's tasks run seeds innermost.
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
  struct Group {
    std::string log, solver, options;
    std::vector<size_t> tasks;
  };
  std::vector<Group> groups;
  for (size_t k = 0; k < sweep.tasks.size(); ++k) {
    const SweepTask& t = sweep.tasks[k];
    if (groups.empty() || groups.back().log != t.log || groups.back().solver != t.solver ||
        groups.back().options != t.options) {
      groups.push_back({t.log, t.solver, t.options, {}});
    }
    groups.back().tasks.push_back(k);
  }
  for (const Group& g : groups) {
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
    const SweepTask& first = sweep.tasks[g.tasks.front()];
    summary.AddRow({g.log, std::int64_t{first.stride}, g.solver, g.options,
                    static_cast<std::int64_t>(g.tasks.size()),
                    std::int64_t{results[g.tasks.front()].pairs}, mean, stddev, low, high, far / n,
                    near / n, errors});
  }

  // The figure: per (log, solver name), grid average against the first option whose values vary
  // and are numbers (else the configuration's number), every seed as a marker and their mean as
  // a line.
  out.figure.title = "Sweep: grid average per configuration (" +
                     std::to_string(sweep.spec.seeds.size()) + " seeds each)";
  out.figure.y_label = "grid average (success rate)";
  std::string x_label;
  std::map<std::pair<std::string, std::string>, std::vector<size_t>> series_groups;
  std::vector<std::pair<std::string, std::string>> series_order;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const std::pair<std::string, std::string> key{groups[gi].log, groups[gi].solver};
    if (!series_groups.count(key)) series_order.push_back(key);
    series_groups[key].push_back(gi);
  }
  bool mixed_axes = false;
  for (const auto& key : series_order) {
    const std::vector<size_t>& members = series_groups[key];
    std::string axis_key;
    std::vector<double> axis_values;
    if (members.size() > 1) {
      const auto first_options = SplitOptions(groups[members[0]].options);
      for (size_t o = 0; o < first_options.size() && axis_key.empty(); ++o) {
        std::vector<double> values;
        bool numeric = true, varies = false;
        for (size_t gi : members) {
          const auto options = SplitOptions(groups[gi].options);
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
          axis_key = first_options[o].first;
          axis_values = values;
        }
      }
    }
    if (axis_key.empty()) {
      axis_key = "configuration (number)";
      for (size_t m = 0; m < members.size(); ++m) axis_values.push_back(static_cast<double>(m + 1));
    }
    if (!x_label.empty() && x_label != axis_key) mixed_axes = true;
    x_label = axis_key;
    const std::string label = fs::path(key.first).filename().string() + " " + key.second;
    figures::PlotSeries mean_series{.label = label + " (mean)",
                                    .style = figures::PlotSeries::Style::kLineMarkers};
    figures::PlotSeries seed_series{.label = label + " (each seed)",
                                    .style = figures::PlotSeries::Style::kMarkers};
    for (size_t m = 0; m < members.size(); ++m) {
      const Group& g = groups[members[m]];
      double sum = 0.0;
      for (size_t k : g.tasks) {
        seed_series.x.push_back(axis_values[m]);
        seed_series.y.push_back(results[k].grid_average);
        sum += results[k].grid_average;
      }
      mean_series.x.push_back(axis_values[m]);
      mean_series.y.push_back(sum / static_cast<double>(g.tasks.size()));
    }
    out.figure.series.push_back(std::move(mean_series));
    out.figure.series.push_back(std::move(seed_series));
  }
  out.figure.x_label = mixed_axes ? "swept option (see sweep.md)" : x_label;
  // Room on both sides, so that the first and last configuration are not drawn on the frame.
  // and room above the data for the legend (drawn in the top right corner).
  double x_low = 1e300, x_high = -1e300, y_low = 1e300, y_high = -1e300;
  for (const figures::PlotSeries& series : out.figure.series) {
    for (size_t k = 0; k < series.x.size(); ++k) {
      x_low = std::min(x_low, series.x[k]);
      x_high = std::max(x_high, series.x[k]);
      y_low = std::min(y_low, series.y[k]);
      y_high = std::max(y_high, series.y[k]);
    }
  }
  if (x_low <= x_high) {
    const double x_margin = x_high > x_low ? 0.06 * (x_high - x_low) : 1.0;
    out.figure.x_min = x_low - x_margin;
    out.figure.x_max = x_high + x_margin;
    const double y_span = std::max(y_high - y_low, 0.02);
    out.figure.y_min = y_low - 0.1 * y_span;
    out.figure.y_max =
        y_high + (0.15 + 0.09 * static_cast<double>(out.figure.series.size())) * y_span;
  }

  io::ResultTable& r = out.results;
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
  r.status = out.failures.empty() ? "ok" : "ok (matches that threw: see sweep.md)";

  io::ResultTable& tr = out.timing;
  tr.id = "sweep-timing";
  tr.title = "Sweep timing per task (not reproducible: machine and load dependent)";
  tr.table = std::move(timing);
  tr.config = {{"spec_hash", sweep.spec.Hash()}};
  tr.seeds = sweep.spec.seeds;
  tr.notes = {
      "Wall time of each task as run (threads as given by --threads); time per match "
      "includes preparing the reference."};
  tr.timing_columns = {"task wall time (s)", "median time per match (ms)",
                       "mean time per match (ms)"};
  tr.wall_time_seconds = total_seconds;

  std::string& md = out.markdown;
  md = "# " + r.title + "\n\n";
  for (const std::string& note : r.notes) md += note + "\n\n";
  md += "## Grid average over seeds\n\n" + io::TableToMarkdown(r.table) + "\n";
  md += "![" + r.figure_captions[0] + "](" + r.figures[0] + ")\n\n";
  md += "## Tasks\n\n" + io::TableToMarkdown(*r.trials) + "\n";
  md += "## Failures\n\n";
  if (out.failures.empty()) md += "No match threw.\n";
  for (const std::string& line : out.failures) md += "- " + line + "\n";
  return out;
}

std::vector<std::string> WriteSweepTables(const SweepTables& tables, const std::string& out_dir) {
  const fs::path dir(out_dir);
  io::WriteResultFiles(tables.results, out_dir);
  io::WriteResultFiles(tables.timing, out_dir);
  io::WriteFileAtomically((dir / "sweep.md").string(), tables.markdown);
  figures::WritePlotPng((dir / tables.results.figures[0]).string(), tables.figure);
  return {"sweep.json",
          "sweep.csv",
          "sweep-trials.csv",
          "sweep.md",
          tables.results.figures[0],
          "sweep-timing.json",
          "sweep-timing.csv"};
}

}  // namespace omnilrf::experiments::sweep
