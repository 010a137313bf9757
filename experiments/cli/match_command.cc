// `omnilrf match basin`: the convergence basin of scan matchers on a real CARMEN log
// (experiments/metrics/basin.h has the protocol).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/ros_bag.h"
#include "experiments/metrics/basin.h"
#include "experiments/metrics/basin_json.h"
#include "models/core/error.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::cli {
namespace {

// "NAME" or "NAME[key=value,...]".
std::unique_ptr<solvers::ScanMatcher> MakeSolver(const std::string& spec) {
  const size_t open = spec.find('[');
  if (open == std::string::npos) return solvers::CreateScanMatcher(spec);
  if (spec.back() != ']') {
    throw core::InvalidOptions("--solver '" + spec + "': expected NAME or NAME[key=value,...]");
  }
  return solvers::CreateScanMatcher(spec.substr(0, open),
                                    spec.substr(open + 1, spec.size() - open - 2));
}

void RunBasinCommand(const std::string& log_path, int stride, std::vector<std::string> specs,
                     std::uint64_t seed, const std::string& json_path, int max_pairs,
                     double max_range_meters) {
  io::CarmenReadOptions read_options;
  if (max_range_meters > 0.0) read_options.max_range_meters = max_range_meters;
  const io::CarmenLog log = io::ReadLaserLog(log_path, read_options);
  const std::vector<metrics::PosedScan> scans = metrics::PosedScansOf(log);
  metrics::BasinProtocol protocol;
  protocol.stride = stride;
  protocol.seed = seed;
  protocol.max_pairs = max_pairs;
  const std::vector<metrics::BasinPair> pairs = metrics::MakeBasinPairs(scans, protocol);
  if (pairs.empty()) {
    throw core::DataError(log_path, 0, "fewer than two laser scans: no pair to match");
  }
  if (specs.empty()) specs = solvers::RegisteredSolverNames();
  // Create every solver first: a bad name or option fails before hours of work.
  std::vector<std::unique_ptr<solvers::ScanMatcher>> matchers;
  for (const std::string& spec : specs) matchers.push_back(MakeSolver(spec));

  std::printf("%s: %zu scans, %zu pairs (stride %d), %zu cells, seed %llu\n", log_path.c_str(),
              scans.size(), pairs.size(), stride,
              protocol.translations_meters.size() * protocol.rotations_degrees.size(),
              static_cast<unsigned long long>(seed));
  std::printf("%-22s %8s %10s %10s %10s %10s %12s\n", "solver", "grid", "(1m,30)", "(0.3m,10)",
              "median_ms", "mean_ms", "evaluations");
  std::fflush(stdout);
  nlohmann::json solvers_json = nlohmann::json::array();
  Progress progress(ShowProgress());
  for (size_t k = 0; k < matchers.size(); ++k) {
    const std::string label = matchers[k]->name();
    const metrics::BasinSolverResult result =
        metrics::RunBasin(*matchers[k], pairs, protocol, [&](size_t done, size_t total) {
          progress.Set(label, static_cast<double>(done) / static_cast<double>(total));
        });
    progress.Finish();
    const metrics::BasinCell* far = result.Cell(1.0, 30.0);
    const metrics::BasinCell* near = result.Cell(0.3, 10.0);
    std::printf("%-22s %8.3f %10.3f %10.3f %10.3f %10.3f %12.1f\n", result.name.c_str(),
                result.grid_average, far ? far->success_rate : NAN, near ? near->success_rate : NAN,
                result.median_ms_per_pair, result.mean_ms_per_pair, result.mean_evaluations);
    if (result.errors > 0) {
      std::printf("  %d matches failed with an error, first: %s\n", result.errors,
                  result.first_error.c_str());
    }
    std::fflush(stdout);
    solvers_json.push_back(metrics::BasinResultToJson(result, specs[k]));
  }
  if (!json_path.empty()) {
    nlohmann::json protocol_json = {
        {"log", log_path},
        {"scans", scans.size()},
        {"stride", stride},
        {"seed", seed},
        {"max_pairs", max_pairs},
        {"translations_m", protocol.translations_meters},
        {"rotations_deg", protocol.rotations_degrees},
        {"success_translation_m", protocol.success_translation_meters},
        {"success_rotation_deg", protocol.success_rotation_degrees},
        {"timing", "median wall time per match on one thread, including preparing the reference"},
        {"no_return_threshold_m", metrics::NumberOrNull(log.no_return_threshold_meters)},
    };
    const nlohmann::json document = {{"protocol", protocol_json}, {"solvers", solvers_json}};
    io::WriteFileAtomically(json_path, document.dump(2) + "\n");
  }
}

}  // namespace

void AddMatchCommand(CLI::App& app) {
  CLI::App* match = app.add_subcommand("match", "Scan-matching experiments on real logs");
  match->require_subcommand(1);
  struct Args {
    std::string log;
    int stride = 1;
    std::vector<std::string> solvers;
    std::uint64_t seed = 1;
    std::string json;
    int max_pairs = 0;
    double max_range_meters = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* basin = match->add_subcommand(
      "basin",
      "Convergence basin on a CARMEN log: pairs (i, i+1) every --stride scans, 36 cells of "
      "initial error (0-1 m x 0-45 deg), success <= 0.10 m and <= 2 deg "
      "(protocol: ../shared/data/README.md)");
  basin->add_option("--log", args->log, "CARMEN log (.log or .log.gz); truth = corrected poses")
      ->required();
  basin->add_option("--stride", args->stride, "pair every K-th scan with its successor")
      ->check(Positive())
      ->capture_default_str();
  basin->add_option("--solver", args->solvers,
                    "solver NAME or NAME[key=value,...] (repeatable; default: every registered "
                    "solver, see `omnilrf solvers`)");
  basin->add_option("--seed", args->seed, "seed of the initial-guess perturbations")
      ->capture_default_str();
  basin->add_option("--json", args->json, "write the results as JSON here (atomically)");
  basin->add_option("--max-pairs", args->max_pairs, "only the first N pairs (0: all; quick looks)")
      ->check(NonNegative());
  basin
      ->add_option("--max-range", args->max_range_meters,
                   "readings at or above this (m) are no return (default: detect the code)")
      ->check(Positive());
  basin->callback([args] {
    RunBasinCommand(args->log, args->stride, args->solvers, args->seed, args->json, args->max_pairs,
                    args->max_range_meters);
  });
}

}  // namespace omnilrf::experiments::cli
