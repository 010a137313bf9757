// Shared by the localisation tests: the mean position error (Eq. 5.5) of a localised run.
#pragma once

#include <vector>

#include "experiments/pipelines/localize_log.h"
#include "models/world/scenario.h"

namespace omnilrf {

inline double MeanError(const pipelines::LocalizationRun& localized,
                        const world::ScenarioRun& run) {
  std::vector<core::Pose2> estimate, truth;
  for (size_t k = 0; k < run.frames.size(); ++k) {
    estimate.push_back(localized.trajectory[k].pose);
    truth.push_back(run.frames[k].truth);
  }
  return world::SummarizeErrors(world::PositionErrors(estimate, truth)).mean_meters;
}

}  // namespace omnilrf
