// eq-5.7: the mirror's a, b, c from an SVD hyperbola fit to the edges of a rendered side
// photograph (thesis §4.3.2, §5.5.1, Eq. 5.7–5.8, Fig. 5.32).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/hyperbola_fit.h"
#include "calibration/mirror_fit.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

// Thesis Eq. 5.8 and its a, b, c (§5.5.1).
constexpr std::array<double, 6> kThesisConic = {-0.69, 0.02, 0.72, 2.00, -2.36, 0.07};

io::ResultTable RunEq57(const RunContext& context) {
  const camera::HyperbolicCamera mirror;
  const double px_per_mm = 25.0;
  const int photos = context.quick ? 2 : 5;
  io::ResultTable r;
  r.table.columns = {"parameter", "fitted mean (mm)", "fitted spread (mm)", "truth (mm)",
                     "error (%)"};
  io::Table trials;
  trials.columns = {"photo",  "seed",        "a (mm)",          "b (mm)",
                    "c (mm)", "edge points", "Sampson RMS (px)"};
  std::array<std::vector<double>, 3> values;
  calibration::MirrorFit first;
  cv::Mat first_photo;
  for (int k = 0; k < photos; ++k) {
    const std::uint64_t seed = core::DeriveSeed(context.seed, "eq-5.7", k);
    r.seeds.push_back(seed);
    core::Rng rng(seed);
    // The photograph: the mirror at a slightly different place each time, with sensor noise.
    const Eigen::Vector2d centre(480.0 + rng.Uniform(-20, 20), 470.0 + rng.Uniform(-10, 10));
    cv::Mat photo = camera::RenderMirrorProfile(mirror, 18.0, px_per_mm, {960, 520}, centre);
    for (int v = 0; v < photo.rows; ++v) {
      for (int u = 0; u < photo.cols; ++u) {
        photo.at<std::uint8_t>(v, u) =
            cv::saturate_cast<std::uint8_t>(photo.at<std::uint8_t>(v, u) + 2.0 * rng.Normal());
      }
    }
    const calibration::MirrorFit fit =
        calibration::FitMirrorProfile(photo, {.px_per_mm = px_per_mm});
    values[0].push_back(fit.a_mm);
    values[1].push_back(fit.b_mm);
    values[2].push_back(fit.c_mm);
    trials.AddRow({static_cast<double>(k), std::to_string(seed), fit.a_mm, fit.b_mm, fit.c_mm,
                   static_cast<double>(fit.edge_points_px.size()), fit.hyperbola.residual_rms});
    if (k == 0) {
      first = fit;
      first_photo = photo;
    }
  }
  const double truth[3] = {mirror.a_mm, mirror.b_mm, mirror.c_mm()};
  const char* names[3] = {"a (radial semi-axis)", "b (vertical semi-axis)", "c = sqrt(a^2 + b^2)"};
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    double mean = 0.0, lo = values[i][0], hi = values[i][0];
    for (double v : values[i]) {
      mean += v / photos;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double error = 100.0 * (mean - truth[i]) / truth[i];
    worst = std::max(worst, std::abs(error));
    r.table.AddRow({std::string(names[i]), mean, hi - lo, truth[i], error});
  }
  // What the thesis' own Eq. 5.8 conic says.
  const calibration::HyperbolaFit thesis = calibration::HyperbolaFromConic(kThesisConic);
  r.thesis = io::Table{};
  r.thesis->columns = {"parameter", "thesis printed (cm)", "from the thesis' Eq. 5.8 conic (cm)"};
  r.thesis->AddRow({std::string("a"), 0.81, thesis.conjugate_semi_axis});
  r.thesis->AddRow({std::string("b"), 0.79, thesis.transverse_semi_axis});
  r.thesis->AddRow({std::string("c"), 1.13, thesis.focal_distance});
  r.thesis_source = "thesis §5.5.1, Eq. 5.7-5.8";
  r.trials = trials;
  r.notes = {
      "Side photographs of the mirror rendered at 25 px/mm (the hyperboloid's silhouette from "
      "its apex to 18 mm above its centre, 4x4 supersampled, noise 2 gray levels, placed "
      "differently in each photo); Canny edges (40/100, L2 gradient) refined to sub-pixel along "
      "the gradient, the flat top cut dropped, SVD conic fit on Hartley-normalised points, "
      "refined on the Sampson distance (calibration/hyperbola_fit.h). Worst error " +
          FormatFixed(worst, 3) + " % (done-when: 1 %).",
      "Thesis discrepancies: (1) Eq. 5.7 names a the vertical semi-axis (y^2/a^2 - x^2/b^2 = 1) "
      "while Eq. 4.9 uses b as the vertical one; we follow Eq. 4.9 (Yagi's convention). (2) The "
      "printed conic Eq. 5.8 is a hyperbola with centre (" +
          FormatFixed(thesis.centre.x(), 2) + ", " + FormatFixed(thesis.centre.y(), 2) +
          ") and semi-axes " + FormatFixed(thesis.transverse_semi_axis, 3) + " (vertical) and " +
          FormatFixed(thesis.conjugate_semi_axis, 3) +
          " (horizontal), c = " + FormatFixed(thesis.focal_distance, 3) +
          ", not the printed a = 0.81, b = 0.79, c = 1.13 (about 12 % apart); the printed c does "
          "equal sqrt(0.81^2 + 0.79^2), so the three printed values agree with each other but "
          "not with the printed conic. (3) The thesis gives the semi-axes in cm from a "
          "photograph without stating the photograph's scale.",
      "The simulated mirror keeps the thesis' printed a = 8.1 mm and b = 7.9 mm "
      "(models/camera/hyperbolic_camera.h); Fig. 5.32 (eq-5.7-fig-5.32.png) shows the edge "
      "points and the fitted branch."};
  r.config = {{"px_per_mm", px_per_mm},
              {"photos", photos},
              {"height_mm", 18.0},
              {"canny", {40.0, 100.0}},
              {"subpixel", true},
              {"noise_stddev", 2.0},
              {"refine_iterations", calibration::HyperbolaFitOptions{}.refine_iterations}};
  figures::WritePng((fs::path(context.out_dir) / "eq-5.7-fig-5.32.png").string(),
                    calibration::DrawMirrorOverlay(first_photo, first));
  r.figures = {"eq-5.7-fig-5.32.png"};
  r.figure_captions = {
      "Fig. 5.32 — mirror profile, sub-pixel Canny edges (green), fitted "
      "hyperbola (red)"};
  return r;
}

}  // namespace

Experiment Eq57() {
  return {"eq-5.7", "Hyperbolic mirror a, b, c from an SVD conic fit to a rendered profile",
          RunEq57};
}

}  // namespace omnilrf::experiments::tables
