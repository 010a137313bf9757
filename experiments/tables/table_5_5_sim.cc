// table-5.5-sim: Table 5.5 / Fig. 5.19 on the rendered rig — LRF-range / image-radius pairs
// measured on a render and the quartic fitted to them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "calibration/horizon_radius.h"
#include "calibration/polynomial_fit.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/omni_fixtures.h"
#include "experiments/tables/registry_entries.h"
#include "models/core/error.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

// Table 5.5 / Fig. 5.19 on the rendered rig: LRF-range / image-radius pairs measured on a
// render, the quartic fitted to them, and how far that quartic is from the mirror's true curve.
io::ResultTable RunTable55Sim(const RunContext& context) {
  const pipelines::RigCalibrationOnRenders c = CalibrateRenderedRig(context, "table-5.5-sim");
  const double lrf_height = 0.9;
  // Every valid beam's pair from the chain's distance-pixel step: the range, and the band edge at
  // the LRF's height along its azimuth (searched ±25 px around the calibrated lower-line model's
  // radius, as in Table 5.10).
  const std::vector<double>& range = c.pair_ranges_meters;
  const std::vector<double>& radius = c.pair_radii_px;
  // Twenty pairs as the thesis took them: the beams nearest 20 evenly spaced distances over its
  // 2.48–10.46 m.
  std::vector<double> x20, y20;
  for (int k = 0; k < 20; ++k) {
    const double want = 2.48 + (10.46 - 2.48) * k / 19.0;
    size_t best = 0;
    for (size_t i = 1; i < range.size(); ++i) {
      if (std::abs(range[i] - want) < std::abs(range[best] - want)) best = i;
    }
    x20.push_back(range[best]);
    y20.push_back(radius[best]);
  }
  const calibration::PolynomialFit fit20 = calibration::FitPolynomial(x20, y20);
  const calibration::PolynomialFit fit_all = calibration::FitPolynomial(range, radius);
  // The true curve: the image radius of a point at the LRF's height, `d` from the mirror axis.
  const auto true_radius = [&](double d) {
    return c.truth.camera
        .RadiusAtElevationPx(std::atan2(lrf_height - c.truth.viewpoint_height_meters, d))
        .value_or(std::nan(""));
  };
  const auto worst_against_truth = [&](const calibration::PolynomialFit& f) {
    double worst = 0.0;
    for (double d = 2.5; d <= 10.46; d += 0.01) {
      worst = std::max(worst, std::abs(f.Evaluate(d) - true_radius(d)));
    }
    return worst;
  };
  io::ResultTable r;
  r.table.columns = {"fit",
                     "pairs",
                     "x^4 (px/m^4)",
                     "x^3 (px/m^3)",
                     "x^2 (px/m^2)",
                     "x^1 (px/m)",
                     "x^0 (px)",
                     "residual RMS (px)",
                     "max residual (px)",
                     "max |quartic - true curve| over 2.5-10.46 m (px)"};
  for (const auto& [name, f, n] :
       {std::tuple{"20 pairs over 2.48-10.46 m (as the thesis)", &fit20, x20.size()},
        std::tuple{"every beam 2-11 m", &fit_all, range.size()}}) {
    const auto& k = f->coefficients;
    r.table.AddRow({std::string(name), static_cast<double>(n), k[4], k[3], k[2], k[1], k[0],
                    f->residual_rms, f->max_abs_residual, worst_against_truth(*f)});
  }
  r.notes = {
      "Rendered corridor-4f (no walkers), one simulated LMS-100 scan at 0.9 m; every element dark "
      "from the floor to 0.9 m, so each beam's hit shows as a dark-to-bright edge at the LRF's "
      "height. Pairs: the beam's LRF range and that edge's image radius from the calibrated "
      "projection centre (sub-pixel, within 25 px of the lower-line model's radius; the centre, "
      "mirror and HPVCL radius from the calibration chain on renders, as in Table 5.10). The "
      "quartic (calibration/polynomial_fit.h, the one that refits the thesis' own pairs in "
      "table-5.5) is fitted to them; the last column compares it with the mirror's true curve.",
      "Done-when: quartic residual <= 1 px. What remains is the LRF's range noise (about 1 %: a "
      "few cm, a fraction of a pixel at these radii) and the pixel grid; the thesis' own pairs "
      "scatter 2.35 px RMS about its quartic (table-5.5; integer pixels picked by hand).",
      "The quartic is a fit, not the model: between the pairs it follows the true curve to the "
      "figure in the last column, and it should not be used outside the fitted range."};
  r.config = {{"scene", "corridor-4f"}, {"lrf_height_meters", lrf_height}, {"degree", 4}};
  r.seeds = {context.seed};
  figures::PlotSeries pairs{.label = "rendered pairs",
                            .style = figures::PlotSeries::Style::kMarkers};
  pairs.x = x20;
  pairs.y = y20;
  figures::PlotSeries quartic{.label = "quartic (20 pairs)",
                              .style = figures::PlotSeries::Style::kLine};
  figures::PlotSeries truth_curve{.label = "true mirror curve",
                                  .style = figures::PlotSeries::Style::kLine};
  for (double d = 2.4; d <= 10.6; d += 0.05) {
    quartic.x.push_back(d);
    quartic.y.push_back(fit20.Evaluate(d));
    truth_curve.x.push_back(d);
    truth_curve.y.push_back(true_radius(d));
  }
  const std::string figure = "table-5.5-sim-fig-5.19.png";
  figures::WritePlotPng((fs::path(context.out_dir) / figure).string(),
                        figures::PlotSpec{.title = "Fig. 5.19 on renders: distance to pixel",
                                          .x_label = "LRF distance (m)",
                                          .y_label = "image radius (px)",
                                          .series = {pairs, quartic, truth_curve}});
  r.figures = {figure};
  r.figure_captions = {
      "Fig. 5.19 on renders — 20 measured pairs, their quartic and the mirror's true curve"};
  return r;
}

}  // namespace

Experiment Table55Sim() {
  return {"table-5.5-sim",
          "Distance to pixel on renders: the quartic fitted to measured LRF-range / image-radius "
          "pairs (Table 5.5, Fig. 5.19)",
          RunTable55Sim};
}

}  // namespace omnilrf::experiments::tables
