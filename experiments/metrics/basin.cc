#include "experiments/metrics/basin.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"

namespace omnilrf::experiments::metrics {

void BasinProtocol::Validate() const {
  if (stride < 1) {
    throw core::InvalidOptions("BasinProtocol::stride = " + std::to_string(stride) +
                               "; must be >= 1");
  }
  if (translations_meters.empty() || rotations_degrees.empty()) {
    throw core::InvalidOptions("BasinProtocol: the grid of initial errors is empty");
  }
  if (!(success_translation_meters > 0.0) || !(success_rotation_degrees > 0.0)) {
    throw core::InvalidOptions("BasinProtocol: success bounds must be > 0");
  }
  if (max_pairs < 0) {
    throw core::InvalidOptions("BasinProtocol::max_pairs = " + std::to_string(max_pairs) +
                               "; must be >= 0");
  }
}

std::vector<PosedScan> PosedScansOf(const io::CarmenLog& log) {
  std::vector<PosedScan> scans;
  scans.reserve(log.scans.size());
  for (const io::CarmenLaserRecord& record : log.scans) {
    scans.push_back({record.scan, record.reported_pose});
  }
  return scans;
}

std::vector<BasinPair> MakeBasinPairs(const std::vector<PosedScan>& scans,
                                      const BasinProtocol& protocol) {
  protocol.Validate();
  std::vector<BasinPair> pairs;
  for (size_t i = 0; i + 1 < scans.size(); i += static_cast<size_t>(protocol.stride)) {
    if (protocol.max_pairs > 0 && pairs.size() >= static_cast<size_t>(protocol.max_pairs)) break;
    BasinPair pair;
    pair.index = static_cast<int>(i);
    pair.reference = &scans[i].scan;
    pair.source = &scans[i + 1].scan;
    pair.truth = core::Pose2::Between(scans[i].truth_pose, scans[i + 1].truth_pose);
    pairs.push_back(pair);
  }
  return pairs;
}

core::Pose2 BasinInitialGuess(const core::Pose2& truth, const BasinProtocol& protocol, size_t pair,
                              size_t t_index, size_t r_index) {
  const size_t cells = protocol.translations_meters.size() * protocol.rotations_degrees.size();
  const size_t cell = t_index * protocol.rotations_degrees.size() + r_index;
  core::Rng rng(core::DeriveSeed(protocol.seed, "basin", pair * cells + cell));
  const double phi = rng.Uniform(0.0, 2.0 * core::kPi);
  const double sign = rng.Bernoulli(0.5) ? 1.0 : -1.0;
  const double t = protocol.translations_meters[t_index];
  const double r = core::DegreesToRadians(protocol.rotations_degrees[r_index]);
  return core::Pose2(truth.x() + t * std::cos(phi), truth.y() + t * std::sin(phi),
                     truth.theta() + sign * r);
}

const BasinCell* BasinSolverResult::Cell(double t_m, double r_deg) const {
  for (const BasinCell& cell : cells) {
    if (std::abs(cell.t_m - t_m) < 1e-9 && std::abs(cell.r_deg - r_deg) < 1e-9) return &cell;
  }
  return nullptr;
}

bool BasinSuccess(const core::Pose2& estimate, const core::Pose2& truth,
                  const BasinProtocol& protocol) {
  return estimate.TranslationDistance(truth) <= protocol.success_translation_meters &&
         core::RadiansToDegrees(estimate.RotationDistance(truth)) <=
             protocol.success_rotation_degrees;
}

namespace {

// What one (pair, cell) trial gave; stored by trial index so that any thread may run it.
struct TrialOutcome {
  bool success = false;
  double error_m = 0.0;
  double error_deg = 0.0;
  double time_ms = 0.0;
  std::int64_t evaluations = 0;
  bool threw = false;
  std::string error;
};

TrialOutcome RunTrial(solvers::ScanMatcher& matcher, const std::vector<BasinPair>& pairs,
                      const BasinProtocol& protocol, size_t trial) {
  const size_t nt = protocol.translations_meters.size();
  const size_t nr = protocol.rotations_degrees.size();
  const size_t p = trial / (nt * nr);
  const size_t cell = trial % (nt * nr);
  const BasinPair& pair = pairs[p];
  const core::Pose2 guess = BasinInitialGuess(pair.truth, protocol, p, cell / nr, cell % nr);
  matcher.set_seed(core::DeriveSeed(protocol.seed, "basin-solver", trial));
  TrialOutcome outcome;
  core::Stopwatch stopwatch;
  try {
    const solvers::MatchResult match = matcher.Match(*pair.reference, *pair.source, guess);
    outcome.time_ms = stopwatch.ElapsedSeconds() * 1e3;
    outcome.evaluations = match.evaluations;
    outcome.error_m = match.pose.TranslationDistance(pair.truth);
    outcome.error_deg = core::RadiansToDegrees(match.pose.RotationDistance(pair.truth));
    outcome.success = BasinSuccess(match.pose, pair.truth, protocol);
  } catch (const core::Error& e) {
    // e.g. a scan with fewer than two valid beams: a failed trial, not a failed run.
    outcome.time_ms = stopwatch.ElapsedSeconds() * 1e3;
    outcome.threw = true;
    outcome.error = e.what();
  }
  return outcome;
}

// Combines the outcomes in trial order (the sums are then the same for every thread count).
BasinSolverResult Combine(const std::string& name, const std::vector<BasinPair>& pairs,
                          const BasinProtocol& protocol,
                          const std::vector<TrialOutcome>& outcomes) {
  const size_t nt = protocol.translations_meters.size();
  const size_t nr = protocol.rotations_degrees.size();
  BasinSolverResult result;
  result.name = name;
  result.pairs = static_cast<int>(pairs.size());
  result.cells.resize(nt * nr);
  std::vector<double> sum_error_m(nt * nr, 0.0), sum_error_deg(nt * nr, 0.0);
  std::vector<double> times_ms;
  times_ms.reserve(outcomes.size());
  double sum_evaluations = 0.0;
  for (size_t trial = 0; trial < outcomes.size(); ++trial) {
    const TrialOutcome& o = outcomes[trial];
    const size_t cell = trial % (nt * nr);
    BasinCell& c = result.cells[cell];
    ++c.trials;
    times_ms.push_back(o.time_ms);
    sum_evaluations += static_cast<double>(o.evaluations);
    if (o.threw) {
      if (result.errors++ == 0) result.first_error = o.error;
    } else if (o.success) {
      ++c.successes;
      sum_error_m[cell] += o.error_m;
      sum_error_deg[cell] += o.error_deg;
    }
  }
  double sum_rates = 0.0;
  for (size_t ti = 0; ti < nt; ++ti) {
    for (size_t ri = 0; ri < nr; ++ri) {
      BasinCell& c = result.cells[ti * nr + ri];
      c.t_m = protocol.translations_meters[ti];
      c.r_deg = protocol.rotations_degrees[ri];
      c.success_rate = c.trials ? static_cast<double>(c.successes) / c.trials : 0.0;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      c.mean_error_m = c.successes ? sum_error_m[ti * nr + ri] / c.successes : nan;
      c.mean_error_deg = c.successes ? sum_error_deg[ti * nr + ri] / c.successes : nan;
      sum_rates += c.success_rate;
    }
  }
  result.grid_average = sum_rates / static_cast<double>(nt * nr);
  if (!outcomes.empty()) {
    result.mean_evaluations = sum_evaluations / static_cast<double>(outcomes.size());
  }
  if (!times_ms.empty()) {
    double sum = 0.0;
    for (double t : times_ms) sum += t;
    result.mean_ms_per_pair = sum / static_cast<double>(times_ms.size());
    const size_t mid = times_ms.size() / 2;
    std::nth_element(times_ms.begin(), times_ms.begin() + static_cast<long>(mid), times_ms.end());
    result.median_ms_per_pair = times_ms[mid];
  }
  return result;
}

// Runs every trial with matchers[k] on thread k (the calling thread is thread 0); trials are
// handed out one at a time from a shared counter.
BasinSolverResult RunTrials(const std::vector<solvers::ScanMatcher*>& matchers,
                            const std::vector<BasinPair>& pairs, const BasinProtocol& protocol,
                            const std::function<void(size_t, size_t)>& progress) {
  protocol.Validate();
  const size_t total =
      pairs.size() * protocol.translations_meters.size() * protocol.rotations_degrees.size();
  std::vector<TrialOutcome> outcomes(total);
  std::atomic<size_t> next{0}, done{0};
  // An exception other than core::Error (a failed trial) ends the run; the first one is rethrown
  // on the calling thread once every thread has stopped.
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto work = [&](solvers::ScanMatcher& matcher, bool report) {
    try {
      for (size_t trial = next++; trial < total; trial = next++) {
        outcomes[trial] = RunTrial(matcher, pairs, protocol, trial);
        const size_t finished = ++done;
        if (report && progress && finished % 512 == 0) progress(finished, total);
      }
    } catch (...) {
      next = total;
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (size_t k = 1; k < matchers.size(); ++k) {
    threads.emplace_back([&, k] { work(*matchers[k], false); });
  }
  work(*matchers[0], true);
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(total, total);
  return Combine(matchers[0]->name(), pairs, protocol, outcomes);
}

}  // namespace

BasinSolverResult RunBasin(solvers::ScanMatcher& matcher, const std::vector<BasinPair>& pairs,
                           const BasinProtocol& protocol,
                           const std::function<void(size_t, size_t)>& progress) {
  return RunTrials({&matcher}, pairs, protocol, progress);
}

BasinSolverResult RunBasin(const MatcherFactory& make_matcher, const std::vector<BasinPair>& pairs,
                           const BasinProtocol& protocol, int threads,
                           const std::function<void(size_t, size_t)>& progress) {
  if (threads < 1) {
    throw core::InvalidOptions("RunBasin: threads = " + std::to_string(threads) + "; must be >= 1");
  }
  std::vector<std::unique_ptr<solvers::ScanMatcher>> owned;
  std::vector<solvers::ScanMatcher*> matchers;
  for (int k = 0; k < threads; ++k) {
    owned.push_back(make_matcher());
    matchers.push_back(owned.back().get());
  }
  return RunTrials(matchers, pairs, protocol, progress);
}

}  // namespace omnilrf::experiments::metrics
