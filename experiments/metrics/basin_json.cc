#include "experiments/metrics/basin_json.h"

#include <cmath>
#include <limits>

#include "models/core/error.h"

namespace omnilrf::experiments::metrics {

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json BasinResultToJson(const BasinSolverResult& result, const std::string& spec) {
  nlohmann::json cells = nlohmann::json::array();
  for (const BasinCell& c : result.cells) {
    cells.push_back({{"t_m", c.t_m},
                     {"r_deg", c.r_deg},
                     {"trials", c.trials},
                     {"success_rate", c.success_rate},
                     {"mean_error_m", NumberOrNull(c.mean_error_m)},
                     {"mean_error_deg", NumberOrNull(c.mean_error_deg)}});
  }
  return {{"name", result.name},
          {"spec", spec},
          {"pairs", result.pairs},
          {"grid_average", result.grid_average},
          {"median_ms_per_pair", result.median_ms_per_pair},
          {"mean_ms_per_pair", result.mean_ms_per_pair},
          {"mean_evaluations", result.mean_evaluations},
          {"errors", result.errors},
          {"cells", cells}};
}

namespace {

double NumberOrNan(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

}  // namespace

BasinSolverResult BasinResultFromJson(const nlohmann::json& json, const std::string& source) {
  try {
    BasinSolverResult r;
    r.name = json.at("name").get<std::string>();
    r.pairs = json.at("pairs").get<int>();
    r.grid_average = json.at("grid_average").get<double>();
    r.median_ms_per_pair = json.at("median_ms_per_pair").get<double>();
    r.mean_ms_per_pair = json.at("mean_ms_per_pair").get<double>();
    // Absent in files written before evaluations were reported.
    r.mean_evaluations = json.value("mean_evaluations", 0.0);
    r.errors = json.at("errors").get<int>();
    for (const nlohmann::json& c : json.at("cells")) {
      BasinCell cell;
      cell.t_m = c.at("t_m").get<double>();
      cell.r_deg = c.at("r_deg").get<double>();
      cell.trials = c.at("trials").get<int>();
      cell.success_rate = c.at("success_rate").get<double>();
      cell.successes = static_cast<int>(std::lround(cell.success_rate * cell.trials));
      cell.mean_error_m = NumberOrNan(c.at("mean_error_m"));
      cell.mean_error_deg = NumberOrNan(c.at("mean_error_deg"));
      r.cells.push_back(cell);
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw core::DataError(source, 0, std::string("not a basin result: ") + e.what());
  }
}

}  // namespace omnilrf::experiments::metrics
