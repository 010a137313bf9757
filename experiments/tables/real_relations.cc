// real-relations: incremental localisation and localisation with loop closure on the three public
// benchmark logs of ../shared/data, scored with the relations of Kümmerle et al. 2009 ("On
// measuring the accuracy of SLAM algorithms"): the raw odometry, omnilrf's trajectories, and the
// logs' own corrected poses as a check of the metric (intel: 0.068 ± 0.077 m in the data's
// README); the published rows (scan matching, RBPF, graph mapping, Cartographer) are the typed-in
// side table, labelled as published.
//
// One set of localiser defaults for every log (no per-log settings: a user's own log gets the
// same). Default set: the fastest good solver (ceres) on each log without and with loop closure,
// plus an occupancy map of each loop-closed trajectory. `omnilrf reproduce --full`: every solver
// family on every log with and without loop closure, and ceres without the match judge
// (judge_sigmas=0, min_overlap=0: the localiser before it) for comparison.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/figures/plot.h"
#include "experiments/io/relations.h"
#include "experiments/pipelines/localize_log.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/core/option_schema.h"
#include "models/core/rng.h"
#include "solvers/loop_closing_localizer.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::tables {
namespace {

struct RelationLog {
  std::string name;
  std::string log_file;        // under data_dir
  std::string relations_file;  // under data_dir
  double offset_seconds;       // the data README's offsets
  bool slow;                   // fr079's 4791 scans: not in --quick
};

const std::vector<RelationLog>& Logs() {
  static const std::vector<RelationLog> logs = {
      {"intel", "carmen/intel-corrected.log.gz", "relations/intel.relations", 976052857.33753,
       false},
      {"aces", "carmen/aces-corrected.log.gz", "relations/aces.relations", 70.14, false},
      {"fr079", "carmen/freiburg-079-corrected.log.gz", "relations/fr079.relations", 1211.38, true},
  };
  return logs;
}

// The localiser before the match judge (doubtful matches kept as they were), for --full.
constexpr const char* kUnjudgedSettings = "judge_sigmas=0,min_overlap=0";

const std::vector<std::string>& EverySolver() {
  static const std::vector<std::string> solvers = {
      "icp-point", "icp-line", "pso", "ceres", "nlopt:LN_BOBYQA", "pso+icp-line", "pso+ceres"};
  return solvers;
}

struct Run {
  std::string solver;
  std::string settings;  // localiser options ("" = defaults)
  bool loop_closure = false;
  // The log's odometry made to slip (pipelines::WithSlippingOdometry, world::OdometryErrorOptions::
  // SlipperyFloor): the same defaults on odometry nobody tuned them on.
  bool slipping = false;
};

std::vector<Run> RunsFor(const RunContext& context) {
  std::vector<Run> runs;
  if (context.full) {
    for (const std::string& s : EverySolver()) {
      runs.push_back({s, ""});
      runs.push_back({s, "", true});
    }
    runs.push_back({"ceres", kUnjudgedSettings});
    // The field's own matchers (solvers/peers) in the same localiser, incremental.
    for (const std::string& peer : solvers::PeerSolverNames()) runs.push_back({peer, ""});
  } else {
    runs.push_back({"ceres", ""});
    runs.push_back({"ceres", "", true});
  }
  if (!context.quick) {  // a smoke test needs no second odometry
    runs.push_back({"ceres", "", false, true});
    runs.push_back({"ceres", "", true, true});
  }
  return runs;
}

std::string MethodName(const Run& run) {
  const std::vector<std::string> peers = solvers::PeerSolverNames();
  const bool peer = std::find(peers.begin(), peers.end(), run.solver) != peers.end();
  return (peer ? "" : "omnilrf ") + run.solver +
         (run.loop_closure ? " + loop closure" : " (incremental)") +
         (run.slipping ? ", slipping odometry" : "");
}

// A trajectory's relation errors under both interpolations (metrics/relations.h).
struct RowErrors {
  metrics::RelationErrors nearest, bracket;
};

RowErrors ErrorsOf(const io::CarmenLog& log, std::span<const io::TrajectoryPose> trajectory,
                   std::span<const io::Relation> relations, double offset_seconds) {
  return {pipelines::LogRelationErrors(log, trajectory, relations, offset_seconds,
                                       metrics::RelationInterpolation::kNearest),
          pipelines::LogRelationErrors(log, trajectory, relations, offset_seconds,
                                       metrics::RelationInterpolation::kBracket)};
}

std::vector<io::Cell> ErrorRow(const std::string& log, const std::string& method,
                               const std::string& settings, const RowErrors& errors, size_t total,
                               io::Cell seconds_per_scan, io::Cell real_time) {
  const metrics::RelationErrors& e = errors.bracket;
  return {log,
          method,
          settings.empty() ? std::string("-") : settings,
          e.translation_mean_meters,
          e.translation_std_meters,
          e.rotation_mean_degrees,
          e.rotation_std_degrees,
          errors.nearest.translation_mean_meters,
          errors.nearest.rotation_mean_degrees,
          static_cast<std::int64_t>(e.count),
          static_cast<std::int64_t>(total),
          seconds_per_scan,
          real_time};
}

// The median distance (s) of the relations' end times from the nearest scan: how far T(t) is
// carried along the raw odometry.
double MedianRelationGapSeconds(const io::CarmenLog& log, std::span<const io::Relation> relations,
                                double offset_seconds) {
  std::vector<double> times, gaps;
  for (const io::CarmenLaserRecord& r : log.scans) times.push_back(r.scan.time);
  std::sort(times.begin(), times.end());
  for (const io::Relation& relation : relations) {
    for (const double t :
         {relation.t1_seconds - offset_seconds, relation.t2_seconds - offset_seconds}) {
      const auto it = std::lower_bound(times.begin(), times.end(), t);
      double gap = std::numeric_limits<double>::infinity();
      if (it != times.end()) gap = *it - t;
      if (it != times.begin()) gap = std::min(gap, t - *std::prev(it));
      gaps.push_back(gap);
    }
  }
  if (gaps.empty()) return 0.0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

// The loop-closure defaults as key = value (the rows use them unchanged).
nlohmann::json LoopClosureDefaults() {
  nlohmann::json defaults = nlohmann::json::object();
  for (const core::OptionDoc& doc : core::DocumentOptions(solvers::LoopClosureOptions{})) {
    defaults[doc.key] = doc.default_value;
  }
  return defaults;
}

io::Table PublishedTable() {
  io::Table t;
  t.columns = {"method (published)", "intel mean (m)", "intel SD (m)", "aces mean (m)",
               "aces SD (m)",        "fr079 mean (m)", "fr079 SD (m)"};
  t.AddRow({std::string("scan matching only (Kümmerle et al. 2009)"), 0.220, 0.296, 0.173, 0.614,
            0.258, 0.427});
  t.AddRow({std::string("RBPF / GMapping (Kümmerle et al. 2009)"), 0.070, 0.083, 0.060, 0.049,
            0.061, 0.044});
  t.AddRow({std::string("graph mapping (Kümmerle et al. 2009)"), 0.031, 0.026, 0.044, 0.044, 0.056,
            0.042});
  t.AddRow({std::string("Cartographer (Hess et al. 2016)"), 0.0229, 0.0239, 0.0375, 0.0426, 0.0452,
            0.0354});
  return t;
}

io::ResultTable RunRealRelations(const RunContext& context) {
  std::vector<const RelationLog*> present;
  for (const RelationLog& log : Logs()) {
    if (context.quick && log.slow) continue;  // fr079's 4791 scans: not a smoke test
    if (RealDataPresent(context, log.log_file) && RealDataPresent(context, log.relations_file)) {
      present.push_back(&log);
    }
  }
  if (present.empty()) return RealDataNotFound(context, Logs().front().log_file);

  io::ResultTable result;
  result.table.columns = {"log",
                          "method",
                          "localiser settings",
                          "translation mean (m)",
                          "translation SD (m)",
                          "rotation mean (deg)",
                          "rotation SD (deg)",
                          "translation mean, nearest (m)",
                          "rotation mean, nearest (deg)",
                          "relations used",
                          "relations",
                          "time per scan (ms)",
                          "real time factor (x)"};
  result.timing_columns = {"time per scan (ms)", "real time factor (x)"};
  std::vector<std::string> missing;
  for (const RelationLog& log : Logs()) {
    if (!(context.quick && log.slow) &&
        std::find(present.begin(), present.end(), &log) == present.end()) {
      missing.push_back(log.name);
    }
  }

  const size_t total_runs = present.size() * (RunsFor(context).size() + 1);
  size_t done = 0;
  std::string gap_note;
  std::vector<std::uint64_t> seeds;
  nlohmann::json runs_config = nlohmann::json::array();
  for (const RelationLog* log : present) {
    const std::filesystem::path data(context.data_dir);
    const io::CarmenLog carmen = io::ReadCarmenLog((data / log->log_file).string());
    const std::vector<io::Relation> relations =
        io::ReadRelations((data / log->relations_file).string());
    const double span_seconds = carmen.scans.back().scan.time - carmen.scans.front().scan.time;
    char gap[64];
    std::snprintf(gap, sizeof(gap), "%s%s %.2f s", gap_note.empty() ? "" : ", ", log->name.c_str(),
                  MedianRelationGapSeconds(carmen, relations, log->offset_seconds));
    gap_note += gap;

    std::vector<io::TrajectoryPose> odometry, corrected;
    for (const io::CarmenLaserRecord& r : carmen.scans) {
      odometry.push_back({r.scan.time, r.odometry_pose});
      corrected.push_back({r.scan.time, r.reported_pose});
    }
    const io::Cell none = std::monostate{};
    result.table.AddRow(ErrorRow(log->name, "raw odometry", "",
                                 ErrorsOf(carmen, odometry, relations, log->offset_seconds),
                                 relations.size(), none, none));
    result.table.AddRow(ErrorRow(
        log->name, "the log's corrected poses (GMapping; a check of the metric)", "",
        ErrorsOf(carmen, corrected, relations, log->offset_seconds), relations.size(), none, none));
    context.progress(static_cast<double>(++done) / static_cast<double>(total_runs));

    bool mapped = false;
    const std::uint64_t slip_seed =
        core::DeriveSeed(context.seed, "real-relations/slip/" + log->name);
    if (!context.quick) seeds.push_back(slip_seed);  // only the slipping rows use it
    std::optional<io::CarmenLog> slipping;
    for (const Run& run : RunsFor(context)) {
      if (run.slipping && !slipping) {
        slipping = pipelines::WithSlippingOdometry(
            carmen, world::OdometryErrorOptions::SlipperyFloor(), slip_seed);
        std::vector<io::TrajectoryPose> slipped;
        for (const io::CarmenLaserRecord& r : slipping->scans) {
          slipped.push_back({r.scan.time, r.odometry_pose});
        }
        result.table.AddRow(ErrorRow(log->name, "slipping odometry", "",
                                     ErrorsOf(carmen, slipped, relations, log->offset_seconds),
                                     relations.size(), none, none));
      }
      // Scored against the recorded log either way: its odometry only carries T(t) from the
      // scans to the relation times, the same for every row.
      const pipelines::LocalizationRun localized = pipelines::LocalizeLog(
          run.slipping ? *slipping : carmen, run.solver, "",
          pipelines::ParseLocalizerOptions(run.settings),
          run.loop_closure ? std::optional(solvers::LoopClosureOptions{}) : std::nullopt);
      const double seconds = localized.wall_time_seconds;
      result.table.AddRow(
          ErrorRow(log->name, MethodName(run), run.settings,
                   ErrorsOf(carmen, localized.trajectory, relations, log->offset_seconds),
                   relations.size(), 1000.0 * seconds / static_cast<double>(carmen.scans.size()),
                   seconds > 0.0 ? span_seconds / seconds : 0.0));
      runs_config.push_back({{"log", log->name},
                             {"solver", run.solver},
                             {"settings", run.settings},
                             {"loop_closure", run.loop_closure}});
      // The map of the default set's loop-closed trajectory of each log.
      if (!mapped && run.loop_closure) {
        std::vector<sensors::LaserScan> scans;
        std::vector<core::Pose2> poses;
        for (size_t k = 0; k < carmen.scans.size(); ++k) {
          scans.push_back(carmen.scans[k].scan);
          poses.push_back(localized.trajectory[k].pose);
        }
        const std::string figure = "real-relations-" + log->name + "-map.png";
        figures::WritePng((std::filesystem::path(context.out_dir) / figure).string(),
                          pipelines::ToMat(pipelines::GridOfScans(scans, poses).ToImage()));
        result.figures.push_back(figure);
        result.figure_captions.push_back("Occupancy grid of " + log->name + " from " +
                                         MethodName(run) +
                                         " (white free, black occupied, gray unknown)");
        mapped = true;
      }
      context.progress(static_cast<double>(++done) / static_cast<double>(total_runs));
    }
  }
  result.seeds = seeds;
  result.thesis = PublishedTable();
  result.thesis_source =
      "published, not the thesis: Kümmerle et al. 2009 (Auton. Robots 27(4)) and Hess et al. 2016 "
      "(ICRA), as listed in ../shared/data/README.md";
  result.config = {{"logs", nlohmann::json::array()},
                   {"runs", runs_config},
                   {"full", context.full},
                   {"unjudged_settings", kUnjudgedSettings},
                   {"loop_closure_options", LoopClosureDefaults()}};
  for (const RelationLog* log : present) {
    result.config["logs"].push_back(
        {{"name", log->name}, {"file", log->log_file}, {"offset_seconds", log->offset_seconds}});
  }
  result.notes = {
      "Relation error of Kümmerle et al. 2009 as in ../shared/data/README.md: for each relation "
      "(t1, t2, Δ) the error of (T(t1)⁻¹ T(t2)) ⊖ Δ, mean and population SD of |translation| and "
      "|yaw|; T(t) is read from the two scans around t, each pose moved along the raw odometry to "
      "t and the two blended by the time fraction ('bracket'; the 'nearest' columns move the "
      "nearest scan's pose alone, the README's rule). Relations "
      "more than 1 s outside the trajectory are left out (one of aces'). Offsets: intel exact, "
      "aces and fr079 fitted (README), so those two are slightly optimistic. The intel "
      "corrected poses score 0.064 ± 0.074 m here against the README's 0.068 ± 0.077 m (the "
      "raw odometry is re-chained across the log's anchor lines; tests/io/io_real_data_test.cc) "
      "by the nearest rule.",
      "omnilrf rows: the incremental localiser (scan-to-map over the 15 nearest keyframes of a "
      "growing keyframe map, odometry increment as the initial guess), from the first scan's "
      "odometry pose, with the default solver options; each match is judged (its correction "
      "against the odometry's learned noise, its overlap) and a doubtful one retried by the "
      "correlative matcher. '+ loop closure' rows add the pose graph of "
      "solvers/loop_closing_localizer.h with its defaults (keyframes as nodes, candidates from "
      "the older keyframes near the estimate verified by a correlative match against their local "
      "map, Cauchy loss on closures, Ceres every few closures and at the end; the config's "
      "loop_closure_options). The published 'scan matching "
      "only' row compares with the incremental rows; RBPF, graph mapping and Cartographer close "
      "loops, like the loop-closure rows.",
      "Relation times fall between the thinned logs' scans (median distance from the nearest "
      "scan: " +
          gap_note +
          "), where T(t) follows the raw odometry, so every trajectory here, "
          "the corrected poses included, carries some of that odometry's error on top of its "
          "own; the published rows come from the full logs, where the gap is milliseconds and "
          "both rules agree. The 'nearest' columns (`omnilrf evaluate relations --interpolation "
          "nearest`) carry the whole gap's odometry error from one side; the main columns share "
          "it out between the two poses the trajectory has around t, the closer estimate of the "
          "error at a scan at t. The difference, alike for the corrected poses and omnilrf's, is "
          "the part of the error the gap costs, not the trajectory.",
      "'slipping odometry' rows: the log's odometry re-integrated as the wheel odometry of a "
      "Pioneer 3-DX on a slippery floor (models/world/robot.h SlipperyFloor: wheel base 3 % short, "
      "turn "
      "skid, three times the simulated floor's random slip; seeded per log) driven by the log's "
      "own odometry increments, so its errors add to the recorded ones — odometry nobody tuned "
      "the defaults on. Added is not always worse: where the recorded odometry under-reports "
      "its turns, the model's over-reported turning partly cancels that, which is why fr079's "
      "slipping odometry row scores better than its raw odometry; what changes for the "
      "localiser is the odometry's noise, and with it the judge's gate. The localiser keeps its "
      "defaults; every row is scored against the recorded log (its odometry only carries T(t) "
      "from the scans to the relation times).",
      "Time per scan and the real-time factor (log duration / wall time of the localiser, one "
      "thread) are timings, not reproducible numbers.",
      "Default set: ceres on each log with the localiser's defaults, without and with loop "
      "closure, on the recorded and on the slipping odometry, the same for every log (--quick "
      "leaves fr079 and the slipping odometry out). `omnilrf reproduce --full` "
      "runs every solver family on every log with and without loop closure, and ceres without "
      "the match judge (the config's unjudged_settings)."};
  if (!missing.empty()) {
    std::string names;
    for (const std::string& m : missing) names += (names.empty() ? "" : ", ") + m;
    result.notes.push_back("Data not found for: " + names + ".");
  }
  return result;
}

}  // namespace

Experiment RealRelations() {
  return {
      "real-relations",
      "Localisation with and without loop closure on intel, aces and fr079: Kümmerle et al. 2009 "
      "relation errors",
      RunRealRelations, /*cost_seconds=*/190};
}

}  // namespace omnilrf::experiments::tables
