// The JSON form of one solver's convergence basin (experiments/metrics/basin.h), as written by
// `omnilrf match basin --json` and stored in each sweep task's result file. Non-finite numbers
// (the mean error of a cell without successes) are null. `median_ms_per_pair` and
// `mean_ms_per_pair` are the only timing fields.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "experiments/metrics/basin.h"

namespace omnilrf::experiments::metrics {

// `spec` is the solver as given (e.g. "pso[swarm_size=20]").
nlohmann::json BasinResultToJson(const BasinSolverResult& result, const std::string& spec);
// The inverse (first_error is not stored and stays empty). Throws core::DataError(source, 0, ...)
// when a field is missing or has the wrong type.
BasinSolverResult BasinResultFromJson(const nlohmann::json& json, const std::string& source);

// A finite number as itself, anything else as null (JSON has no NaN).
nlohmann::json NumberOrNull(double value);

}  // namespace omnilrf::experiments::metrics
