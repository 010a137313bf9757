#include "solvers/pso.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

const char* ToString(PsoTopology topology) {
  return topology == PsoTopology::kGlobal ? "global" : "ring";
}

bool FromString(std::string_view text, PsoTopology* topology) {
  if (text == "global") {
    *topology = PsoTopology::kGlobal;
  } else if (text == "ring") {
    *topology = PsoTopology::kRing;
  } else {
    return false;
  }
  return true;
}

std::string KnownValues(PsoTopology) { return "global, ring"; }

namespace {

// The swarm's random numbers: a SplitMix64 stream from the seed. (A std::mt19937_64, which
// core::Rng holds, costs more to seed and draw from than a small swarm's whole update.)
class SwarmStream {
 public:
  explicit SwarmStream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() { return core::SplitMix64(state_); }
  // Uniform in [low, high), 53 random bits.
  double Uniform(double low, double high) {
    return low + (high - low) * (static_cast<double>(Next() >> 11) * 0x1.0p-53);
  }

 private:
  std::uint64_t state_;
};

// One dimension's share of Eq. 3.3 and 3.4.
struct DimensionStep {
  double chi, omega, cognitive, social, v_max, lower, upper, time_step;
};

// Eq. 3.3 and 3.4 in one dimension over the whole swarm, branch-free (which particles leave the
// window is unpredictable); r1, r2 are the two 32-bit halves of draws[i]. The guide is the
// global best (kGlobal) or pbest[guide[i]]. Returns the largest move.
template <bool kGlobal>
double MoveDimension(const DimensionStep& s, size_t n, const std::uint64_t* __restrict draws,
                     const size_t* __restrict guide, const double* __restrict pbest,
                     double global_best, double* __restrict x, double* __restrict v) {
  double move = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double r1 = static_cast<double>(static_cast<std::uint32_t>(draws[i] >> 32)) * 0x1.0p-32;
    const double r2 = static_cast<double>(static_cast<std::uint32_t>(draws[i])) * 0x1.0p-32;
    const double guide_d = kGlobal ? global_best : pbest[guide[i]];
    double velocity = s.chi * (s.omega * v[i] + s.cognitive * r1 * (pbest[i] - x[i]) +
                               s.social * r2 * (guide_d - x[i]));
    velocity = std::min(std::max(velocity, -s.v_max), s.v_max);
    const double next = x[i] + velocity * s.time_step;
    // Leaving the window: back onto its border, that velocity component zeroed.
    const bool outside = (next < s.lower) | (next > s.upper);  // no short circuit: no branch
    const double kept = std::min(std::max(next, s.lower), s.upper);
    move = std::max(move, std::abs(kept - x[i]));
    v[i] = outside ? 0.0 : velocity;
    x[i] = kept;
  }
  return move;
}

}  // namespace

void PsoOptions::Validate() const {
  core::CheckRules(*this, "pso");
  if (max_evaluations != 0 && max_evaluations < swarm_size) {
    throw core::InvalidOptions("pso: max_evaluations = " + std::to_string(max_evaluations) +
                               " evaluations; must be 0 or >= swarm_size (" +
                               std::to_string(swarm_size) + ")");
  }
  if (constriction && !(cognitive + social > 4.0)) {
    throw core::InvalidOptions(
        "pso: cognitive + social = " + core::internal::FormatOptionValue(cognitive + social) +
        "; must be > 4 with constriction");
  }
  if (ring_neighbours >= swarm_size) {
    throw core::InvalidOptions("pso: ring_neighbours = " + std::to_string(ring_neighbours) +
                               " particles; must be < swarm_size (" + std::to_string(swarm_size) +
                               ")");
  }
}

std::int64_t PsoOptions::EvaluationBudget() const {
  const std::int64_t full = static_cast<std::int64_t>(swarm_size) * (max_iterations + 1);
  return max_evaluations > 0 ? std::min(max_evaluations, full) : full;
}

