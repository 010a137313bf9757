// Scan-matching benchmarks: objective throughput (beam evaluations per second, one pose at a
// time vs a batch), field preparation, the PSO core against a plain-loop PSO on the identical
// objective and budget (the ratio, of thread CPU times, is reported in the same run), and every
// registered solver on the same synthetic pair. Run the binary for numbers; `ctest -L benchmark`
// only smoke-tests it. With pagmo2 found at configure time (OMNILRF_HAVE_PAGMO), also omnilrf's pso
// against pagmo's pso on the identical objective, window and evaluation budget, with the time
// ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <numbers>
#include <string>

#include "models/core/rng.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/objective.h"
#include "solvers/pso.h"
#include "solvers/registry.h"

#ifdef OMNILRF_HAVE_PAGMO
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

namespace omnilrf::solvers {
namespace {

// CPU time of this thread: the head-to-head ratios below compare two single-threaded runs, and
// on a shared machine wall time also counts the other processes' turns.
double ThreadSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// omnilrf's swarm on `objective` as PsoScanMatcher runs it: the whole swarm evaluated per
// iteration in one batch, each particle's sum stopped once it cannot beat the particle's best
// (Objective::EvaluateBatchBelow). With `exact`, every sum runs to the end (EvaluateBatch).
SwarmResult OmnilrfPso(const Objective& objective, const PsoOptions& options,
                       const std::array<double, 3>& lower, const std::array<double, 3>& upper,
                       bool exact = false) {
  if (exact) {
    return MinimizeWithSwarm(
        options, lower, upper, {0, 0, 0},
        [&](std::span<const double> x, std::span<const double> y, std::span<const double> t,
            std::span<double> c) { objective.EvaluateBatch(x, y, t, c); });
  }
  return MinimizeWithSwarm(
      options, lower, upper, {0, 0, 0},
      [&](std::span<const double> x, std::span<const double> y, std::span<const double> t,
          std::span<const double> bounds,
          std::span<double> c) { objective.EvaluateBatchBelow(x, y, t, bounds, c); });
}

sensors::synthetic::ScanPair PairWithBeams(int beams) {
  const sensors::synthetic::ScanSpec spec{.beams = beams,
                                          .angle_min = -2.0944,  // ±120°, like a URG / LMS-1xx
                                          .angle_increment = 4.18879 / (beams - 1),
                                          .noise_stddev = 0.01};
  return sensors::synthetic::MakePair(sensors::synthetic::LRoom(), core::Pose2(0.3, 0.2, 0.1),
                                      core::Pose2(0.2, -0.1, 0.05), spec);
}

void BM_ObjectiveOnePose(benchmark::State& state) {
  const auto pair = PairWithBeams(static_cast<int>(state.range(0)));
  const Objective objective(pair.reference, pair.source);
  core::Pose2 pose(0.2, -0.1, 0.05);
  for (auto _ : state) {
    benchmark::DoNotOptimize(objective.Evaluate(pose));
    pose = core::Pose2(pose.x() + 1e-6, pose.y(), pose.theta());
  }
  state.counters["beam_evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * objective.source_size()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ObjectiveOnePose)->Arg(180)->Arg(361)->Arg(721)->Arg(1081);

// `poses` poses spread uniformly over ±spread (m, and rad) around a pose near the truth.
void RunObjectiveBatch(benchmark::State& state, size_t poses, double spread,
                       BatchKernel kernel = ActiveBatchKernel()) {
  const auto pair = PairWithBeams(static_cast<int>(state.range(0)));
  const Objective objective(pair.reference, pair.source);
  core::Rng rng(1);
  std::vector<double> x(poses), y(poses), t(poses), c(poses);
  for (size_t k = 0; k < poses; ++k) {
    x[k] = 0.2 + rng.Uniform(-spread, spread);
    y[k] = -0.1 + rng.Uniform(-spread, spread);
    t[k] = 0.05 + rng.Uniform(-spread, spread);
  }
  if (!BatchKernelAvailable(kernel)) {
    state.SkipWithError((std::string("this CPU has no ") + ToString(kernel)).c_str());
    return;
  }
  for (auto _ : state) {
    objective.EvaluateBatch(x, y, t, c, kernel);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["beam_evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * poses * objective.source_size()),
                         benchmark::Counter::kIsRate);
  state.SetLabel(ToString(kernel));
}

// A swarm spread over the window.
void BM_ObjectiveBatch(benchmark::State& state) { RunObjectiveBatch(state, 64, 0.5); }
BENCHMARK(BM_ObjectiveBatch)->Arg(180)->Arg(361)->Arg(721)->Arg(1081);

// A swarm-sized batch converging: the poses within ±1 mm / 1 mrad, so most points of
// neighbouring poses fall in the same cells.
void BM_ObjectiveBatchConverged(benchmark::State& state) { RunObjectiveBatch(state, 40, 1e-3); }
BENCHMARK(BM_ObjectiveBatchConverged)->Arg(180)->Arg(361)->Arg(721)->Arg(1081);

// Each batch kernel the CPU runs (0 portable, 1 AVX2, 2 AVX-512), 64 spread poses.
void BM_ObjectiveBatchKernel(benchmark::State& state) {
  RunObjectiveBatch(state, 64, 0.5, static_cast<BatchKernel>(state.range(1)));
}
BENCHMARK(BM_ObjectiveBatchKernel)->ArgsProduct({{361}, {0, 1, 2}});

// The distance field of the reference, and with `packed` also the batch kernels' packed copy
// (built once a field has served a few dozen poses, as in every swarm).
void RunPrepareField(benchmark::State& state, bool packed) {
  const auto pair = PairWithBeams(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    DistanceField field(pair.reference, ObjectiveOptions::Default());
    benchmark::DoNotOptimize(packed ? static_cast<const void*>(field.PackedCells().data())
                                    : static_cast<const void*>(field.tiles().data()));
  }
}
void BM_PrepareField(benchmark::State& state) { RunPrepareField(state, false); }
BENCHMARK(BM_PrepareField)->Arg(180)->Arg(361)->Arg(1081)->Unit(benchmark::kMicrosecond);
void BM_PrepareFieldPacked(benchmark::State& state) { RunPrepareField(state, true); }
BENCHMARK(BM_PrepareFieldPacked)->Arg(180)->Arg(361)->Arg(1081)->Unit(benchmark::kMicrosecond);

// The shared objective's field against the scan's extent: a room like LRoom scaled so that its
// far corner is `range` m from the sensor (the field ignores points beyond max_range_m, 40 m),
// seen by `beams` beams over 180°, 1 cm noise. The stored part follows the points: per beam a
// short stretch of wall, so the time grows with the beams and little with the range.
void RunPrepareFieldVersusExtent(benchmark::State& state, const ObjectiveOptions& options) {
  const double range = static_cast<double>(state.range(0));
  const int beams = static_cast<int>(state.range(1));
  const double scale = range / 7.4;  // LRoom's far corner is 7.4 m from (0.3, 0.2)
  std::vector<sensors::synthetic::Segment> walls = sensors::synthetic::LRoom();
  for (sensors::synthetic::Segment& w : walls) {
    w.a *= scale;
    w.b *= scale;
  }
  const sensors::synthetic::ScanSpec spec{.beams = beams,
                                          .angle_min = -std::numbers::pi / 2,
                                          .angle_increment = std::numbers::pi / (beams - 1),
                                          .range_max = 2.0 * range,
                                          .noise_stddev = 0.01};
  const std::vector<Eigen::Vector2d> points =
      sensors::synthetic::CastScan(walls, core::Pose2(0.3 * scale, 0.2 * scale, 0.4), spec)
          .ToPoints();
  size_t tiles = 0;
  size_t nodes = 0;
  for (auto _ : state) {
    DistanceField field(points, options);
    tiles = field.stored_tiles();
    nodes = static_cast<size_t>(field.width()) * static_cast<size_t>(field.height());
    benchmark::DoNotOptimize(field.tiles().data());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["stored_tiles"] = static_cast<double>(tiles);
  state.counters["grid_nodes"] = static_cast<double>(nodes);
}
void BM_PrepareFieldVersusExtent(benchmark::State& state) {
  RunPrepareFieldVersusExtent(state, ObjectiveOptions::Default());
}
BENCHMARK(BM_PrepareFieldVersusExtent)
    ->ArgsProduct({{5, 10, 20, 30, 40, 80}, {181, 361, 1081}})
    ->Unit(benchmark::kMicrosecond);
// The same with every point kept (max_range_m 200) and no coarsening (max_cells 2^28): the 80 m
// room's field then has all its points at 5 cm over a 160 m square, so the growth against the 5 m
// room is the part of preparation that still follows the extent (the tile directory, one word
// per 8 × 8 nodes).
void BM_PrepareFieldVersusExtentAllPoints(benchmark::State& state) {
  RunPrepareFieldVersusExtent(state, {.max_range_meters = 200.0, .max_cells = 1 << 28});
}
BENCHMARK(BM_PrepareFieldVersusExtentAllPoints)
    ->ArgsProduct({{5, 30, 80}, {181, 361, 1081}})
    ->Unit(benchmark::kMicrosecond);

// The baseline: the same Eq. 3.3/3.4 update written as a plain loop over particles (array of
// structures), evaluating each particle on its own.
std::array<double, 3> PlainLoopPso(const Objective& objective, const PsoOptions& o,
                                   const std::array<double, 3>& lower,
                                   const std::array<double, 3>& upper) {
  struct Particle {
    std::array<double, 3> x, v, best;
    double best_cost;
  };
  core::Rng rng(o.seed);
  std::vector<Particle> swarm(static_cast<size_t>(o.swarm_size));
  std::array<double, 3> gbest{};
  double gbest_cost = std::numeric_limits<double>::infinity();
  for (Particle& p : swarm) {
    for (int d = 0; d < 3; ++d) {
      p.x[d] = rng.Uniform(lower[d], upper[d]);
      p.v[d] = 0.0;
    }
    p.best = p.x;
    p.best_cost = objective.Evaluate(core::Pose2(p.x[0], p.x[1], p.x[2]));
    if (p.best_cost < gbest_cost) {
      gbest_cost = p.best_cost;
      gbest = p.x;
    }
  }
  for (int t = 0; t < o.max_iterations; ++t) {
    for (Particle& p : swarm) {
      for (int d = 0; d < 3; ++d) {
        const double vmax = o.max_velocity_fraction * (upper[d] - lower[d]);
        p.v[d] =
            std::clamp(o.inertia * p.v[d] + o.cognitive * rng.Uniform() * (p.best[d] - p.x[d]) +
                           o.social * rng.Uniform() * (gbest[d] - p.x[d]),
                       -vmax, vmax);
        p.x[d] = std::clamp(p.x[d] + p.v[d], lower[d], upper[d]);
      }
      const double cost = objective.Evaluate(core::Pose2(p.x[0], p.x[1], p.x[2]));
      if (cost < p.best_cost) {
        p.best_cost = cost;
        p.best = p.x;
      }
      if (cost < gbest_cost) {
        gbest_cost = cost;
        gbest = p.x;
      }
    }
  }
  return gbest;
}

// omnilrf's swarm (SoA, one batch per iteration) and the plain loop, same objective, same
// evaluation budget (particles × iterations), timed in the same run.
void BM_PsoVersusPlainLoop(benchmark::State& state) {
  const auto pair = PairWithBeams(181);
  const Objective objective(pair.reference, pair.source);
  PsoOptions options = PsoOptions::Thesis();
  options.swarm_size = static_cast<int>(state.range(0));
  options.max_iterations = static_cast<int>(state.range(1));
  options.still_tolerance = 0.0;  // both run the full budget
  const std::array<double, 3> lower = {-1.0, -1.2, -0.8}, upper = {1.4, 1.0, 0.9};
  double ours = 0.0, plain = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    const SwarmResult r = OmnilrfPso(objective, options, lower, upper);
    const double t1 = ThreadSeconds();
    benchmark::DoNotOptimize(r.best_cost);
    const auto best = PlainLoopPso(objective, options, lower, upper);
    const double t2 = ThreadSeconds();
    benchmark::DoNotOptimize(best[0]);
    ours += t1 - t0;
    plain += t2 - t1;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["omnilrf_ms"] = ours / n * 1e3;
  state.counters["plain_loop_ms"] = plain / n * 1e3;
  state.counters["ratio"] = ours / plain;
  state.SetLabel(ToString(ActiveBatchKernel()));
}
BENCHMARK(BM_PsoVersusPlainLoop)
    ->Args({30, 1})
    ->Args({30, 60})
    ->Args({60, 60})
    ->Args({100, 100})
    ->Unit(benchmark::kMillisecond);

#ifdef OMNILRF_HAVE_PAGMO
// The identical objective as a pagmo user-defined problem: one pose per fitness call (pagmo's
// pso evaluates particle by particle), the same bounds window as omnilrf's run.
struct PagmoScanProblem {
  const Objective* objective = nullptr;
  std::array<double, 3> lower{}, upper{};

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {objective->Evaluate(core::Pose2(x[0], x[1], x[2]))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {{lower.begin(), lower.end()}, {upper.begin(), upper.end()}};
  }
};

// omnilrf's pso and pagmo's pso (variant 1: canonical with inertia weight, gbest topology, the
// same ω, c1, c2 and v_max fraction), both spending swarm_size × (iterations + 1) evaluations:
// pagmo's population evaluates its swarm_size initial particles, then `iterations` generations.
void BM_PsoVersusPagmo(benchmark::State& state) {
  const auto pair = PairWithBeams(static_cast<int>(state.range(2)));
  const Objective objective(pair.reference, pair.source);
  PsoOptions options = PsoOptions::Thesis();
  options.swarm_size = static_cast<int>(state.range(0));
  options.max_iterations = static_cast<int>(state.range(1));
  options.still_tolerance = 0.0;  // both run the full budget
  const std::array<double, 3> lower = {-1.0, -1.2, -0.8}, upper = {1.4, 1.0, 0.9};
  const pagmo::problem problem(PagmoScanProblem{&objective, lower, upper});
  const pagmo::algorithm algorithm(pagmo::pso(static_cast<unsigned>(options.max_iterations),
                                              options.inertia, options.cognitive, options.social,
                                              options.max_velocity_fraction, /*variant=*/1u,
                                              /*neighb_type=*/1u, /*neighb_param=*/4u,
                                              /*memory=*/false, /*seed=*/1u));
  double ours = 0.0, exact = 0.0, theirs = 0.0, our_cost = 0.0, their_cost = 0.0;
  std::int64_t our_evaluations = 0, their_evaluations = 0;
  unsigned seed = 1;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    const SwarmResult r = OmnilrfPso(objective, options, lower, upper);
    const double t1 = ThreadSeconds();
    pagmo::population population(
        problem, static_cast<pagmo::population::size_type>(options.swarm_size), seed++);
    population = algorithm.evolve(population);
    const double t2 = ThreadSeconds();
    const SwarmResult full = OmnilrfPso(objective, options, lower, upper, /*exact=*/true);
    exact += ThreadSeconds() - t2;
    benchmark::DoNotOptimize(full.best_cost);
    our_cost = r.best_cost;
    their_cost = population.champion_f()[0];
    our_evaluations = r.evaluations;
    their_evaluations = static_cast<std::int64_t>(population.get_problem().get_fevals());
    benchmark::DoNotOptimize(our_cost);
    benchmark::DoNotOptimize(their_cost);
    ours += t1 - t0;
    theirs += t2 - t1;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["omnilrf_ms"] = ours / n * 1e3;
  state.counters["pagmo_ms"] = theirs / n * 1e3;
  state.counters["ratio"] = ours / theirs;
  // The same swarm with every sum run to the end: what the batching alone gives.
  state.counters["exact_sums_ratio"] = exact / theirs;
  state.counters["omnilrf_evals"] = static_cast<double>(our_evaluations);
  state.counters["pagmo_evals"] = static_cast<double>(their_evaluations);
  state.counters["omnilrf_best"] = our_cost;
  state.counters["pagmo_best"] = their_cost;
  state.SetLabel(ToString(ActiveBatchKernel()));  // the kernel both swarms evaluated with
}
// The swarm machinery alone: both swarms on a trivial cost (a quadratic bowl), so the time is
// each implementation's own per-particle overhead (velocity update, random numbers, bounds,
// bookkeeping; pagmo's fitness wrapper).
struct PagmoBowl {
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {x[0] * x[0] + x[1] * x[1] + x[2] * x[2]};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};
  }
};

void BM_PsoOverheadVersusPagmo(benchmark::State& state) {
  PsoOptions options = PsoOptions::Thesis();
  options.swarm_size = static_cast<int>(state.range(0));
  options.max_iterations = static_cast<int>(state.range(1));
  options.still_tolerance = 0.0;
  const pagmo::problem problem{PagmoBowl{}};
  const pagmo::algorithm algorithm(
      pagmo::pso(static_cast<unsigned>(options.max_iterations), options.inertia, options.cognitive,
                 options.social, options.max_velocity_fraction, 1u, 1u, 4u, false, 1u));
  double ours = 0.0, theirs = 0.0;
  unsigned seed = 1;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    const SwarmResult r = MinimizeWithSwarm(options, {-1, -1, -1}, {1, 1, 1}, {0.5, 0.5, 0.5},
                                            [](std::span<const double> x, std::span<const double> y,
                                               std::span<const double> t, std::span<double> c) {
                                              for (size_t k = 0; k < c.size(); ++k) {
                                                c[k] = x[k] * x[k] + y[k] * y[k] + t[k] * t[k];
                                              }
                                            });
    const double t1 = ThreadSeconds();
    pagmo::population population(
        problem, static_cast<pagmo::population::size_type>(options.swarm_size), seed++);
    population = algorithm.evolve(population);
    const double t2 = ThreadSeconds();
    benchmark::DoNotOptimize(r.best_cost);
    benchmark::DoNotOptimize(population.champion_f()[0]);
    ours += t1 - t0;
    theirs += t2 - t1;
  }
  const double evaluations =
      static_cast<double>(state.iterations()) * options.swarm_size * (options.max_iterations + 1);
  state.counters["omnilrf_ns_per_eval"] = ours / evaluations * 1e9;
  state.counters["pagmo_ns_per_eval"] = theirs / evaluations * 1e9;
  state.counters["ratio"] = ours / theirs;
}
BENCHMARK(BM_PsoOverheadVersusPagmo)->Args({30, 60})->Unit(benchmark::kMillisecond);

// (swarm size, iterations, beams)
BENCHMARK(BM_PsoVersusPagmo)
    ->Args({30, 60, 181})
    ->Args({40, 40, 361})
    ->Args({100, 100, 181})
    ->Unit(benchmark::kMillisecond);
#endif  // OMNILRF_HAVE_PAGMO

void BM_Solver(benchmark::State& state, const std::string& name) {
  const auto pair = PairWithBeams(181);
  auto matcher = CreateScanMatcher(name);
  const core::Pose2 guess(0.5, 0.1, 0.3);  // 0.42 m, 14° from the truth
  double error = 0.0;
  for (auto _ : state) {
    const MatchResult r = matcher->Match(pair.reference, pair.source, guess);
    error = r.pose.TranslationDistance(pair.truth);
  }
  state.counters["error_m"] = error;
}

}  // namespace
}  // namespace omnilrf::solvers

int main(int argc, char** argv) {
  for (const std::string& name : omnilrf::solvers::RegisteredSolverNames()) {
    benchmark::RegisterBenchmark(("BM_Solver/" + name).c_str(), omnilrf::solvers::BM_Solver, name)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
