// `omnilrf evaluate ape` and `omnilrf evaluate rpe`: absolute and relative pose error of an
// estimated trajectory against a reference, as evo_ape / evo_rpe compute them
// (experiments/metrics/trajectory_errors.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/cli/command.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/errors_json.h"
#include "experiments/metrics/trajectory_errors.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {
namespace {

struct TrajectoryErrorArgs {
  std::string reference;
  std::string estimate;
  std::string reference_times;
  std::string estimate_times;
  std::string align = "none";
  double max_time_diff_seconds = 0.01;
  double time_offset_seconds = 0.0;
  double delta = 1.0;
  std::string delta_unit = "frames";
  bool all_pairs = false;
  std::string json;
  std::string csv;
};

std::string StatisticsLine(const metrics::ErrorStatistics& s, int digits) {
  char text[256];
  std::snprintf(text, sizeof(text),
                "rmse %.*f  mean %.*f  median %.*f  std %.*f  min %.*f  max %.*f", digits, s.rmse,
                digits, s.mean, digits, s.median, digits, s.std, digits, s.min, digits, s.max);
  return text;
}

std::string TimeSpan(const std::vector<io::TrajectoryPose>& poses) {
  double low = poses.front().time_seconds, high = low;
  for (const io::TrajectoryPose& p : poses) {
    low = std::min(low, p.time_seconds);
    high = std::max(high, p.time_seconds);
  }
  char text[96];
  std::snprintf(text, sizeof(text), "%.3f–%.3f s", low, high);
  return text;
}

// The subcommand `name` of `evaluate` with the options ape and rpe share.
CLI::App* AddCommand(CLI::App* evaluate, const std::string& name, const std::string& description,
                     TrajectoryErrorArgs* args) {
  CLI::App* command = evaluate->add_subcommand(name, description);
  const std::string formats =
      " (format by extension: .tum, .kitti, else time_seconds x_meters y_meters theta_radians)";
  command
      ->add_option("--reference", args->reference, "reference (ground truth) trajectory" + formats)
      ->required();
  command->add_option("--estimate", args->estimate, "estimated trajectory" + formats)->required();
  command->add_option("--reference-times", args->reference_times,
                      "times file (one time_seconds per line) for a .kitti reference; default: "
                      "frame index k is time k s");
  command->add_option("--estimate-times", args->estimate_times,
                      "times file for a .kitti estimate (as --reference-times)");
  command
      ->add_option("--max-time-diff", args->max_time_diff_seconds,
                   "pair poses at most this many seconds apart (s)")
      ->check(NonNegative())
      ->capture_default_str();
  command
      ->add_option("--time-offset", args->time_offset_seconds,
                   "seconds added to the estimate's times before pairing (s)")
      ->capture_default_str();
  command
      ->add_option("--align", args->align,
                   "se2: move the estimate by the rigid motion that best fits its positions to "
                   "the reference's (least squares, Umeyama); none: compare as given")
      ->check(CLI::IsMember({"none", "se2"}))
      ->capture_default_str();
  command->add_option(
      "--json", args->json,
      "write the statistics as JSON here (translation_m, rotation_deg, pairs, ...)");
  command->add_option("--csv", args->csv,
                      "write one row per pair here (times in s, translation_error_m, "
                      "rotation_error_deg)");
  return command;
}

// Reads both trajectories and pairs them; throws core::DataError naming the file at fault.
std::vector<metrics::PosePair> ReadAndAssociate(const TrajectoryErrorArgs& args,
                                                const metrics::TrajectoryAlignment alignment,
                                                size_t* reference_poses, size_t* estimate_poses) {
  const std::vector<io::TrajectoryPose> reference =
      io::ReadTrajectory(args.reference, {.kitti_times_path = args.reference_times});
  const std::vector<io::TrajectoryPose> estimate =
      io::ReadTrajectory(args.estimate, {.kitti_times_path = args.estimate_times});
  *reference_poses = reference.size();
  *estimate_poses = estimate.size();
  std::vector<metrics::PosePair> pairs =
      metrics::AssociatePoses(reference, estimate,
                              {.max_time_difference_seconds = args.max_time_diff_seconds,
                               .estimate_time_offset_seconds = args.time_offset_seconds});
  if (pairs.empty()) {
    throw core::DataError(args.estimate, 0,
                          "no pose within " + io::ShortestNumber(args.max_time_diff_seconds) +
                              " s of a reference pose (estimate " + TimeSpan(estimate) +
                              ", reference " + TimeSpan(reference) + " in " + args.reference +
                              "); --time-offset or --max-time-diff pairs them");
  }
  if (alignment == metrics::TrajectoryAlignment::kSe2 && pairs.size() < 2) {
    throw core::DataError(args.estimate, 0,
                          "only 1 pose pairs with the reference; --align se2 needs at least 2");
  }
  return pairs;
}

void Report(const std::string& metric, const TrajectoryErrorArgs& args,
            const std::vector<metrics::PosePair>& pairs, const metrics::TrajectoryErrors& errors,
            nlohmann::json json) {
  json["metric"] = metric;
  json.update(metrics::TrajectoryErrorsToJson(errors));
  json["poses_associated"] = pairs.size();
  json["max_time_diff_s"] = args.max_time_diff_seconds;
  json["time_offset_s"] = args.time_offset_seconds;
  json["reference"] = args.reference;
  json["estimate"] = args.estimate;

  std::string csv =
      metric == "ape"
          ? "reference_time_s,estimate_time_s,translation_error_m,rotation_error_deg\n"
          : "from_reference_time_s,to_reference_time_s,from_estimate_time_s,to_estimate_time_s,"
            "translation_error_m,rotation_error_deg\n";
  for (size_t k = 0; k < errors.index_pairs.size(); ++k) {
    const auto [i, j] = errors.index_pairs[k];
    csv += io::ShortestNumber(pairs[i].reference_time_seconds) + ",";
    if (metric == "ape") {
      csv += io::ShortestNumber(pairs[i].estimate_time_seconds) + ",";
    } else {
      csv += io::ShortestNumber(pairs[j].reference_time_seconds) + "," +
             io::ShortestNumber(pairs[i].estimate_time_seconds) + "," +
             io::ShortestNumber(pairs[j].estimate_time_seconds) + ",";
    }
    csv += io::ShortestNumber(errors.translation_errors_meters[k]) + "," +
           io::ShortestNumber(errors.rotation_errors_degrees[k]) + "\n";
  }
  if (!args.json.empty()) io::WriteFileAtomically(args.json, json.dump(2) + "\n");
  if (!args.csv.empty()) io::WriteFileAtomically(args.csv, csv);
  std::cout << metric << ": " << errors.translation_meters.count << " pairs of " << pairs.size()
            << " associated poses (align " << json["align"].get<std::string>()
            << ")\n  translation_m  " << StatisticsLine(errors.translation_meters, 4)
            << "\n  rotation_deg   " << StatisticsLine(errors.rotation_degrees, 3) << "\n";
}

}  // namespace

