#include "experiments/tables/localization_paths.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "experiments/figures/plot.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables::localization_paths {
namespace {

// One of each family the issue asks for; nlopt with a local derivative-free method (BOBYQA),
// since the global NLopt algorithms spend their budget on the whole window at every scan.
const std::vector<std::string>& Methods() {
  static const std::vector<std::string> methods = {"icp-point", "icp-line",        "pso",
                                                   "ceres",     "nlopt:LN_BOBYQA", "pso+icp-line"};
  return methods;
}

// The localiser for the simulated rig: scans 0.15 s apart, so between two scans the odometry
// errs by millimetres, and a correction beyond 0.1 m + 0.3 per metre driven is a match sliding
// along the corridor (the distance-field solvers did, by up to 1.5 m at once); points farther
// than 0.3 m from the map at the prediction are new structure, not misalignment (on the circle
// the best solver's error is 0.026 m with 0.3 m, 0.037 m with the default 1 m, which suits
// intel's sparse scans). The corridor constrains the drive along it only through the sparse
// samples of its walls at grazing incidence, which pin every match to the reference's pose
// (every solver kept 0-1 cm of each 4.5 cm step and lost 0.2-1.1 m per square): readings more
// than 0.2 m from both scan neighbours are dropped, and the match is fused with the odometry
// increment direction by direction (1 mm + 1 % of the step in translation), so the drive along
// the corridor comes from the encoders and the heading and cross-corridor position from the
// scan. Keyframes every 10° instead of 5° (fewer, so the point turns match against an older,
// less drifted keyframe). Measured (3 seeds, icp-line): square 0.205 -> 0.026 m, circle
// 0.026 -> 0.004 m.
solvers::IncrementalLocalizerOptions DenseScanOptions() {
  solvers::IncrementalLocalizerOptions options;
  options.max_correction_meters = 0.1;
  options.max_correction_per_meter = 0.3;
  options.overlap_trim_meters = 0.3;
  options.max_point_spacing_meters = 0.2;
  options.odometry_sigma_per_meter = 0.01;
  options.odometry_sigma_meters = 0.001;
  options.keyframe_angle_degrees = 10.0;
  return options;
}

}  // namespace

