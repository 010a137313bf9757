// Absolute and relative pose error (APE, RPE) of an estimated trajectory against a reference:
// the ATE and RPE of the TUM RGB-D benchmark (Sturm et al. 2012, "A benchmark for the evaluation
// of RGB-D SLAM systems", IROS, §VI) with the semantics of evo (Grupp 2017,
// github.com/MichaelGrupp/evo: evo_ape / evo_rpe), in the plane:
//
//  - Association (evo's sync.associate_trajectories): both trajectories are sorted by time; each
//    pose of the shorter one (the estimate when they are equally long) is paired with the pose of
//    the other nearest in time (the earlier on a tie), kept when at most max_time_difference
//    apart. A pose of the longer one may serve several pairs.
//  - Alignment (--align se2, evo's -a without -s): the rigid motion T minimising
//    Σ‖r_k − T e_k‖² over the associated positions, in closed form (Umeyama 1991, "Least-squares
//    estimation of transformation parameters between two point patterns", PAMI 13(4), Eq. 40–42,
//    without scale; Horn 1987 in 2D), applied to every estimate pose: e_k ← T ∘ e_k.
//  - APE_k = r_k⁻¹ ∘ e_k: translation error ‖t‖ (m), rotation error |θ| (deg).
//  - RPE over the index pairs (i, j) of the associated sequence: (r_i⁻¹ r_j)⁻¹ (e_i⁻¹ e_j), same
//    two errors. Pairs (evo's filters): with a delta in frames, j = i + delta; in metres, j is the
//    first pose after i at least delta metres of reference path length from i. By default the
//    pairs chain without overlap (i₀ = 0, i_{n+1} = j_n); all_pairs starts one at every i.
//    Deviation from evo: its metre chain starts at the first pose delta metres from the start,
//    not at the start. RPE is unchanged by any alignment (it cancels in r_i⁻¹ r_j and e_i⁻¹ e_j).
//  - Statistics as evo's: rmse, mean, median (mean of the two middle values for an even count),
//    population std (divide by N), min, max.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "experiments/io/trajectory.h"
#include "models/core/pose2.h"

namespace omnilrf::experiments::metrics {

struct ErrorStatistics {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  // population standard deviation
  double min = 0.0;
  double max = 0.0;
};
// All zero for no values.
ErrorStatistics ComputeErrorStatistics(std::span<const double> values);

struct PoseAssociationOptions {
  // evo's --t_max_diff default: poses further apart in time are not paired. Seconds.
  double max_time_difference_seconds = 0.01;
  // Added to the estimate's times before pairing (evo's --t_offset). Seconds.
  double estimate_time_offset_seconds = 0.0;
  // Throws core::InvalidOptions unless max_time_difference_seconds >= 0 and both are finite.
  void Validate() const;
};

struct PosePair {
  double reference_time_seconds = 0.0;
  double estimate_time_seconds = 0.0;  // as in the file, without the offset
  core::Pose2 reference;
  core::Pose2 estimate;
};

// The association described above, in time order. Empty when nothing pairs.
std::vector<PosePair> AssociatePoses(std::span<const io::TrajectoryPose> reference,
                                     std::span<const io::TrajectoryPose> estimate,
                                     const PoseAssociationOptions& options = {});

enum class TrajectoryAlignment { kNone, kSe2 };
std::string_view ToString(TrajectoryAlignment alignment);  // "none", "se2"
std::optional<TrajectoryAlignment> TrajectoryAlignmentFromString(std::string_view name);

// The T of the alignment above (maps estimate positions onto reference positions). Throws
// core::InvalidInput for fewer than 2 pairs.
core::Pose2 AlignSe2(std::span<const PosePair> pairs);

struct TrajectoryErrors {
  TrajectoryAlignment alignment = TrajectoryAlignment::kNone;
  core::Pose2 alignment_pose;  // T applied to the estimate (identity for kNone)
  // The pairs of indices into the associated sequence each error belongs to: (k, k) for APE,
  // (i, j) for RPE.
  std::vector<std::pair<size_t, size_t>> index_pairs;
  std::vector<double> translation_errors_meters;
  std::vector<double> rotation_errors_degrees;
  ErrorStatistics translation_meters;
  ErrorStatistics rotation_degrees;

  // "rmse 0.052 m / 1.31° (mean 0.047 m / 1.10°) over 812 pairs".
  std::string BriefReport() const;
};

// Throws core::InvalidInput for no pairs, or fewer than 2 with kSe2.
TrajectoryErrors ComputeApe(std::span<const PosePair> pairs,
                            TrajectoryAlignment alignment = TrajectoryAlignment::kNone);

enum class RpeDeltaUnit { kFrames, kMeters };
std::string_view ToString(RpeDeltaUnit unit);  // "frames", "m"
std::optional<RpeDeltaUnit> RpeDeltaUnitFromString(std::string_view name);

struct RpeOptions {
  // Distance between the two poses of a pair: a whole number of frames (>= 1) or metres of
  // reference path (> 0), by delta_unit. evo's default: 1 frame.
  double delta = 1.0;
  RpeDeltaUnit delta_unit = RpeDeltaUnit::kFrames;
  // A pair starting at every pose instead of a chain without overlap (evo's --all_pairs).
  bool all_pairs = false;
  TrajectoryAlignment alignment = TrajectoryAlignment::kNone;
  // Throws core::InvalidOptions naming the field, the value and the rule.
  void Validate() const;
};

// The index pairs of RPE on `pairs` (see above), in order. May be empty.
std::vector<std::pair<size_t, size_t>> RpeIndexPairs(std::span<const PosePair> pairs,
                                                     const RpeOptions& options);

// Throws core::InvalidOptions for bad options, core::InvalidInput when no index pair exists, or
// for fewer than 2 pairs with kSe2.
TrajectoryErrors ComputeRpe(std::span<const PosePair> pairs, const RpeOptions& options = {});

}  // namespace omnilrf::experiments::metrics
