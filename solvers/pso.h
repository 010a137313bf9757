// Particle-swarm scan matcher (thesis §3.2, Eq. 3.1–3.4; Kennedy & Eberhart 1995; inertia weight
// of Shi & Eberhart 1998, the thesis' [45]).
//
// N particles search (x, y, θ) in a window around the initial guess. Per iteration t, for each
// particle i and dimension d, with r1, r2 ~ U[0, 1) drawn per dimension (Eq. 3.3; the two 32-bit
// halves of one 64-bit draw of a SplitMix64 stream seeded by `seed`):
//
//     v ← ω v + c1 r1 (pbest_i − x) + c2 r2 (gbest − x),   |v_d| ≤ v_max,d
//     x ← x + v Δt                                          (Eq. 3.4)
//
// Deviation: the thesis' Eq. 3.4 prints v^t; we move with the just-updated v^{t+1}, as Kennedy &
// Eberhart do (with v^t the velocity term lags one iteration and the clamp no longer bounds the
// step). Options add the usual variants: Clerc–Kennedy constriction (2002; χ = 2 / |2 − φ −
// √(φ² − 4φ)|, φ = c1 + c2 > 4, replacing ω), a linearly decreasing inertia schedule
// (Shi & Eberhart 1998), and a ring (lbest) topology (Kennedy & Mendes 2002). Particles leaving
// the window are put back on its border with that velocity component zeroed.
//
// The search stops when the swarm stands still — every particle moved less than
// `still_tolerance` (a fraction of the window) for `still_iterations` iterations, the thesis'
// "until the particles stay the same positions" (Fig. 3.3b) — or a budget ends. The whole swarm
// is stored as structure-of-arrays and evaluated with one Objective::EvaluateBatch call per
// iteration. Deterministic for a fixed seed. One instance is not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "models/core/option_map.h"
#include "models/core/rng.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

enum class PsoTopology { kGlobal, kRing };
const char* ToString(PsoTopology topology);
bool FromString(std::string_view text, PsoTopology* topology);
std::string KnownValues(PsoTopology);

struct PsoOptions {
  // 30 particles: the common choice for 2–30 dimensions (Kennedy & Eberhart); fewer miss the
  // basin in a 2 m × 90° window, more cost time linearly.
  int swarm_size = 30;
  // Iteration budget; with 30 particles ~1800 evaluations, < 1 ms for 180 beams.
  int max_iterations = 60;
  // Evaluation budget (0: swarm_size × (max_iterations + 1)); the swarm stops before exceeding it.
  std::int64_t max_evaluations = 0;
  // ω of Eq. 3.3 (start of the schedule). 0.7298 with c1 = c2 = 1.49618 is the constriction-
  // equivalent setting of Eberhart & Shi 2000: converging without exploding velocities.
  double inertia = 0.7298;
  // ω at the last iteration; equal to `inertia` for a constant weight (the thesis' Eq. 3.3).
  // Shi & Eberhart 1998 use 0.9 → 0.4.
  double final_inertia = 0.7298;
  double cognitive = 1.49618;  // c1: pull towards the particle's own best (unitless)
  double social = 1.49618;     // c2: pull towards the (neighbourhood) best (unitless)
  // Clerc–Kennedy constriction: v ← χ (v + ...), χ from φ = c1 + c2 (> 4); ω is then ignored.
  bool constriction = false;
  PsoTopology topology = PsoTopology::kGlobal;
  int ring_neighbours = 1;  // ring: neighbours on each side
  // The search window around the initial guess (a MatchProblem's own window replaces it).
  SearchWindow window;
  // v_max,d as a fraction of the window's full width in dimension d (thesis: "threshold v_max").
  double max_velocity_fraction = 0.2;
  double time_step = 1.0;  // Δt of Eq. 3.4 (iterations)
  // The swarm stands still when every particle moves less than this fraction of the window...
  double still_tolerance = 1e-3;
  // ... for this many consecutive iterations.
  int still_iterations = 3;
  // One particle starts exactly at the initial guess (so a good guess is never lost).
  bool seed_initial_guess = true;
  std::uint64_t seed = 1;
  // The swarm's own field and source points (default: the shared field, every point).
  SearchField field;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("swarm_size", swarm_size, "particles", "N of Eq. 3.1", core::AtLeast(2));
    v("max_iterations", max_iterations, "iterations", "iteration budget", core::AtLeast(1));
    v("max_evaluations", max_evaluations, "evaluations", "0: swarm_size*(max_iterations+1)",
      core::AtLeast(0));
    v("inertia", inertia, "", "omega of Eq. 3.3 (start of schedule)", core::InRange(0.0, 1.5));
    v("final_inertia", final_inertia, "", "omega at the last iteration (= inertia: constant)",
      core::InRange(0.0, 1.5));
    v("cognitive", cognitive, "", "c1 of Eq. 3.3", core::AtLeast(0.0));
    v("social", social, "", "c2 of Eq. 3.3", core::AtLeast(0.0));
    v("constriction", constriction, "", "Clerc-Kennedy constriction instead of inertia");
    v("topology", topology, "", "global | ring");
    v("ring_neighbours", ring_neighbours, "particles", "ring: neighbours on each side",
      core::AtLeast(1));
    window.Visit(v);
    v("max_velocity_fraction", max_velocity_fraction, "", "v_max as a fraction of the window",
      core::InHalfOpenRange(0.0, 1.0));
    v("time_step", time_step, "iterations", "delta t of Eq. 3.4", core::GreaterThan(0.0));
    v("still_tolerance", still_tolerance, "", "swarm still: moves below this window fraction",
      core::AtLeast(0.0));
    v("still_iterations", still_iterations, "iterations", "... for this many iterations",
      core::AtLeast(1));
    v("seed_initial_guess", seed_initial_guess, "", "one particle starts at the guess");
    v("seed", seed, "", "random seed");
    field.Visit(v);
  }
  void Validate() const;
  std::int64_t EvaluationBudget() const;

  // The thesis' method: constant ω, global best, the shared field (Eq. 3.1–3.4 as printed).
  static PsoOptions Thesis() { return {}; }
  // For the hybrids' global stage: a coarse wide field (10 cm, 0.6 m) and 90 points are enough
  // to find the basin that the local stage then refines on the fine field.
  static PsoOptions Global() {
    return {.swarm_size = 40,
            .max_iterations = 40,
            .field = {.resolution_meters = 0.1, .truncation_meters = 0.6, .max_points = 90}};
  }
};

