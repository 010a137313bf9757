// Rig calibration on rendered omnidirectional images with known truth (models/camera/
// omni_renderer.h): Table 5.4 (the thesis' projection-centre search and its iterations, §4.2.3,
// §5.2.2 II) and Eq. 5.7–5.8 (the mirror's a, b, c from an SVD hyperbola fit to the edges of a
// side photograph, §4.3.2, §5.5.1).
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "calibration/hyperbola_fit.h"
#include "calibration/mirror_fit.h"
#include "calibration/thesis_centre_search.h"
#include "experiments/io/plot.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

// The rendered rig of Table 5.4: corridor-4f at the scene's pose with a round gray board under
// the robot, walkers around it.
cv::Mat RenderCentreScene(const camera::HyperbolicCamera& mirror, std::uint64_t seed) {
  world::Scene scene = world::LoadScene("corridor-4f");
  const camera::OmniRig rig{.pose = scene.sensor_pose()};
  const Eigen::Vector2d at(rig.pose.x(), rig.pose.y());
  const auto walkers = camera::PlaceWalkers(scene, at, 3, seed);
  camera::AddRoundFloorBoard(&scene, at);
  return camera::RenderOmniImage(scene, walkers, mirror, rig, {.seed = seed});
}

io::ResultTable RunTable54(const RunContext& context) {
  const int renders = context.quick ? 2 : 5;
  io::ResultTable r;
  r.table.columns = {"step",      "centre x (px)",   "centre y (px)",      "radius (px)",
                     "move (px)", "boundary points", "error to truth (px)"};
  io::Table trials;
  trials.columns = {"render",        "seed",          "iterations",
                    "centre x (px)", "centre y (px)", "error to truth (px)"};
  double max_error = 0.0, sum_error = 0.0;
  for (int k = 0; k < renders; ++k) {
    const std::uint64_t seed = core::DeriveSeed(context.seed, "table-5.4", k);
    r.seeds.push_back(seed);
    // Render 0 has the thesis' centre; the others move it by up to half a pixel, so that the
    // board's outline is not symmetric on the pixel grid.
    camera::HyperbolicCamera mirror;
    if (k > 0) {
      core::Rng rng(seed);
      mirror.center_px += Eigen::Vector2d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));
    }
    const cv::Mat image = RenderCentreScene(mirror, seed);
    const calibration::CentreSearchResult result = calibration::SearchProjectionCentre(image);
    const double error = (result.fit.circle.center_px - mirror.center_px).norm();
    max_error = std::max(max_error, error);
    sum_error += error;
    trials.AddRow({static_cast<double>(k), std::to_string(seed),
                   static_cast<double>(result.iterations.size() - 1), mirror.center_px.x(),
                   mirror.center_px.y(), result.fit.circle.center_px.x(),
                   result.fit.circle.center_px.y(), error});
    if (k == 0) {
      for (size_t i = 0; i < result.iterations.size(); ++i) {
        const auto& it = result.iterations[i];
        const double move =
            i == 0 ? 0.0 : (it.center_px - result.iterations[i - 1].center_px).norm();
        r.table.AddRow({i == 0 ? std::string("initial guess (image centre)")
                               : "iteration " + std::to_string(i),
                        it.center_px.x(), it.center_px.y(),
                        i == 0 ? io::Cell{} : io::Cell{it.radius_px},
                        i == 0 ? io::Cell{} : io::Cell{move},
                        i == 0 ? io::Cell{} : io::Cell{static_cast<double>(it.boundary_points)},
                        (it.center_px - mirror.center_px).norm()});
      }
      r.table.AddRow({std::string("truth (render 0)"), mirror.center_px.x(), mirror.center_px.y(),
                      io::Cell{}, io::Cell{}, io::Cell{}, 0.0});
      // Fig. 5.13: the render, the filled board region, and the fit.
      cv::Mat overlay = image.clone();
      for (const auto& p : result.boundary) {
        overlay.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x())) = {0, 255, 255};
      }
      const auto& c = result.fit.circle;
      cv::circle(overlay, cv::Point2d(c.center_px.x(), c.center_px.y()),
                 static_cast<int>(std::lround(c.radius_px)), cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
      cv::drawMarker(overlay, cv::Point2d(c.center_px.x(), c.center_px.y()), cv::Scalar(0, 0, 255),
                     cv::MARKER_CROSS, 20, 1);
      cv::Mat region;
      cv::cvtColor(result.region, region, cv::COLOR_GRAY2BGR);
      cv::Mat both;
      cv::hconcat(image, region, both);
      cv::Mat all;
      cv::hconcat(both, overlay, all);
      cv::resize(all, all, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      io::WritePng((fs::path(context.out_dir) / "table-5.4-fig-5.13.png").string(), all);
    }
    context.progress(static_cast<double>(k + 1) / renders);
  }
  r.table.AddRow({"mean error over " + std::to_string(renders) + " renders (px)", io::Cell{},
                  io::Cell{}, io::Cell{}, io::Cell{}, io::Cell{}, sum_error / renders});
  r.table.AddRow({"max error over " + std::to_string(renders) + " renders (px)", io::Cell{},
                  io::Cell{}, io::Cell{}, io::Cell{}, io::Cell{}, max_error});
  r.trials = trials;
  r.thesis = io::Table{};
  r.thesis->columns = {"coordinate", "initial result (px)", "first iterative (px)",
                       "second iterative (px)", "final result (px)"};
  r.thesis->AddRow({std::string("X"), 512.0, 530.147, 530.1288, 530.0});
  r.thesis->AddRow({std::string("Y"), 384.0, 394.2445, 394.2285, 394.0});
  r.thesis_source = "thesis Table 5.4";
  r.notes = {
      "Rendered 1024x768 images of corridor-4f (hyperbolic mirror a = 8.1 mm, b = 7.9 mm, f = "
      "839 px, true centre (530, 394) in render 0 and moved by up to 0.5 px in the others, "
      "low-light exposure 0.45, noise 2 gray levels, 3 walkers) "
      "with a round gray board of 1.1 m radius under the robot. Pipeline as §4.2.3: cut a disc "
      "of 200 px about the current centre, RGB gray threshold, region growing from the first "
      "board pixel below the centre, hole filling, geometric least-squares circle (Gander et "
      "al. 1994) on the outer boundary, repeat from the fitted centre until it moves < 0.01 px.",
      "Like the thesis, the search converges in two fits from the image centre (512, 384); "
      "the third only confirms. Error to the truth: mean " +
          Fixed(sum_error / renders, 3) + " px, max " + Fixed(max_error, 3) +
          " px over the renders (done-when: 0.1 px).",
      "Thesis: the 'final result' (530, 394) is the second iteration rounded to whole pixels, not "
      "a further iteration; the thesis does not say how the image was cut or where the region "
      "growing was seeded (choices documented in calibration/thesis_centre_search.h).",
      "Fig. 5.13 (table-5.4-fig-5.13.png): the render, the filled board region, the boundary "
      "(yellow) and the fitted circle and centre (red)."};
  r.config = {{"scene", "corridor-4f"}, {"board_radius_meters", 1.1},
              {"renders", renders},     {"cut_radius_px", 200},
              {"tolerance_px", 0.01},   {"exposure", 0.45},
              {"noise_stddev", 2.0},    {"true_centre_px", {530.0, 394.0}}};
  r.figures = {"table-5.4-fig-5.13.png"};
  r.figure_captions = {
      "Fig. 5.13 — rendered image, filled gray-board region, boundary and fitted circle"};
  return r;
}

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
          Fixed(worst, 3) + " % (done-when: 1 %).",
      "Thesis discrepancies: (1) Eq. 5.7 names a the vertical semi-axis (y^2/a^2 - x^2/b^2 = 1) "
      "while Eq. 4.9 uses b as the vertical one; we follow Eq. 4.9 (Yagi's convention). (2) The "
      "printed conic Eq. 5.8 is a hyperbola with centre (" +
          Fixed(thesis.center.x(), 2) + ", " + Fixed(thesis.center.y(), 2) + ") and semi-axes " +
          Fixed(thesis.transverse_semi_axis, 3) + " (vertical) and " +
          Fixed(thesis.conjugate_semi_axis, 3) +
          " (horizontal), c = " + Fixed(thesis.focal_distance, 3) +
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
  io::WritePng((fs::path(context.out_dir) / "eq-5.7-fig-5.32.png").string(),
               calibration::DrawMirrorOverlay(first_photo, first));
  r.figures = {"eq-5.7-fig-5.32.png"};
  r.figure_captions = {
      "Fig. 5.32 — mirror profile, sub-pixel Canny edges (green), fitted "
      "hyperbola (red)"};
  return r;
}

}  // namespace

Experiment Table54() {
  return {"table-5.4",
          "Projection centre search on rendered images (iterations from the image "
          "centre, Fig. 5.13)",
          RunTable54};
}

Experiment Eq57() {
  return {"eq-5.7", "Hyperbolic mirror a, b, c from an SVD conic fit to a rendered profile",
          RunEq57};
}

}  // namespace omnilrf::experiments::tables
