#include "experiments/sweep/run.h"

#include <filesystem>

#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/metrics/basin_json.h"
#include "models/core/error.h"
#include "models/core/timer.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::sweep {
namespace fs = std::filesystem;

std::string TaskFilePath(const std::string& out_dir, const std::string& id) {
  return (fs::path(out_dir) / "tasks" / (id + ".json")).string();
}

std::string SpecFilePath(const std::string& out_dir) {
  return (fs::path(out_dir) / "sweep-spec.json").string();
}

std::string ResolveLogPath(const std::string& file, const std::string& data_dir) {
  const fs::path path(file);
  if (path.is_absolute() || data_dir.empty()) return path.string();
  return (fs::path(data_dir) / path).string();
}

void CheckTasks(const std::vector<SweepTask>& tasks, const std::string& data_dir) {
  for (const SweepTask& task : tasks) {
    const std::string path = ResolveLogPath(task.log, data_dir);
    if (!fs::is_regular_file(path)) {
      throw core::DataError(
          path, 0, "log not found (a relative log is read from --data-dir " + data_dir + ")");
    }
    solvers::CreateScanMatcher(task.solver, task.options);
  }
}

const std::vector<metrics::PosedScan>& LogCache::Get(const std::string& path) {
  if (path != path_) {
    scans_.clear();
    path_.clear();
    scans_ = metrics::PosedScansOf(io::ReadCarmenLog(path));
    path_ = path;
  }
  return scans_;
}

nlohmann::json RunTask(const SweepSpec& spec, const SweepTask& task, const std::string& out_dir,
                       const TaskRunOptions& options, LogCache* cache) {
  core::Stopwatch stopwatch;
  const std::string path = ResolveLogPath(task.log, options.data_dir);
  const std::vector<metrics::PosedScan>& scans = cache->Get(path);
  metrics::BasinProtocol protocol;
  protocol.stride = task.stride;
  protocol.seed = task.seed;
  protocol.max_pairs = task.max_pairs;
  const std::vector<metrics::BasinPair> pairs = metrics::MakeBasinPairs(scans, protocol);
  if (pairs.empty()) throw core::DataError(path, 0, "fewer than two laser scans: no pair to match");
  const metrics::BasinSolverResult result = metrics::RunBasin(
      [&] { return solvers::CreateScanMatcher(task.solver, task.options); }, pairs, protocol,
      options.threads,
      [&](size_t done, size_t total) {
        if (options.progress)
          options.progress(static_cast<double>(done) / static_cast<double>(total));
      });
  const nlohmann::json document = {
      {"format", kTaskFormat},
      {"id", task.id},
      {"params", task.Params()},
      {"spec", spec.ToJson()},
      {"spec_hash", spec.Hash()},
      {"scans", scans.size()},
      {"result", metrics::BasinResultToJson(result, task.SolverSpec())},
      {"first_error", result.first_error},
      {"timing",
       {{"threads", options.threads}, {"wall_time_seconds", stopwatch.ElapsedSeconds()}}}};
  io::WriteFileAtomically(TaskFilePath(out_dir, task.id), document.dump(2) + "\n");
  return document;
}

}  // namespace omnilrf::experiments::sweep
