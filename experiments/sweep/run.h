// Running sweep tasks (experiments/sweep/spec.h): each task loads its log, runs the basin
// protocol with its own solver configuration and seed on `threads` threads, and writes
// OUT/tasks/<id>.json atomically — the task's parameters, the whole spec, and its result. The
// result is the same for every thread count and every slice the task was run in; timing lives
// only under the keys named in basin_json.h and the file's "timing" object.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/metrics/basin.h"
#include "experiments/sweep/spec.h"

namespace omnilrf::experiments::sweep {

inline constexpr char kTaskFormat[] = "omnilrf-sweep-task-1";

// OUT/tasks/<id>.json and OUT/sweep-spec.json.
std::string TaskFilePath(const std::string& out_dir, const std::string& id);
std::string SpecFilePath(const std::string& out_dir);

// A relative log file is read from `data_dir`; an absolute one as it is.
std::string ResolveLogPath(const std::string& file, const std::string& data_dir);

// Fails fast, before any work: every log of `tasks` exists and every solver configuration is
// accepted by the registry. Throws core::DataError / core::InvalidOptions naming the culprit.
void CheckTasks(const std::vector<SweepTask>& tasks, const std::string& data_dir);

struct TaskRunOptions {
  std::string data_dir;
  int threads = 1;  // trials of one task run on this many threads (>= 1)
  // Progress of the task's trials in [0, 1].
  std::function<void(double fraction)> progress;
};

// Keeps the last log read, so consecutive tasks on one log read it once.
class LogCache {
 public:
  const std::vector<metrics::PosedScan>& Get(const std::string& path);

 private:
  std::string path_;
  std::vector<metrics::PosedScan> scans_;
};

// Runs `task`, writes its file under `out_dir` and returns the file's content.
nlohmann::json RunTask(const SweepSpec& spec, const SweepTask& task, const std::string& out_dir,
                       const TaskRunOptions& options, LogCache* cache);

}  // namespace omnilrf::experiments::sweep