void AddTrajectoryErrorCommands(CLI::App* evaluate) {
  auto ape_args = std::make_shared<TrajectoryErrorArgs>();
  CLI::App* ape = AddCommand(
      evaluate, "ape",
      "Absolute pose error (evo_ape): for each pose of the estimate paired in time with one of "
      "the reference, after the optional SE(2) alignment, the translation error (m) and rotation "
      "error (deg); rmse, mean, median, std, min and max of both",
      ape_args.get());
  ape->callback([ape_args] {
    const TrajectoryErrorArgs& args = *ape_args;
    const auto alignment = *metrics::TrajectoryAlignmentFromString(args.align);
    size_t reference_poses = 0, estimate_poses = 0;
    const std::vector<metrics::PosePair> pairs =
        ReadAndAssociate(args, alignment, &reference_poses, &estimate_poses);
    const metrics::TrajectoryErrors errors = metrics::ComputeApe(pairs, alignment);
    Report("ape", args, pairs, errors,
           {{"reference_poses", reference_poses}, {"estimate_poses", estimate_poses}});
  });

  auto rpe_args = std::make_shared<TrajectoryErrorArgs>();
  CLI::App* rpe = AddCommand(
      evaluate, "rpe",
      "Relative pose error (evo_rpe): the error of the estimate's motion between two paired "
      "poses `--delta` apart against the reference's, translation (m) and rotation (deg); rmse, "
      "mean, median, std, min and max of both",
      rpe_args.get());
  rpe->add_option("--delta", rpe_args->delta,
                  "distance between the two poses of a pair: frames (a whole number >= 1) or "
                  "metres of reference path, by --delta-unit")
      ->check(Positive())
      ->capture_default_str();
  rpe->add_option("--delta-unit", rpe_args->delta_unit,
                  "frames: the pose delta frames later; m: the first pose at least delta metres "
                  "of reference path later")
      ->check(CLI::IsMember({"frames", "m"}))
      ->capture_default_str();
  rpe->add_flag("--all-pairs", rpe_args->all_pairs,
                "start a pair at every pose, not a chain of pairs without overlap");
  rpe->callback([rpe_args] {
    const TrajectoryErrorArgs& args = *rpe_args;
    const metrics::RpeOptions options{
        .delta = args.delta,
        .delta_unit = *metrics::RpeDeltaUnitFromString(args.delta_unit),
        .all_pairs = args.all_pairs,
        .alignment = *metrics::TrajectoryAlignmentFromString(args.align)};
    if (options.delta_unit == metrics::RpeDeltaUnit::kFrames &&
        args.delta != std::floor(args.delta)) {
      throw core::InvalidOptions("--delta " + io::ShortestNumber(args.delta) +
                                 ": must be a whole number of frames with --delta-unit frames");
    }
    size_t reference_poses = 0, estimate_poses = 0;
    const std::vector<metrics::PosePair> pairs =
        ReadAndAssociate(args, options.alignment, &reference_poses, &estimate_poses);
    if (metrics::RpeIndexPairs(pairs, options).empty()) {
      throw core::DataError(args.reference, 0,
                            "no two of the " + std::to_string(pairs.size()) +
                                " associated poses are " + io::ShortestNumber(args.delta) + " " +
                                args.delta_unit + " apart (--delta " +
                                io::ShortestNumber(args.delta) + " --delta-unit " +
                                args.delta_unit + "); a smaller --delta gives pairs");
    }
    const metrics::TrajectoryErrors errors = metrics::ComputeRpe(pairs, options);
    Report("rpe", args, pairs, errors,
           {{"reference_poses", reference_poses},
            {"estimate_poses", estimate_poses},
            {"delta", args.delta},
            {"delta_unit", args.delta_unit},
            {"all_pairs", args.all_pairs}});
  });
}

}  // namespace omnilrf::experiments::cli
