// table-5.5: the thesis' quartic distance → pixel (§5.2.2 III, Fig. 5.19) refitted to its own
// 20 pairs of Table 5.5 (= Table A.1).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/polynomial_fit.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

// Thesis Table 5.5 (= Table A.1): LRF distance (m) and image radius from the projection centre
// (px), in the thesis' printed order (left half, then right half).
constexpr double kTable55Distance[20] = {2.48, 3.12, 3.93, 4.09,  4.70,  5.23, 5.66,
                                         5.63, 6.40, 6.89, 7.21,  7.70,  8.11, 8.50,
                                         8.91, 9.43, 9.71, 10.23, 10.32, 10.46};
constexpr double kTable55Pixel[20] = {208, 223, 226, 236, 241, 244, 250, 255, 259, 263,
                                      263, 261, 268, 268, 272, 271, 272, 271, 270, 272};
// The thesis' printed quartic (§5.2.2 III, Fig. 5.19), ascending powers.
constexpr double kThesisQuartic[5] = {160.0462, 22.4902, -1.0363, -0.0245, 0.0015};

io::ResultTable RunTable55(const RunContext& context) {
  const std::vector<double> x(std::begin(kTable55Distance), std::end(kTable55Distance));
  const std::vector<double> y(std::begin(kTable55Pixel), std::end(kTable55Pixel));
  const calibration::PolynomialFit fit = calibration::FitPolynomial(x, y, {.degree = 4});
  io::ResultTable r;
  r.table.columns = {"term", "fitted to the thesis' 20 pairs", "1 sigma", "thesis published",
                     "difference (fitted - published)"};
  const char* names[5] = {"x^0", "x^1", "x^2", "x^3", "x^4"};
  for (int k = 4; k >= 0; --k) {
    r.table.AddRow({std::string(names[k]), fit.coefficients[k], fit.coefficient_stddev[k],
                    kThesisQuartic[k], fit.coefficients[k] - kThesisQuartic[k]});
  }
  // Residuals of both curves over the pairs.
  double thesis_sq = 0.0, max_curve_gap = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = calibration::EvaluatePolynomial(kThesisQuartic, x[i]);
    thesis_sq += (y[i] - t) * (y[i] - t);
    max_curve_gap = std::max(max_curve_gap, std::abs(t - fit.Evaluate(x[i])));
  }
  const double thesis_rms = std::sqrt(thesis_sq / static_cast<double>(x.size()));
  r.table.AddRow({std::string("residual RMS (px)"), fit.residual_rms, io::Cell{}, thesis_rms,
                  fit.residual_rms - thesis_rms});
  r.thesis = io::Table{};
  r.thesis->columns = {"distance (m)", "pixel from projection centre (px)"};
  for (size_t i = 0; i < x.size(); ++i) r.thesis->AddRow({x[i], y[i]});
  r.thesis_source = "thesis Table 5.5 / Table A.1 and the quartic printed under Fig. 5.19";
  // Where the fitted curve stops rising (a real mirror's radius grows with distance).
  double turn = 0.0;
  for (double d = 2.48; d <= 10.46; d += 0.01) {
    if (fit.Evaluate(d + 0.01) < fit.Evaluate(d)) {
      turn = d;
      break;
    }
  }
  r.notes = {
      "Least-squares quartic (column-pivoted QR on the Vandermonde matrix, metres and pixels as "
      "printed) fitted to the 20 pairs of Table 5.5. The coefficients agree with the published "
      "y = 0.0015x^4 - 0.0245x^3 - 1.0363x^2 + 22.4902x + 160.0462 to the printed 4 decimals; "
      "the largest gap between the two curves over the pairs is " +
          FormatFixed(max_curve_gap, 4) + " px, so the thesis' curve is reproduced from its data.",
      "The fit is poorly conditioned: the 1-sigma of each coefficient (from sigma^2 (A^T A)^-1, "
      "sigma = residual scatter) exceeds the coefficient itself for x^2..x^4; the curve is "
      "determined, its individual coefficients are not. Residual RMS " +
          FormatFixed(fit.residual_rms, 2) + " px, max " + FormatFixed(fit.max_abs_residual, 2) +
          " px (the pixels are integers and the suitcase corner was picked by hand).",
      "Thesis discrepancies: the text calls the quartic a \"Quadratic function\"; the 8th pair "
      "(5.63 m, 255 px) lies at a shorter distance than the 7th (5.66 m, 250 px) but further "
      "out in the image, against the monotone mirror geometry (probably a typo, e.g. 5.93 m); "
      "the fitted curve stops rising at " +
          (turn > 0.0 ? FormatFixed(turn, 2) + " m" : std::string("no point")) +
          " inside the data range, so it cannot be inverted there; Fig. 5.18 places the LRF at "
          "60 cm for this experiment while the rig of §1 and Table 5.10 has it at 90 cm.",
      "Fig. 5.19 (table-5.5-fig-5.19.png) is written by this experiment: the 20 pairs, our fit and "
      "the published curve."};
  r.config = {{"degree", 4}, {"pairs", x.size()}};
  // Fig. 5.19.
  figures::PlotSeries points{.label = "Table 5.5 pairs",
                             .style = figures::PlotSeries::Style::kMarkers};
  points.x = x;
  points.y = y;
  figures::PlotSeries ours{.label = "quartic fitted here"};
  figures::PlotSeries theirs{.label = "thesis' printed quartic"};
  for (double d = 2.3; d <= 10.7; d += 0.05) {
    ours.x.push_back(d);
    ours.y.push_back(fit.Evaluate(d));
    theirs.x.push_back(d);
    theirs.y.push_back(calibration::EvaluatePolynomial(kThesisQuartic, d));
  }
  const std::string figure = "table-5.5-fig-5.19.png";
  figures::WritePlotPng(
      (fs::path(context.out_dir) / figure).string(),
      figures::PlotSpec{.title = "Fig. 5.19: distance to pixel, quartic least squares",
                        .x_label = "LRF distance (m)",
                        .y_label = "radius from the projection centre (px)",
                        .series = {points, ours, theirs}});
  r.figures = {figure};
  r.figure_captions = {
      "Fig. 5.19 — the thesis' 20 distance/pixel pairs, the quartic fitted to "
      "them here and the thesis' printed quartic (they coincide)"};
  return r;
}

}  // namespace

Experiment Table55() {
  return {"table-5.5",
          "Distance to pixel: quartic refitted to the thesis' 20 pairs (and Fig. 5.19)",
          RunTable55};
}

}  // namespace omnilrf::experiments::tables
