// table-5.10: the lower line of the bounding box from the calibrated mirror model at the
// thesis' heights, on renders (thesis §4.3.2, Table 5.10 = Table A.2, Fig. 5.34).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/horizon_radius.h"
#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/omni_fixtures.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

// Thesis Table 5.10 (= Table A.2): height (cm), mean and standard deviation of the error (%).
constexpr double kTable510[17][3] = {{30.8, 1.85, 0.89},  {37.4, 2.35, 0.99},  {47.3, 2.80, 1.23},
                                     {58.0, 2.72, 1.46},  {67.8, 3.21, 1.33},  {76.6, 3.27, 1.28},
                                     {87.2, 3.36, 1.41},  {97.4, 3.73, 1.51},  {106.3, 3.93, 1.53},
                                     {115.6, 3.96, 1.43}, {125.8, 3.42, 1.73}, {136.4, 4.20, 1.75},
                                     {144.2, 4.90, 1.91}, {162.2, 5.05, 1.62}, {168.8, 5.30, 1.53},
                                     {174.2, 4.82, 1.72}, {187.9, 3.98, 1.38}};

io::ResultTable RunTable510(const RunContext& context) {
  const pipelines::RigCalibrationOnRenders c = CalibrateRenderedRig(context, "table-5.10");
  const sensors::LaserScan& scan = c.scan;
  const camera::HyperbolicCamera& truth = c.truth.camera;
  const calibration::MirrorFit& mirror = c.mirror_fit;
  const calibration::LowerLineModel model = c.Model();
  const auto render_gray = [&](double height) { return c.RenderBand(height); };
  io::ResultTable r;
  r.table.columns = {"height (cm)",   "mean error (%)", "std error (%)",
                     "max error (%)", "beams measured", "mean error (px)"};
  io::Table trials;
  trials.columns = {"height (cm)",          "beam",     "LRF range (m)", "predicted radius (px)",
                    "measured radius (px)", "error (%)"};
  figures::PlotSeries ours{.label = "ours (mean)",
                           .style = figures::PlotSeries::Style::kLineMarkers};
  figures::PlotSeries theirs{.label = "thesis Table 5.10 (mean)",
                             .style = figures::PlotSeries::Style::kLineMarkers};
  double worst_mean = 0.0;
  const int step = context.quick ? 6 : 1;
  for (int k = 0; k < 17; k += step) {
    const double height = kTable510[k][0] / 100.0;
    const cv::Mat gray = render_gray(height);
    std::vector<double> errors;
    double pixel_sum = 0.0, worst = 0.0;
    for (size_t i = 0; i < scan.size(); ++i) {
      if (!scan.IsValid(i)) continue;
      const double predicted = model.RadiusPx(scan.ranges[i], height);
      if (!std::isfinite(predicted) || predicted > truth.rim_radius_px - 5.0 ||
          predicted < truth.inner_radius_px + 5.0) {
        continue;
      }
      const double azimuth = c.Azimuth(i);
      const double measured = calibration::MeasureBandEdgePx(
          gray, model.centre_px, azimuth, {.expected_radius_px = predicted, .window_px = 25.0});
      if (!std::isfinite(measured)) continue;
      const double error = 100.0 * std::abs(predicted - measured) / measured;
      errors.push_back(error);
      pixel_sum += std::abs(predicted - measured);
      worst = std::max(worst, error);
      if (i % 10 == 0) {
        trials.AddRow(
            {kTable510[k][0], static_cast<double>(i), scan.ranges[i], predicted, measured, error});
      }
    }
    const double n = std::max<double>(1.0, static_cast<double>(errors.size()));
    double mean = 0.0, var = 0.0;
    for (double e : errors) mean += e / n;
    for (double e : errors) var += (e - mean) * (e - mean) / n;
    worst_mean = std::max(worst_mean, mean);
    // Cells one by one: GCC 12 sees a maybe-uninitialized string in a braced list of doubles.
    std::vector<io::Cell> row;
    for (double cell : {kTable510[k][0], mean, std::sqrt(var), worst,
                        static_cast<double>(errors.size()), pixel_sum / n}) {
      row.emplace_back(cell);
    }
    r.table.AddRow(std::move(row));
    ours.x.push_back(kTable510[k][0]);
    ours.y.push_back(mean);
    context.progress(static_cast<double>(k + 1) / 17.0);
  }
  r.thesis = io::Table{};
  r.thesis->columns = {"height (cm)", "mean error (%)", "standard difference (%)"};
  for (const auto& row : kTable510) {
    r.thesis->AddRow({row[0], row[1], row[2]});
    theirs.x.push_back(row[0]);
    theirs.y.push_back(row[1]);
  }
  r.thesis_source = "thesis Table 5.10 / Table A.2";
  r.trials = trials;
  r.notes = {
      "Rendered corridor-4f (no walkers), one LMS-100 scan at 0.9 m (simulated, ~1 % range "
      "noise). For each height every element is dark from the floor up to it, so the image "
      "shows a colour edge at that height on every wall (the thesis' gray board at a known "
      "height). Per valid beam, the lower-line model (calibration/lower_line.h) predicts the "
      "edge's image radius from the LRF range; the measurement is the dark-to-bright edge along "
      "the beam's image azimuth (sub-pixel, nearest to the prediction within 25 px). Error = "
      "|predicted - measured| / measured (Eq. 5.3-5.4), mean and std over the beams (Eq. 5.1, "
      "5.6).",
      "Every input of the model comes from the calibration chain on renders, not from the truth: "
      "centre (" +
          FormatFixed(model.centre_px.x(), 3) + ", " + FormatFixed(model.centre_px.y(), 3) +
          ") px from the gray-board search, a = " + FormatFixed(mirror.a_mm, 4) +
          " mm, b = " + FormatFixed(mirror.b_mm, 4) + " mm from the profile fit, HPVCL radius " +
          FormatFixed(model.horizon_radius_px, 2) + " px (truth " +
          FormatFixed(truth.HorizonRadiusPx(), 2) +
          ") as the median edge radius at the viewpoint's height, rotation offset " +
          FormatFixed(model.rotation_offset_degrees, 3) + " deg (truth " +
          FormatFixed(c.truth.rotation_offset_degrees, 2) + ") from " +
          std::to_string(c.rig.rotation->pairs) + " LRF-corner / vertical-line pairs over " +
          std::to_string(c.rotation_features.size()) +
          " rig poses (pipelines::CalibrateRigOnRenders).",
      "Worst mean error " + FormatFixed(worst_mean, 3) +
          " % over the heights (done-when: <= 1 %; thesis 1.85-5.30 %). What remains is the LRF's "
          "range noise (it matters most for low edges seen steeply) and the pixel grid.",
      "The model is the thesis' Eq. 4.7-4.13 once corrected (tests/calibration: the corrected "
      "equations, with Eq. 4.9's printed '-sqrt' root, agree with it to 1e-6 px). Taken as "
      "printed, Eq. 4.8's d_c = sqrt(a^2 / ((c/b)^2 - 1)) = b instead of a^2/b would scale every "
      "radius by a^2/b^2, i.e. by " +
          FormatFixed(100.0 * (8.1 * 8.1 / (7.9 * 7.9) - 1.0), 1) +
          " % for the thesis' mirror - the size of the thesis' errors; whether that is their cause "
          "cannot be checked without its data.",
      "Fig. 5.34 (table-5.10-fig-5.34.png): mean error against height, ours and the thesis'."};
  r.config = {{"scene", "corridor-4f"},
              {"lrf", "lms100"},
              {"lrf_height_meters", 0.9},
              {"viewpoint_height_meters", 1.8},
              {"heights", context.quick ? "every 6th" : "all 17"}};
  r.seeds = {context.seed};
  const std::string figure = "table-5.10-fig-5.34.png";
  figures::WritePlotPng(
      (fs::path(context.out_dir) / figure).string(),
      figures::PlotSpec{.title = "Fig. 5.34: lower line of the bounding box, mean error",
                        .x_label = "height (cm)",
                        .y_label = "mean error (%)",
                        .series = {ours, theirs},
                        .y_min = 0.0});
  r.figures = {figure};
  r.figure_captions = {"Fig. 5.34 — mean lower-line error against height, ours and the thesis'"};
  return r;
}

}  // namespace

Experiment Table510() {
  return {"table-5.10",
          "Lower line of the bounding box from the mirror model at the thesis' heights",
          RunTable510};
}

}  // namespace omnilrf::experiments::tables
