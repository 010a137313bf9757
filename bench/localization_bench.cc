// The whole localise-and-map pipeline on the fr079 log of ../shared/data (4791 scans of 0.5°
// beams, 1061 s of data): CARMEN scans → incremental localiser (ceres, scan-to-map over the 15
// nearest keyframes) → occupancy grid of the trajectory, on one thread. Reported as scans per
// second and as the ratio to real time (log duration / CPU time of one pass). Two variants in
// the same run: the localiser's defaults with the map's fields rebuilt for every scan (the
// baseline, map_rebuild_keyframes=0) and the defaults (fields rebuilt when the nearest keyframes
// change, each match judged and a doubtful one retried by the correlative matcher) — the
// settings of the real-relations experiment, the same for every log — and the defaults with loop
// closure (the pose graph of solvers/loop_closing_localizer.h).
// Skips with a message when the data is absent ($OMNILRF_DATA, else ../shared/data beside the
// project root). The log is read once, outside the timing.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/pipelines/localize_log.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::experiments::io::CarmenLog;

fs::path DataDir() {
  if (const char* env = std::getenv("OMNILRF_DATA"); env && *env) return env;
  return (fs::path(OMNILRF_SOURCE_DIR) / ".." / "shared" / "data").lexically_normal();
}

const std::optional<CarmenLog>& Fr079() {
  static const std::optional<CarmenLog> log = []() -> std::optional<CarmenLog> {
    const fs::path path = DataDir() / "carmen" / "freiburg-079-corrected.log.gz";
    if (!fs::exists(path)) return std::nullopt;
    return omnilrf::experiments::io::ReadCarmenLog(path.string());
  }();
  return log;
}

void RunPipeline(benchmark::State& state, const std::string& localizer_options,
                 bool loop_closure = false) {
  const std::optional<CarmenLog>& log = Fr079();
  if (!log) {
    state.SkipWithError(("fr079 not found under " + DataDir().string()).c_str());
    return;
  }
  namespace pipelines = omnilrf::pipelines;
  const auto options = pipelines::ParseLocalizerOptions(localizer_options);
  std::vector<omnilrf::sensors::LaserScan> scans;
  for (const auto& record : log->scans) scans.push_back(record.scan);
  for (auto _ : state) {
    const pipelines::LocalizationRun run = pipelines::LocalizeLog(
        *log, "ceres", "", options,
        loop_closure ? std::optional(omnilrf::solvers::LoopClosureOptions{}) : std::nullopt);
    std::vector<omnilrf::core::Pose2> poses;
    poses.reserve(run.trajectory.size());
    for (const auto& p : run.trajectory) poses.push_back(p.pose);
    auto image = pipelines::GridOfScans(scans, poses).ToImage();
    benchmark::DoNotOptimize(image);
  }
  const double scans_per_pass = static_cast<double>(log->scans.size());
  const double log_seconds = log->scans.back().scan.time - log->scans.front().scan.time;
  // Rates divide by the CPU time of the timed passes (one thread).
  state.counters["scans_per_second"] = benchmark::Counter(
      scans_per_pass * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["real_time_ratio"] = benchmark::Counter(
      log_seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Baseline: every scan rebuilds the fields of its map (the pipeline before prepared references).
void BM_Fr079LocalizeAndMapRebuildEveryScan(benchmark::State& state) {
  RunPipeline(state, "map_rebuild_keyframes=0");
}
BENCHMARK(BM_Fr079LocalizeAndMapRebuildEveryScan)->Iterations(1)->Unit(benchmark::kSecond);

// The defaults, as real-relations runs them (experiments/tables/real_relations.cc).
void BM_Fr079LocalizeAndMapDefaults(benchmark::State& state) { RunPipeline(state, ""); }
BENCHMARK(BM_Fr079LocalizeAndMapDefaults)->Iterations(1)->Unit(benchmark::kSecond);

// The defaults with loop closure (`omnilrf localize --loop-closure`): the pose graph of the
// keyframes, candidates verified by the correlative matcher, Ceres every 5 closures and at the end.
void BM_Fr079LocalizeAndMapLoopClosure(benchmark::State& state) { RunPipeline(state, "", true); }
BENCHMARK(BM_Fr079LocalizeAndMapLoopClosure)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