io::ResultTable PathTable(const std::string& id, world::ScenarioPathKind path,
                          const RunContext& context, io::Table thesis) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  const int seeds = context.quick ? 1 : 3;
  world::ScenarioOptions scenario;
  scenario.path = path;
  const solvers::IncrementalLocalizerOptions localizer = DenseScanOptions();
  // Thesis Fig. 5.28 is the circle path's error per scan, Fig. 5.30 the square's.
  const std::string error_figure_id =
      path == world::ScenarioPathKind::kSquare ? "fig-5.30" : "fig-5.28";

  io::ResultTable result;
  result.table.columns = {"method",        "mean error (m)",         "SD (m)",
                          "max error (m)", "odometry fallbacks (%)", "time per scan (ms)"};
  result.timing_columns = {"time per scan (ms)"};
  io::Table trials;
  trials.columns = {"method", "seed", "mean error (m)", "SD (m)", "scans"};
  std::vector<std::string> rows = {"Encoder"};
  rows.insert(rows.end(), Methods().begin(), Methods().end());
  std::vector<double> sum_mean(rows.size()), sum_sd(rows.size()), max_error(rows.size()),
      fallbacks(rows.size()), seconds(rows.size()), scans(rows.size());
  figures::PlotSpec plot{
      .title = id + ": trajectories (seed 0)", .x_label = "x (m)", .y_label = "y (m)"};
  figures::PlotSpec error_plot{.title = id + ": position error per scan (Eq. 5.5, seed 0)",
                               .x_label = "scan",
                               .y_label = "position error (m)",
                               .y_min = 0.0};
  std::vector<cv::Mat> maps;
  for (int s = 0; s < seeds; ++s) {
    const std::uint64_t seed = core::DeriveSeed(context.seed, id, static_cast<std::uint64_t>(s));
    result.seeds.push_back(seed);
    const world::ScenarioRun run = world::RunScenario(scene, scenario, seed);
    std::vector<core::Pose2> truth, odometry;
    for (const auto& f : run.frames) {
      truth.push_back(f.truth);
      odometry.push_back(f.odometry);
    }
    for (size_t m = 0; m < rows.size(); ++m) {
      std::vector<core::Pose2> estimate = odometry;
      if (m > 0) {
        const pipelines::LocalizationRun localized =
            pipelines::LocalizeScenario(run, rows[m], "", localizer);
        estimate.clear();
        for (const auto& p : localized.trajectory) estimate.push_back(p.pose);
        fallbacks[m] += localized.stats.fallbacks;
        seconds[m] += localized.wall_time_seconds;
      }
      scans[m] += static_cast<double>(run.frames.size());
      const world::ErrorSummary e = world::SummarizeErrors(world::PositionErrors(estimate, truth));
      sum_mean[m] += e.mean_meters;
      sum_sd[m] += e.sd_meters;
      max_error[m] = std::max(max_error[m], e.max_meters);
      trials.AddRow(
          {rows[m], std::int64_t{s}, e.mean_meters, e.sd_meters, std::int64_t(run.frames.size())});
      if (s == 0) {
        figures::PlotSeries errors{.label = rows[m]};
        const std::vector<double> per_scan = world::PositionErrors(estimate, truth);
        for (size_t k = 0; k < per_scan.size(); ++k) {
          errors.x.push_back(static_cast<double>(k));
          errors.y.push_back(per_scan[k]);
        }
        error_plot.series.push_back(std::move(errors));
        std::vector<sensors::LaserScan> scans_of_run;
        for (const auto& f : run.frames) scans_of_run.push_back(f.scan);
        cv::Mat map = pipelines::ToMat(
            pipelines::GridOfScans(scans_of_run, estimate, {.resolution_meters = 0.05}).ToImage());
        cv::cvtColor(map, map, cv::COLOR_GRAY2BGR);
        cv::putText(map, rows[m], cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                    cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
        maps.push_back(map);
        figures::PlotSeries series{.label = rows[m]};
        for (const auto& p : estimate) {
          series.x.push_back(p.x());
          series.y.push_back(p.y());
        }
        plot.series.push_back(std::move(series));
        if (m + 1 == rows.size()) {
          figures::PlotSeries t{.label = "truth"};
          for (const auto& p : truth) {
            t.x.push_back(p.x());
            t.y.push_back(p.y());
          }
          plot.series.push_back(std::move(t));
        }
      }
      context.progress((static_cast<double>(s * rows.size() + m) + 1.0) /
                       static_cast<double>(seeds * rows.size()));
    }
  }
  for (size_t m = 0; m < rows.size(); ++m) {
    std::vector<io::Cell> row = {rows[m], sum_mean[m] / seeds, sum_sd[m] / seeds, max_error[m]};
    if (m == 0) {
      row.emplace_back(std::monostate{});
      row.emplace_back(std::monostate{});
    } else {
      row.emplace_back(100.0 * fallbacks[m] / scans[m]);
      row.emplace_back(1000.0 * seconds[m] / scans[m]);
    }
    result.table.AddRow(std::move(row));
  }
  result.trials = std::move(trials);
  result.thesis = std::move(thesis);
  const std::string figure = id + "-trajectories.png";
  figures::WritePlotPng((std::filesystem::path(context.out_dir) / figure).string(), plot);
  const std::string error_figure = id + "-" + error_figure_id + ".png";
  figures::WritePlotPng((std::filesystem::path(context.out_dir) / error_figure).string(),
                        error_plot);
  // The maps side by side (same size: the grids are sized to each run's own scans, so pad).
  int height = 0, width = 0;
  for (const cv::Mat& m : maps) {
    height = std::max(height, m.rows);
    width = std::max(width, m.cols);
  }
  std::vector<cv::Mat> padded;
  for (const cv::Mat& m : maps) {
    cv::Mat p(height, width, CV_8UC3, cv::Scalar(128, 128, 128));
    m.copyTo(p(cv::Rect(0, 0, m.cols, m.rows)));
    padded.push_back(p);
  }
  cv::Mat montage;
  cv::hconcat(padded, montage);
  const std::string map_figure = id + "-fig-5.21-5.22-maps.png";
  figures::WritePng((std::filesystem::path(context.out_dir) / map_figure).string(), montage);
  result.figures = {figure, error_figure, map_figure};
  result.figure_captions = {
      "Odometry, every solver and the truth on the " + std::string(world::ToString(path)) +
          " path (seed 0)",
      "Like Fig. " + error_figure_id.substr(4) + ": the position error of each scan (Eq. 5.5), " +
          "every method, seed 0",
      "Like Figs. 5.21-5.22: the occupancy grid (5 cm) of the scans placed at each method's "
      "poses, seed 0: Encoder first, then the solvers in the table's order"};
  result.config = {
      {"scene", "corridor-4f"},
      {"path", world::ToString(path)},
      {"seeds", seeds},
      {"scan_period_seconds", scenario.scan_period_seconds},
      {"sensor", scenario.lrf.name},
      {"sensor_height_meters", scenario.sensor_height_meters},
      {"localizer_mode", solvers::ToString(localizer.mode)},
      {"keyframe_distance_meters", localizer.keyframe_distance_meters},
      {"local_map_keyframes", localizer.local_map_keyframes},
      {"kept_keyframes", localizer.kept_keyframes},
      {"overlap_trim_meters", localizer.overlap_trim_meters},
      {"max_correction_meters", localizer.max_correction_meters},
      {"max_correction_per_meter", localizer.max_correction_per_meter},
      {"project_degenerate", localizer.project_degenerate},
      {"max_point_spacing_meters", localizer.max_point_spacing_meters},
      {"keyframe_angle_degrees", localizer.keyframe_angle_degrees},
      {"odometry_sigma_meters", localizer.odometry_sigma_meters},
      {"odometry_sigma_per_meter", localizer.odometry_sigma_per_meter},
      {"odometry_sigma_degrees", localizer.odometry_sigma_degrees},
      {"odometry_sigma_per_degree", localizer.odometry_sigma_per_degree},
      {"odometry",
       {{"left_wheel_radius_scale", scenario.odometry.left_wheel_radius_scale},
        {"right_wheel_radius_scale", scenario.odometry.right_wheel_radius_scale},
        {"wheel_base_scale", scenario.odometry.wheel_base_scale},
        {"turn_skid_fraction", scenario.odometry.turn_skid_fraction},
        {"wheel_slip_sigma_per_sqrt_meter", scenario.odometry.wheel_slip_sigma_per_sqrt_meter},
        {"heading_slip_sigma_per_sqrt_radian",
         scenario.odometry.heading_slip_sigma_per_sqrt_radian}}}};
  result.notes = {
      "Simulated: a Pioneer 3-DX (wheel base 0.33 m) drives the path in the corridor-4f scene "
      "with an LMS-100 at 0.90 m scanning every 0.15 s; its wheel odometry has the systematic and "
      "random errors of OdometryErrorOptions::Pioneer3DxMingDa4F (models/world/robot.h), set so "
      "the Encoder row lands near the thesis'. Each solver runs the same incremental localiser "
      "(scan-to-map over the nearest keyframes, odometry increment as initial guess, the match "
      "fused with the odometry increment direction by direction so the drive along the corridor, "
      "which the walls do not constrain, comes from the encoders; fallback to odometry on jumps; "
      "the dense-scan settings of the config) from the true start pose.",
      "Error: Eq. 5.5 per scan against the simulator's truth, mean over the path's scans, "
      "averaged over the seeds; SD is the population SD over the scans (Eq. 5.6 as printed "
      "lacks the square inside the sum and would always be 0; we use the standard form), "
      "averaged over seeds. The thesis' SDs (0.0003-0.0718 m) are far below the spread of an "
      "error that starts at 0, so they are probably SDs over repeated runs, not over scans.",
      "Rows are methods; the thesis table (Encoder / ICP / PSO columns, Mean / SD rows) is "
      "beside."};
  return result;
}

io::Table ThesisTable(double encoder_mean, double encoder_sd, double icp_mean, double icp_sd,
                      double pso_mean, double pso_sd) {
  io::Table t;
  t.columns = {"Item", "Encoder", "ICP algorithm", "PSO algorithm"};
  t.AddRow({std::string("Mean (m)"), encoder_mean, icp_mean, pso_mean});
  t.AddRow({std::string("SD (m)"), encoder_sd, icp_sd, pso_sd});
  return t;
}

}  // namespace omnilrf::experiments::tables::localization_paths