SwarmResult MinimizeWithSwarm(const PsoOptions& options, const std::array<double, 3>& lower,
                              const std::array<double, 3>& upper,
                              const std::array<double, 3>& start, const SwarmBatchCost& evaluate) {
  return MinimizeWithSwarm(options, lower, upper, start,
                           [&evaluate](std::span<const double> x0, std::span<const double> x1,
                                       std::span<const double> x2, std::span<const double>,
                                       std::span<double> costs) { evaluate(x0, x1, x2, costs); });
}

SwarmResult MinimizeWithSwarm(const PsoOptions& options, const std::array<double, 3>& lower,
                              const std::array<double, 3>& upper,
                              const std::array<double, 3>& start,
                              const SwarmBoundedBatchCost& evaluate) {
  options.Validate();
  constexpr int kDims = 3;
  const size_t n = static_cast<size_t>(options.swarm_size);
  SwarmStream rng(options.seed);
  std::array<double, kDims> width{}, v_max{};
  for (int d = 0; d < kDims; ++d) {
    width[d] = upper[d] - lower[d];
    v_max[d] = options.max_velocity_fraction * width[d];
  }
  // Structure of arrays: position, velocity, personal best per dimension.
  std::array<std::vector<double>, kDims> x, v, pbest;
  for (int d = 0; d < kDims; ++d) {
    x[d].resize(n);
    v[d].resize(n);
    pbest[d].resize(n);
    for (size_t i = 0; i < n; ++i) {
      x[d][i] = rng.Uniform(lower[d], upper[d]);
      v[d][i] = rng.Uniform(-v_max[d], v_max[d]) * 0.5;
    }
    if (options.seed_initial_guess) x[d][0] = std::clamp(start[d], lower[d], upper[d]);
  }
  std::vector<double> cost(n);
  std::vector<size_t> guide(n, 0);  // ring topology: the pbest each particle follows (lbest)
  std::vector<std::uint64_t> draws(n);

  SwarmResult result;
  const std::int64_t budget = options.EvaluationBudget();
  std::vector<double> pbest_cost(n, std::numeric_limits<double>::infinity());
  evaluate(x[0], x[1], x[2], pbest_cost, cost);
  result.evaluations = static_cast<std::int64_t>(n);
  for (int d = 0; d < kDims; ++d) pbest[d] = x[d];
  pbest_cost = cost;

  double chi = 1.0;
  if (options.constriction) {
    const double phi = options.cognitive + options.social;
    chi = 2.0 / std::abs(2.0 - phi - std::sqrt(phi * phi - 4.0 * phi));
  }
  int still = 0;
  result.termination = TerminationReason::kMaxIterations;
  for (int t = 0; t < options.max_iterations; ++t) {
    if (result.evaluations + static_cast<std::int64_t>(n) > budget) {
      result.termination = TerminationReason::kMaxEvaluations;
      break;
    }
    // Guides: the global best, or the best personal best among ring neighbours.
    const size_t global_best = static_cast<size_t>(
        std::min_element(pbest_cost.begin(), pbest_cost.end()) - pbest_cost.begin());
    if (options.topology == PsoTopology::kRing) {
      const int k = options.ring_neighbours;
      for (size_t i = 0; i < n; ++i) {
        size_t best = i;
        for (int o = -k; o <= k; ++o) {
          const size_t j = (i + n + static_cast<size_t>(o + static_cast<int>(n))) % n;
          if (pbest_cost[j] < pbest_cost[best]) best = j;
        }
        guide[i] = best;
      }
    }
    const double progress =
        options.max_iterations > 1 ? static_cast<double>(t) / (options.max_iterations - 1) : 0.0;
    const double omega =
        options.constriction
            ? 1.0
            : options.inertia + (options.final_inertia - options.inertia) * progress;
    // Eq. 3.3 and 3.4 per dimension over the whole swarm.
    double largest_move = 0.0;
    for (int d = 0; d < kDims; ++d) {
      for (size_t i = 0; i < n; ++i) draws[i] = rng.Next();
      const DimensionStep step{.chi = chi,
                               .omega = omega,
                               .cognitive = options.cognitive,
                               .social = options.social,
                               .v_max = v_max[d],
                               .lower = lower[d],
                               .upper = upper[d],
                               .time_step = options.time_step};
      const double gbest = pbest[d][global_best];
      const double move =
          options.topology == PsoTopology::kGlobal
              ? MoveDimension<true>(step, n, draws.data(), guide.data(), pbest[d].data(), gbest,
                                    x[d].data(), v[d].data())
              : MoveDimension<false>(step, n, draws.data(), guide.data(), pbest[d].data(), gbest,
                                     x[d].data(), v[d].data());
      if (width[d] > 0.0) largest_move = std::max(largest_move, move / width[d]);
    }
    evaluate(x[0], x[1], x[2], pbest_cost, cost);
    result.evaluations += static_cast<std::int64_t>(n);
    result.iterations = t + 1;
    // Personal bests, branch-free (which particles improve is unpredictable).
    for (size_t i = 0; i < n; ++i) {
      const bool better = cost[i] < pbest_cost[i];
      pbest_cost[i] = better ? cost[i] : pbest_cost[i];
      for (int d = 0; d < kDims; ++d) pbest[d][i] = better ? x[d][i] : pbest[d][i];
    }
    still = largest_move < options.still_tolerance ? still + 1 : 0;
    if (still >= options.still_iterations) {
      result.termination = TerminationReason::kSwarmStill;
      break;
    }
  }
  const size_t best = static_cast<size_t>(std::min_element(pbest_cost.begin(), pbest_cost.end()) -
                                          pbest_cost.begin());
  for (int d = 0; d < kDims; ++d) result.best[d] = pbest[d][best];
  result.best_cost = pbest_cost[best];
  return result;
}

