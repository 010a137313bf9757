#include "experiments/metrics/errors_json.h"

#include "models/core/angles.h"

namespace omnilrf::experiments::metrics {
namespace {

nlohmann::json StatisticsJson(const ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},   {"min", s.min},   {"max", s.max}};
}

nlohmann::json MeanStd(double mean, double std) { return {{"mean", mean}, {"std", std}}; }

}  // namespace

nlohmann::json TrajectoryErrorsToJson(const TrajectoryErrors& errors) {
  return {{"translation_m", StatisticsJson(errors.translation_meters)},
          {"rotation_deg", StatisticsJson(errors.rotation_degrees)},
          {"pairs", errors.translation_meters.count},
          {"align", std::string(ToString(errors.alignment))},
          {"alignment",
           {{"x_m", errors.alignment_pose.x()},
            {"y_m", errors.alignment_pose.y()},
            {"theta_deg", core::RadiansToDegrees(errors.alignment_pose.theta())}}}};
}

nlohmann::json RelationErrorsToJson(const RelationErrors& errors) {
  return {{"translation_m", MeanStd(errors.translation_mean_meters, errors.translation_std_meters)},
          {"rotation_deg", MeanStd(errors.rotation_mean_degrees, errors.rotation_std_degrees)},
          {"squared_translation_m2", MeanStd(errors.squared_translation_mean_meters2,
                                             errors.squared_translation_std_meters2)},
          {"squared_rotation_deg2",
           MeanStd(errors.squared_rotation_mean_degrees2, errors.squared_rotation_std_degrees2)},
          {"relations_used", errors.count}};
}

}  // namespace omnilrf::experiments::metrics
