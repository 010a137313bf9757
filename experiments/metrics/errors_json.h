// The JSON of the trajectory metrics, shared by `omnilrf evaluate ape|rpe|relations --json` and
// the Python module, so both give the same keys and numbers.
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/metrics/relations.h"
#include "experiments/metrics/trajectory_errors.h"

namespace omnilrf::experiments::metrics {

// {"translation_m": {rmse, mean, median, std, min, max}, "rotation_deg": {...}, "pairs",
//  "align", "alignment": {x_m, y_m, theta_deg}} — evo's statistics.
nlohmann::json TrajectoryErrorsToJson(const TrajectoryErrors& errors);

// {"translation_m": {mean, std}, "rotation_deg": {mean, std}, "squared_translation_m2": {mean,
//  std}, "squared_rotation_deg2": {mean, std}, "relations_used"}.
nlohmann::json RelationErrorsToJson(const RelationErrors& errors);

}  // namespace omnilrf::experiments::metrics
