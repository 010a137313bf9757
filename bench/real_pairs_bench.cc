// Every registered solver on the same real scan pairs: the convergence-basin protocol's intel
// pairs (stride 3, ../shared/data/README.md) — the first kPairs of them — started at the
// protocol's initial guesses of one cell, (0.3 m, 10°) where local methods are expected to work
// or (1.0 m, 30°) where only global ones do. A benchmark iteration matches every pair once, each
// from the plain scans (so it includes preparing the reference: field, kd-tree, as the basin's
// time per pair does). Reported per solver: ms_per_pair (wall time, one thread) and
// success_rate (within 0.10 m and 2° of the truth). Skips with a message when the data is absent
// ($OMNILRF_DATA, else ../shared/data beside the project root); the log is read once, outside
// the timing. `omnilrf match basin` gives the whole 36-cell picture; this is the quick,
// repeatable timing of the same work.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/metrics/basin.h"
#include "models/core/rng.h"
#include "solvers/bnb.h"
#include "solvers/registry.h"

namespace {

namespace fs = std::filesystem;
namespace metrics = omnilrf::experiments::metrics;

constexpr int kPairs = 40;

fs::path DataDir() {
  if (const char* env = std::getenv("OMNILRF_DATA"); env && *env) return env;
  return (fs::path(OMNILRF_SOURCE_DIR) / ".." / "shared" / "data").lexically_normal();
}

struct RealPairs {
  metrics::BasinProtocol protocol;
  std::vector<metrics::PosedScan> scans;
  std::vector<metrics::BasinPair> pairs;  // point into `scans`
};

const std::optional<RealPairs>& IntelPairs() {
  static const std::optional<RealPairs> pairs = []() -> std::optional<RealPairs> {
    const fs::path path = DataDir() / "carmen" / "intel-corrected.log.gz";
    if (!fs::exists(path)) return std::nullopt;
    std::optional<RealPairs> p(std::in_place);
    p->protocol.stride = 3;
    p->protocol.max_pairs = kPairs;
    p->scans = metrics::PosedScansOf(omnilrf::experiments::io::ReadCarmenLog(path.string()));
    p->pairs = metrics::MakeBasinPairs(p->scans, p->protocol);
    return p;
  }();
  return pairs;
}

// Index of `value` in `grid` (the protocol's cell axes).
size_t IndexOf(const std::vector<double>& grid, double value) {
  for (size_t k = 0; k < grid.size(); ++k) {
    if (std::abs(grid[k] - value) < 1e-9) return k;
  }
  return grid.size();
}

// The protocol's guesses of cell (t_m, r_deg) for every pair, and each trial's seed index.
struct Cell {
  std::vector<omnilrf::core::Pose2> guesses;
  std::vector<std::uint64_t> trials;
};
Cell CellOf(const RealPairs& real, double t_m, double r_deg) {
  const metrics::BasinProtocol& protocol = real.protocol;
  const size_t t_index = IndexOf(protocol.translations_meters, t_m);
  const size_t r_index = IndexOf(protocol.rotations_degrees, r_deg);
  const size_t cells = protocol.translations_meters.size() * protocol.rotations_degrees.size();
  Cell cell;
  for (size_t k = 0; k < real.pairs.size(); ++k) {
    cell.guesses.push_back(
        metrics::BasinInitialGuess(real.pairs[k].truth, protocol, k, t_index, r_index));
    cell.trials.push_back(k * cells + t_index * protocol.rotations_degrees.size() + r_index);
  }
  return cell;
}

// CPU time of this thread (ms): the head-to-head ratios compare single-threaded runs, and on a
// shared machine wall time also counts the other processes' turns.
double ThreadMilliseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

// Matches every pair once from its guess; returns the wall time (ms), adds the thread's CPU time
// (ms) to `*cpu_ms` when given and counts the successes.
double MatchEveryPair(omnilrf::solvers::ScanMatcher& matcher, const RealPairs& real,
                      const Cell& cell, int* successes, double* cpu_ms = nullptr) {
  const double cpu_start = ThreadMilliseconds();
  const auto start = std::chrono::steady_clock::now();
  *successes = 0;
  for (size_t k = 0; k < real.pairs.size(); ++k) {
    const metrics::BasinPair& pair = real.pairs[k];
    // Re-seeded as the basin's trial (pair k, this cell) is.
    matcher.set_seed(omnilrf::core::DeriveSeed(real.protocol.seed, "basin-solver", cell.trials[k]));
    const omnilrf::solvers::MatchResult r =
        matcher.Match(*pair.reference, *pair.source, cell.guesses[k]);
    *successes += metrics::BasinSuccess(r.pose, pair.truth, real.protocol);
  }
  if (cpu_ms) *cpu_ms += ThreadMilliseconds() - cpu_start;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void BM_RealPairs(benchmark::State& state, const std::string& name, double t_m, double r_deg) {
  const std::optional<RealPairs>& real = IntelPairs();
  if (!real) {
    state.SkipWithError(("intel-corrected.log.gz not found under " + DataDir().string()).c_str());
    return;
  }
  const Cell cell = CellOf(*real, t_m, r_deg);
  std::unique_ptr<omnilrf::solvers::ScanMatcher> matcher =
      omnilrf::solvers::CreateScanMatcher(name);
  int successes = 0;
  double total_ms = 0.0;
  for (auto _ : state) total_ms += MatchEveryPair(*matcher, *real, cell, &successes);
  const double pairs = static_cast<double>(real->pairs.size());
  state.counters["ms_per_pair"] =
      benchmark::Counter(total_ms / pairs, benchmark::Counter::kAvgIterations);
  state.counters["success_rate"] = successes / pairs;
}

// `name` against today's `correlative` on the same pairs and guesses, alternating within each
// iteration so both see the same machine load: speedup = correlative's wall time / name's (> 1:
// faster), cpu_speedup the same with each thread's CPU time (steadier on a loaded machine).
void BM_VersusCorrelative(benchmark::State& state, const std::string& name, double t_m,
                          double r_deg) {
  const std::optional<RealPairs>& real = IntelPairs();
  if (!real) {
    state.SkipWithError(("intel-corrected.log.gz not found under " + DataDir().string()).c_str());
    return;
  }
  const Cell cell = CellOf(*real, t_m, r_deg);
  auto matcher = omnilrf::solvers::CreateScanMatcher(name);
  auto correlative = omnilrf::solvers::CreateScanMatcher("correlative");
  int successes = 0, correlative_successes = 0;
  double ours_ms = 0.0, correlative_ms = 0.0, ours_cpu_ms = 0.0, correlative_cpu_ms = 0.0;
  for (auto _ : state) {
    ours_ms += MatchEveryPair(*matcher, *real, cell, &successes, &ours_cpu_ms);
    correlative_ms +=
        MatchEveryPair(*correlative, *real, cell, &correlative_successes, &correlative_cpu_ms);
  }
  const double pairs =
      static_cast<double>(real->pairs.size()) * static_cast<double>(state.iterations());
  state.counters["ms_per_pair"] = ours_ms / pairs;
  state.counters["correlative_ms_per_pair"] = correlative_ms / pairs;
  state.counters["speedup"] = correlative_ms / ours_ms;
  state.counters["cpu_speedup"] = correlative_cpu_ms / ours_cpu_ms;
  state.counters["success_rate"] = successes / static_cast<double>(real->pairs.size());
  state.counters["correlative_success_rate"] =
      correlative_successes / static_cast<double>(real->pairs.size());
}

// The lattice search alone, on the same lattices (intel pairs, the cell's guesses, bnb's
// default lattice = correlative's): every pose scored (EvaluateWholeLattice, correlative's stage
// 1) against branch and bound (bnb), each preparing its own padded grids; the lattice fields are
// built outside the timing. speedup = exhaustive time / branch-and-bound time.
void BM_LatticeSearch(benchmark::State& state, double t_m, double r_deg) {
  const std::optional<RealPairs>& real = IntelPairs();
  if (!real) {
    state.SkipWithError(("intel-corrected.log.gz not found under " + DataDir().string()).c_str());
    return;
  }
  namespace solvers = omnilrf::solvers;
  const Cell cell = CellOf(*real, t_m, r_deg);
  const solvers::BnbOptions options;
  std::vector<std::vector<Eigen::Vector2d>> references, sources;
  for (const metrics::BasinPair& pair : real->pairs) {
    references.push_back(pair.reference->ToPoints());
    sources.push_back(pair.source->ToPoints());
  }
  double exhaustive_ms = 0.0, bnb_ms = 0.0;
  std::int64_t agree = 0, searched = 0, lattice_poses = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < real->pairs.size(); ++k) {
      const solvers::MatchProblem problem(references[k], sources[k], cell.guesses[k],
                                          solvers::ObjectiveOptions{}, options.lattice.window);
      const solvers::Objective objective =
          solvers::MakeLatticeObjective(problem, options.lattice.field);
      const solvers::Lattice lattice = solvers::MakeLattice(
          objective, problem.window(), options.lattice.angular_step_degrees, cell.guesses[k]);
      std::vector<double> costs(lattice.size());
      const auto t0 = std::chrono::steady_clock::now();
      solvers::EvaluateWholeLattice(objective, lattice, costs);
      const size_t best =
          static_cast<size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
      const auto t1 = std::chrono::steady_clock::now();
      const solvers::LatticeSearch found =
          solvers::BranchAndBoundLattice(objective, lattice, options.depth);
      const auto t2 = std::chrono::steady_clock::now();
      exhaustive_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      bnb_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
      agree += found.index == best;
      searched += found.bounds + found.poses;
      lattice_poses += static_cast<std::int64_t>(lattice.size());
    }
  }
  const double searches =
      static_cast<double>(real->pairs.size()) * static_cast<double>(state.iterations());
  state.counters["exhaustive_ms"] = exhaustive_ms / searches;
  state.counters["bnb_ms"] = bnb_ms / searches;
  state.counters["speedup"] = exhaustive_ms / bnb_ms;
  state.counters["same_best"] = static_cast<double>(agree) / searches;
  state.counters["scored_fraction"] =
      static_cast<double>(searched) / static_cast<double>(lattice_poses);
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string& name : omnilrf::solvers::RegisteredSolverNames()) {
    for (const auto& [t_m, r_deg, label] :
         {std::tuple{0.3, 10.0, "0.3m_10deg"}, std::tuple{1.0, 30.0, "1m_30deg"}}) {
      benchmark::RegisterBenchmark(("BM_RealPairs/" + name + "/" + label).c_str(), BM_RealPairs,
                                   name, t_m, r_deg)
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const std::string name : {"bnb", "bnb+field-lm"}) {
    for (const auto& [t_m, r_deg, label] :
         {std::tuple{0.3, 10.0, "0.3m_10deg"}, std::tuple{1.0, 30.0, "1m_30deg"}}) {
      benchmark::RegisterBenchmark(("BM_VersusCorrelative/" + name + "/" + label).c_str(),
                                   BM_VersusCorrelative, name, t_m, r_deg)
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const auto& [t_m, r_deg, label] :
       {std::tuple{0.3, 10.0, "0.3m_10deg"}, std::tuple{1.0, 30.0, "1m_30deg"}}) {
    benchmark::RegisterBenchmark((std::string("BM_LatticeSearch/") + label).c_str(),
                                 BM_LatticeSearch, t_m, r_deg)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
