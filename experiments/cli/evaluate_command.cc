// `omnilrf evaluate relations`: the relation error of Kümmerle et al. 2009 for a trajectory file.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/cli/command.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/relations.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/errors_json.h"
#include "experiments/metrics/relations.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {
namespace {

// Relation end points may lie this far outside the trajectory's time span (the pose is then
// moved along the odometry, or held).
constexpr double kSpanToleranceSeconds = 1.0;
// With the log's odometry (--log) an end point may lie this far outside when the odometry covers
// it: its pose is the nearest scan's moved along the odometry, the data README's rule (ACES's
// last relation ends 1.6 s after its last scan, while its ODOM lines run on).
constexpr double kOdometryToleranceSeconds = 5.0;

std::string Seconds(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.3f", value);
  return text;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app) {
  struct Args {
    std::string trajectory;
    std::string relations;
    double offset_seconds = 0.0;
    bool offset_given = false;
    std::string log;
    std::string json;
    std::string csv;
    bool skip_outside = false;
    std::string interpolation = "bracket";
  };
  auto args = std::make_shared<Args>();
  CLI::App* evaluate = app.add_subcommand("evaluate", "Score a trajectory against ground truth");
  evaluate->require_subcommand(1);
  AddTrajectoryErrorCommands(evaluate);
  CLI::App* command = evaluate->add_subcommand(
      "relations",
      "Relation error (Kümmerle et al. 2009): mean ± std of |translation| (m) and |yaw| (deg) of "
      "(T(t1)⁻¹ T(t2)) ⊖ relation over the relations in the trajectory's time span");
  command
      ->add_option("--trajectory", args->trajectory,
                   "trajectory file (omnilrf localize; .tum and .kitti by extension, KITTI times = "
                   "frame index)")
      ->required();
  command->add_option("--relations", args->relations, "relations file (t1 t2 x y z roll pitch yaw)")
      ->required();
  command
      ->add_option("--offset", args->offset_seconds,
                   "seconds added to the trajectory's times to reach the relations' clock "
                   "(default: the known offset of the log's name, else 0)")
      ->each([args](const std::string&) { args->offset_given = true; });
  command->add_option("--log", args->log,
                      "the CARMEN log the trajectory came from: its raw odometry moves poses from "
                      "the nearest scan to the relation time, and relation times up to 5 s outside "
                      "the trajectory count when the odometry covers them");
  command->add_option("--json", args->json,
                      "write the result as JSON here (mean and std of the errors and of their "
                      "squares, as Cartographer's metrics tool prints them)");
  command->add_option("--csv", args->csv,
                      "write one row per relation used here (t1_s, t2_s, translation_error_m, "
                      "rotation_error_deg and their squares in m2 and deg2)");
  command->add_flag("--skip-outside", args->skip_outside,
                    "leave out relations outside the trajectory's time span instead of failing");
  command
      ->add_option("--interpolation", args->interpolation,
                   "with --log, T(t) between scans: bracket = both neighbouring scans' poses moved "
                   "along the odometry to t and blended by the time fraction (the report's rule); "
                   "nearest = the nearest scan's pose moved to t, so the odometry's whole error "
                   "over the gap is carried from one side (the two agree on full logs)")
      ->check(CLI::IsMember({"nearest", "bracket"}))
      ->capture_default_str();
  command->callback([args] {
    const std::vector<io::TrajectoryPose> trajectory = io::ReadTrajectory(args->trajectory);
    const std::vector<io::Relation> relations = io::ReadRelations(args->relations);
    if (relations.empty()) {
      throw core::DataError(args->relations, 0, "no relations in the file");
    }
    double offset = args->offset_seconds;
    if (!args->offset_given) {
      const auto known =
          metrics::KnownLogTimeOffsetSeconds(args->log.empty() ? args->trajectory : args->log);
      offset = known.value_or(0.0);
    }
    io::OdometryTrack odometry;
    if (!args->log.empty()) odometry = io::ReadLaserLog(args->log).odometry_track;

    double begin = trajectory.front().time_seconds, end = begin;
    for (const io::TrajectoryPose& p : trajectory) {
      begin = std::min(begin, p.time_seconds);
      end = std::max(end, p.time_seconds);
    }
    double low = begin + offset - kSpanToleranceSeconds;
    double high = end + offset + kSpanToleranceSeconds;
    if (!odometry.empty()) {
      low = std::min(
          low, std::max(begin - kOdometryToleranceSeconds, odometry.begin_time_seconds()) + offset);
      high = std::max(
          high, std::min(end + kOdometryToleranceSeconds, odometry.end_time_seconds()) + offset);
    }
    std::vector<io::Relation> inside;
    const io::Relation* first_outside = nullptr;
    for (const io::Relation& r : relations) {
      const bool in = r.t1_seconds >= low && r.t1_seconds <= high && r.t2_seconds >= low &&
                      r.t2_seconds <= high;
      if (in) {
        inside.push_back(r);
      } else if (!first_outside) {
        first_outside = &r;
      }
    }
    const std::string span = "[" + Seconds(begin + offset) + ", " + Seconds(end + offset) + "] s";
    if (inside.empty()) {
      throw core::DataError(args->relations, 0,
                            "no relation falls inside the trajectory's time span " + span +
                                " with --offset " + Seconds(offset) +
                                " s; the offset matches nothing (intel needs 976052857.33753)");
    }
    if (first_outside && !args->skip_outside) {
      throw core::DataError(args->relations, first_outside->line,
                            "relation times " + Seconds(first_outside->t1_seconds) + " / " +
                                Seconds(first_outside->t2_seconds) +
                                " s fall outside the trajectory's time span " + span + " (offset " +
                                Seconds(offset) + " s; " +
                                std::to_string(relations.size() - inside.size()) + " of " +
                                std::to_string(relations.size()) +
                                " relations outside; --skip-outside ignores them)");
    }

    std::vector<metrics::TimedPose> timed;
    timed.reserve(trajectory.size());
    for (const io::TrajectoryPose& p : trajectory) timed.push_back({p.time_seconds, p.pose});
    const metrics::RelationPoseLookup lookup(
        timed, odometry, metrics::RelationInterpolationFromString(args->interpolation));
    const metrics::RelationErrors errors =
        metrics::EvaluateRelations(lookup, inside, {.time_offset_seconds = offset});
    nlohmann::json json = metrics::RelationErrorsToJson(errors);
    json.update({{"relations_total", relations.size()},
                 {"offset_seconds", offset},
                 {"trajectory", args->trajectory},
                 {"relations", args->relations},
                 {"odometry_from_log", !args->log.empty()},
                 {"interpolation", args->interpolation}});
    std::string csv =
        "t1_s,t2_s,translation_error_m,rotation_error_deg,squared_translation_error_m2,"
        "squared_rotation_error_deg2\n";
    for (size_t k = 0; k < inside.size(); ++k) {
      const double t = errors.translation_errors_meters[k], r = errors.rotation_errors_degrees[k];
      for (const double value : {inside[k].t1_seconds, inside[k].t2_seconds, t, r, t * t, r * r}) {
        csv += io::ShortestNumber(value) + ",";
      }
      csv.back() = '\n';
    }
    if (!args->json.empty()) io::WriteFileAtomically(args->json, json.dump(2) + "\n");
    if (!args->csv.empty()) io::WriteFileAtomically(args->csv, csv);
    std::cout << errors.BriefReport() << " (" << errors.count << " of " << relations.size()
              << " relations)\n";
  });
}

}  // namespace omnilrf::experiments::cli
