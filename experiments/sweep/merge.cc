#include "experiments/sweep/merge.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "experiments/io/atomic_file.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/sweep/merge_passes.h"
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
  const std::vector<metrics::BasinSolverResult> results = merge_passes::TaskResults(sweep);
  merge_passes::TaskRows rows = merge_passes::TaskTables(sweep, results);
  const std::vector<merge_passes::Configuration> configurations =
      merge_passes::GroupConfigurations(sweep.tasks);
  io::Table summary = merge_passes::SummaryTable(sweep.tasks, results, configurations);
  SweepTables out;
  out.figure = merge_passes::SweepFigure(sweep.spec, configurations, results);
  out.failures = std::move(rows.failures);
  out.results = merge_passes::ResultsOf(sweep, std::move(summary), std::move(rows.trials),
                                        !out.failures.empty());
  out.timing = merge_passes::TimingOf(sweep.spec, std::move(rows.timing), rows.total_seconds);
  out.markdown = merge_passes::SweepMarkdown(out.results, out.failures);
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
