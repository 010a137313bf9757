// fig-5.16: how constant the HPVCL radius is on a render (thesis Fig. 5.15–5.16, Eq. 5.3–5.4;
// calibration/horizon_radius.h).
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "calibration/horizon_radius.h"
#include "calibration/thesis_centre_search.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/omni_fixtures.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

// Fig. 5.16: how constant the HPVCL radius is. Every element is dark up to the viewpoint's height,
// so the edge it makes lies on the HPVCL circle in every direction; its radius is measured every
// 0.5° around the calibrated centre and compared with their median (the thesis' Pixel_Radius).
io::ResultTable RunFig516(const RunContext& context) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  const camera::HyperbolicCamera truth;
  const camera::OmniRig rig{.pose = scene.sensor_pose()};
  const std::uint64_t seed = core::DeriveSeed(context.seed, "fig-5.16");
  const Eigen::Vector2d centre =
      calibration::SearchProjectionCentre(RenderCentreScene(truth, seed)).fit.circle.centre_px;
  const calibration::HorizonRadius horizon = calibration::MeasureHorizonRadius(
      camera::RenderOmniImage(pipelines::WithDarkBand(scene, rig.viewpoint_height_meters), {},
                              truth, rig, {.seed = seed}),
      centre, 720, {.expected_radius_px = truth.HorizonRadiusPx(), .window_px = 40.0});
  const std::vector<double>& radii = horizon.radii_px;
  const double pixel_radius = horizon.radius_px;
  figures::PlotSeries differences{.label = "azimuths", .style = figures::PlotSeries::Style::kBars};
  figures::PlotSeries errors{.label = "azimuths", .style = figures::PlotSeries::Style::kBars};
  constexpr double kBin = 0.1;  // px
  std::map<int, int> difference_counts, error_counts;
  for (double r : radii) {
    const double d = r - pixel_radius;
    ++difference_counts[static_cast<int>(std::floor(d / kBin))];
    ++error_counts[static_cast<int>(std::floor(100.0 * std::abs(d) / pixel_radius / 0.01))];
  }
  io::ResultTable r;
  r.table.columns = {"difference of pixel from (px)", "difference of pixel to (px)",
                     "azimuths (count)"};
  for (const auto& [bin, count] : difference_counts) {
    r.table.AddRow({bin * kBin, (bin + 1) * kBin, static_cast<double>(count)});
    differences.x.push_back((bin + 0.5) * kBin);
    differences.y.push_back(count);
  }
  for (const auto& [bin, count] : error_counts) {
    errors.x.push_back((bin + 0.5) * 0.01);
    errors.y.push_back(count);
  }
  r.notes = {
      "Rendered corridor-4f with every element dark up to 1.80 m (the viewpoint's height), so the "
      "dark-to-bright edge is the HPVCL in every direction (the thesis' gray-board line, "
      "Fig. 5.15). Its radius is measured every 0.5 deg (" +
          std::to_string(radii.size()) +
          " of 720 azimuths found) about the centre from the "
          "gray-board search; Difference of Pixel = Current_Radius - Pixel_Radius (Eq. 5.3) with "
          "Pixel_Radius their median, " +
          FormatFixed(pixel_radius, 3) + " px (the mirror's true HPVCL radius: " +
          FormatFixed(truth.HorizonRadiusPx(), 3) + " px; thesis: 308).",
      "Mean |difference| " + FormatFixed(horizon.mean_abs_difference_px, 3) + " px, max " +
          FormatFixed(horizon.max_abs_difference_px, 3) + " px; Error Pixel (Eq. 5.4) mean " +
          FormatFixed(horizon.error_percent, 4) +
          " %. The thesis' histograms (Fig. 5.16) are not tabulated, so there is no thesis "
          "column.",
      "Figures: fig-5.16-difference.png (Fig. 5.16a) and fig-5.16-error.png (Fig. 5.16b)."};
  r.config = {{"scene", "corridor-4f"}, {"azimuth_step_degrees", 0.5}, {"bin_px", kBin}};
  r.seeds = {seed};
  figures::WritePlotPng((fs::path(context.out_dir) / "fig-5.16-difference.png").string(),
                        figures::PlotSpec{.title = "Fig. 5.16a: Current_Radius - Pixel_Radius",
                                          .x_label = "difference of pixel (px)",
                                          .y_label = "azimuths (count)",
                                          .series = {differences}});
  figures::WritePlotPng((fs::path(context.out_dir) / "fig-5.16-error.png").string(),
                        figures::PlotSpec{.title = "Fig. 5.16b: error pixel",
                                          .x_label = "error pixel (%)",
                                          .y_label = "azimuths (count)",
                                          .series = {errors}});
  r.figures = {"fig-5.16-difference.png", "fig-5.16-error.png"};
  r.figure_captions = {"Fig. 5.16a — HPVCL radius minus Pixel_Radius over 720 azimuths",
                       "Fig. 5.16b — the same as a percentage of Pixel_Radius"};
  return r;
}

}  // namespace

Experiment Fig516() {
  return {"fig-5.16", "HPVCL radius constancy on a render (Eq. 5.3-5.4 histograms)", RunFig516};
}

}  // namespace omnilrf::experiments::tables