PsoScanMatcher::PsoScanMatcher(const PsoOptions& options) : options_(options) {
  options_.Validate();
}

SolverBudget PsoScanMatcher::budget() const {
  return {.max_iterations = options_.max_iterations,
          .max_evaluations = options_.EvaluationBudget()};
}

SearchOutcome PsoScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const std::vector<Eigen::Vector2d> points =
      Subsample(problem.source(), options_.field.max_points);
  const Objective objective =
      problem.MakeObjective(options_.field.FieldOptions(scoring_options()), points);
  const std::array<double, 3> lower = problem.window().Lower(start);
  const std::array<double, 3> upper = problem.window().Upper(start);
  const SwarmResult swarm =
      MinimizeWithSwarm(options_, lower, upper, {start.x(), start.y(), start.theta()},
                        [&objective](std::span<const double> x, std::span<const double> y,
                                     std::span<const double> theta, std::span<const double> bounds,
                                     std::span<double> costs) {
                          objective.EvaluateBatchBelow(x, y, theta, bounds, costs);
                        });
  SearchOutcome outcome;
  outcome.pose = core::Pose2(swarm.best[0], swarm.best[1], swarm.best[2]);
  outcome.iterations = swarm.iterations;
  outcome.termination = swarm.termination;
  outcome.converged = swarm.termination == TerminationReason::kSwarmStill;
  return outcome;
}

SolverEntry PsoSolver() {
  SolverEntry entry = SolverEntryFor<PsoScanMatcher, PsoOptions>(
      "pso", "particle swarm, thesis Eq. 3.1-3.4 (global, stochastic)", [](SolverRole role) {
        return role == SolverRole::kFirstStage ? PsoOptions::Global() : PsoOptions::Thesis();
      });
  entry.listed_hybrids = {"pso+icp-line", "pso+ceres", "pso+field-lm"};
  return entry;
}

}  // namespace omnilrf::solvers
