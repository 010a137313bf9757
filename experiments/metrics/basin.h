// The convergence-basin protocol on real scan pairs (../shared/data/README.md, "The
// convergence-basin protocol"): how far from the truth a scan matcher may start and still land
// within 0.10 m and 2° of it.
//
// - Pairs: scans (i, i+1) in file order for i = 0, stride, 2·stride, ...
// - Truth: the relative pose of the corrected poses, T_i⁻¹ T_{i+1}.
// - Initial guess: truth with x += t cos φ, y += t sin φ, θ += ±r, φ uniform and the sign random,
//   drawn per (pair, cell) from core::DeriveSeed(seed, "basin", pair * cells + cell) — the same
//   guesses for every solver — for every t ∈ {0, 0.1, 0.2, 0.3, 0.5, 1.0} m and
//   r ∈ {0, 5, 10, 20, 30, 45}° (36 cells).
// - Success: translation error ≤ 0.10 m and rotation error ≤ 2°.
// - Reported: success rate per cell, their mean ("grid average"), the mean error of the
//   successes per cell, and the median wall time per match on one thread, timed around the whole
//   ScanMatcher::Match call (so it includes preparing the reference: field, kd-tree).
// Stochastic solvers are re-seeded per match from DeriveSeed(seed, "basin-solver", trial), so a
// run repeats exactly (timing aside), and the trials may run on any number of threads: each
// thread has its own matcher, every trial's outcome is stored by its index, and the outcomes are
// combined in trial order, so the result does not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::experiments::metrics {

struct BasinProtocol {
  int stride = 1;  // pairs (i, i+1) for i = 0, stride, ...
  std::uint64_t seed = 1;
  std::vector<double> translations_meters = {0.0, 0.1, 0.2, 0.3, 0.5, 1.0};
  std::vector<double> rotations_degrees = {0.0, 5.0, 10.0, 20.0, 30.0, 45.0};
  double success_translation_meters = 0.10;
  double success_rotation_degrees = 2.0;
  // Use only the first `max_pairs` pairs (0: all) — for quick looks, not for reported figures.
  int max_pairs = 0;
  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

// A scan with its reference-truth pose (e.g. a CARMEN corrected pose).
struct PosedScan {
  sensors::LaserScan scan;
  core::Pose2 truth_pose;
};

// The log's scans with their reported poses as truth (the *-corrected logs' SLAM poses).
std::vector<PosedScan> PosedScansOf(const io::CarmenLog& log);

struct BasinPair {
  int index = 0;  // i of the pair (i, i+1)
  const sensors::LaserScan* reference = nullptr;
  const sensors::LaserScan* source = nullptr;
  core::Pose2 truth;  // T_i⁻¹ T_{i+1}
};

// The protocol's pairs over `scans` (pointers into it: keep `scans` alive).
std::vector<BasinPair> MakeBasinPairs(const std::vector<PosedScan>& scans,
                                      const BasinProtocol& protocol);

// The initial guess of (pair number `pair`, cell (t_index, r_index)).
core::Pose2 BasinInitialGuess(const core::Pose2& truth, const BasinProtocol& protocol, size_t pair,
                              size_t t_index, size_t r_index);

// The protocol's success test of a match ending at `estimate` (0.10 m and 2° by default).
bool BasinSuccess(const core::Pose2& estimate, const core::Pose2& truth,
                  const BasinProtocol& protocol);

struct BasinCell {
  double t_m = 0.0;
  double r_deg = 0.0;
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;
  double mean_error_m = 0.0;    // over successes (NaN when none)
  double mean_error_deg = 0.0;  // over successes (NaN when none)
};

struct BasinSolverResult {
  std::string name;
  int pairs = 0;
  double grid_average = 0.0;  // mean of the cells' success rates
  double median_ms_per_pair = 0.0;
  double mean_ms_per_pair = 0.0;
  // Pose evaluations per match (MatchResult::evaluations; an ICP pairing pass counts as one),
  // over every trial, failed ones included.
  double mean_evaluations = 0.0;
  std::vector<BasinCell> cells;  // t-major: cells[t_index * rotations + r_index]
  // Matches that threw (counted as failures; the first message kept).
  int errors = 0;
  std::string first_error;

  const BasinCell* Cell(double t_m, double r_deg) const;
};

// Runs `matcher` over every pair and cell on the calling thread. `progress(done, total)` is
// called now and then.
BasinSolverResult RunBasin(solvers::ScanMatcher& matcher, const std::vector<BasinPair>& pairs,
                           const BasinProtocol& protocol,
                           const std::function<void(size_t, size_t)>& progress = {});

// Makes one matcher per thread (a ScanMatcher instance is not thread-safe; separate ones are).
using MatcherFactory = std::function<std::unique_ptr<solvers::ScanMatcher>()>;

// As above, with the (pair, cell) trials shared out over `threads` threads (>= 1), each with its
// own matcher from `make_matcher`. Bit-identical to the one-thread run, timing aside. `progress`
// is called on the calling thread only.
BasinSolverResult RunBasin(const MatcherFactory& make_matcher, const std::vector<BasinPair>& pairs,
                           const BasinProtocol& protocol, int threads,
                           const std::function<void(size_t, size_t)>& progress = {});

}  // namespace omnilrf::experiments::metrics
