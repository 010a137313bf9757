#include "solvers/icp_point.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "models/core/angles.h"
#include "solvers/kd_tree.h"
#include "solvers/option_schema.h"

namespace omnilrf::solvers {

void IcpPointOptions::Validate() const {
  using internal::Require;
  constexpr std::string_view kOwner = "IcpPointOptions";
  Require(max_iterations >= 1, kOwner, "max_iterations", max_iterations, ">= 1");
  Require(max_correspondence_distance_meters > 0.0, kOwner, "max_correspondence_distance_meters",
          max_correspondence_distance_meters, "> 0");
  Require(trim_fraction > 0.0 && trim_fraction <= 1.0, kOwner, "trim_fraction", trim_fraction,
          "in (0, 1]");
  Require(min_correspondences >= 2, kOwner, "min_correspondences", min_correspondences, ">= 2");
  Require(translation_tolerance_meters >= 0.0, kOwner, "translation_tolerance_meters",
          translation_tolerance_meters, ">= 0");
  Require(rotation_tolerance_radians >= 0.0, kOwner, "rotation_tolerance_radians",
          rotation_tolerance_radians, ">= 0");
}

IcpPointScanMatcher::IcpPointScanMatcher(const IcpPointOptions& options) : options_(options) {
  options_.Validate();
}

SearchOutcome IcpPointScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const KdTree2 tree(problem.reference());
  const std::span<const Eigen::Vector2d> source = problem.source();
  const std::span<const Eigen::Vector2d> reference = problem.reference();
  const double gate2 =
      options_.max_correspondence_distance_meters * options_.max_correspondence_distance_meters;
  struct Pair {
    double squared_distance;
    int source;
    int reference;
  };
  std::vector<Pair> pairs;
  pairs.reserve(source.size());
  SearchOutcome outcome;
  outcome.pose = start;
  outcome.termination = TerminationReason::kMaxIterations;
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    outcome.iterations = iteration + 1;
    pairs.clear();
    for (size_t i = 0; i < source.size(); ++i) {
      const KdTree2::Neighbour nn = tree.Nearest(outcome.pose.TransformPoint(source[i]), gate2);
      if (nn.index >= 0) pairs.push_back({nn.squared_distance, static_cast<int>(i), nn.index});
    }
    const size_t keep =
        static_cast<size_t>(std::ceil(options_.trim_fraction * static_cast<double>(pairs.size())));
    if (keep < static_cast<size_t>(options_.min_correspondences)) {
      outcome.termination = TerminationReason::kNoCorrespondences;
      outcome.message = std::to_string(pairs.size()) + " pairs within the gate";
      return outcome;
    }
    std::nth_element(
        pairs.begin(), pairs.begin() + (keep - 1), pairs.end(),
        [](const Pair& a, const Pair& b) { return a.squared_distance < b.squared_distance; });
    // Arun et al.: centroids, then the rotation from the 2×2 cross-covariance.
    Eigen::Vector2d source_mean = Eigen::Vector2d::Zero(), reference_mean = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < keep; ++k) {
      source_mean += source[pairs[k].source];
      reference_mean += reference[pairs[k].reference];
    }
    source_mean /= static_cast<double>(keep);
    reference_mean /= static_cast<double>(keep);
    double sxx = 0.0, sxy = 0.0, syx = 0.0, syy = 0.0;
    for (size_t k = 0; k < keep; ++k) {
      const Eigen::Vector2d p = source[pairs[k].source] - source_mean;
      const Eigen::Vector2d q = reference[pairs[k].reference] - reference_mean;
      sxx += p.x() * q.x();
      sxy += p.x() * q.y();
      syx += p.y() * q.x();
      syy += p.y() * q.y();
    }
    const double theta = std::atan2(sxy - syx, sxx + syy);
    const core::Pose2 rotation(0.0, 0.0, theta);
    const Eigen::Vector2d t = reference_mean - rotation.RotationMatrix() * source_mean;
    const core::Pose2 next(t.x(), t.y(), theta);
    const bool small_step =
        next.TranslationDistance(outcome.pose) < options_.translation_tolerance_meters &&
        next.RotationDistance(outcome.pose) < options_.rotation_tolerance_radians;
    outcome.pose = next;
    if (small_step) {
      outcome.converged = true;
      outcome.termination = TerminationReason::kConverged;
      break;
    }
  }
  return outcome;
}

std::unique_ptr<ScanMatcher> MakeIcpPointMatcher(core::OptionMap* options,
                                                 const std::string& prefix) {
  return std::make_unique<IcpPointScanMatcher>(
      ReadOptions(options, IcpPointOptions::Default(), prefix));
}

}  // namespace omnilrf::solvers