// The swarm core, independent of scan matching (the bench runs it on other objectives).
// Minimises over the box [lower, upper] in 3 dimensions; `evaluate` gets the swarm as
// structure-of-arrays and writes one cost per particle.
using SwarmBatchCost = std::function<void(std::span<const double> x0, std::span<const double> x1,
                                          std::span<const double> x2, std::span<double> costs)>;
struct SwarmResult {
  std::array<double, 3> best{};
  double best_cost = 0.0;
  int iterations = 0;
  std::int64_t evaluations = 0;
  TerminationReason termination = TerminationReason::kMaxIterations;
};
SwarmResult MinimizeWithSwarm(const PsoOptions& options, const std::array<double, 3>& lower,
                              const std::array<double, 3>& upper,
                              const std::array<double, 3>& start, const SwarmBatchCost& evaluate);
// The same, for a cost that can stop early: the swarm only needs to know whether a particle beat
// its personal best, so `evaluate` gets those bests as `bounds` (+inf at the start) and may
// return, for a particle whose cost reaches its bound, any value >= the bound
// (Objective::EvaluateBatchBelow). The swarm moves exactly as with exact costs.
using SwarmBoundedBatchCost = std::function<void(
    std::span<const double> x0, std::span<const double> x1, std::span<const double> x2,
    std::span<const double> bounds, std::span<double> costs)>;
SwarmResult MinimizeWithSwarm(const PsoOptions& options, const std::array<double, 3>& lower,
                              const std::array<double, 3>& upper,
                              const std::array<double, 3>& start,
                              const SwarmBoundedBatchCost& evaluate);

class PsoScanMatcher : public ScanMatcher {
 public:
  explicit PsoScanMatcher(const PsoOptions& options = PsoOptions::Thesis());
  std::string name() const override { return "pso"; }
  SolverBudget budget() const override;
  void set_seed(std::uint64_t seed) override { options_.seed = seed; }
  std::optional<SearchWindow> default_window() const override { return options_.window; }
  const PsoOptions& options() const { return options_; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  PsoOptions options_;
};

}  // namespace omnilrf::solvers
