// Rig calibration on rendered omnidirectional images with known truth (models/camera/
// omni_renderer.h): Table 5.4 (the thesis' projection-centre search and its iterations, §4.2.3,
// §5.2.2 II) and Eq. 5.7–5.8 (the mirror's a, b, c from an SVD hyperbola fit to the edges of a
// side photograph, §4.3.2, §5.5.1).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "calibration/angle_matching.h"
#include "calibration/hyperbola_fit.h"
#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "calibration/polynomial_fit.h"
#include "calibration/rotation_offset.h"
#include "calibration/thesis_centre_search.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_ops.h"
#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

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
  trials.columns = {"render",      "seed",          "iterations",    "true x (px)",
                    "true y (px)", "centre x (px)", "centre y (px)", "error to truth (px)"};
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
      figures::WritePng((fs::path(context.out_dir) / "table-5.4-fig-5.13.png").string(), all);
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
      "From the image centre (512, 384) the first fit lands on the centre and the second only "
      "confirms it (moves < 0.01 px); the thesis' second iteration still moved 0.025 px, as a "
      "real board's outline is not an exact circle. Error to the truth: mean " +
          FormatFixed(sum_error / renders, 3) + " px, max " + FormatFixed(max_error, 3) +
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
          FormatFixed(worst, 3) + " % (done-when: 1 %).",
      "Thesis discrepancies: (1) Eq. 5.7 names a the vertical semi-axis (y^2/a^2 - x^2/b^2 = 1) "
      "while Eq. 4.9 uses b as the vertical one; we follow Eq. 4.9 (Yagi's convention). (2) The "
      "printed conic Eq. 5.8 is a hyperbola with centre (" +
          FormatFixed(thesis.center.x(), 2) + ", " + FormatFixed(thesis.center.y(), 2) +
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

// `scene` with every element dark from the floor to `height_meters`: a horizontal colour edge at
// that height on every wall, door and pillar (the thesis' gray board at a known height, Fig. 5.33).
world::Scene WithDarkBand(const world::Scene& scene, double height_meters) {
  world::Scene banded;
  banded.set_name(scene.name() + "-band");
  for (const world::Material& m : scene.materials()) {
    if (!world::IsBuiltinMaterial(m.name)) banded.AddMaterial(m);
  }
  for (const world::Element& e : scene.elements()) {
    const double top = e.bottom_meters + e.height_meters;
    if (top <= height_meters) {
      world::Element dark = e;
      dark.material = "dark";
      banded.AddElement(dark);
    } else if (e.bottom_meters < height_meters) {
      world::Element dark = e, upper = e;
      dark.material = "dark";
      dark.height_meters = height_meters - e.bottom_meters;
      upper.bottom_meters = height_meters;
      upper.height_meters = top - height_meters;
      banded.AddElement(dark);
      banded.AddElement(upper);
    } else {
      banded.AddElement(e);
    }
  }
  return banded;
}

// The radius of the dark-to-bright edge along the ray at `azimuth` nearest to `expected_px`
// (within ±window), sub-pixel by linear interpolation at the mid level; NaN when there is none.
double MeasureBandEdgePx(const cv::Mat& gray, const Eigen::Vector2d& centre, double azimuth,
                         double expected_px, double window_px) {
  constexpr double kStep = 0.1;
  const Eigen::Vector2d direction(std::cos(azimuth), std::sin(azimuth));
  std::vector<double> radius, level;
  for (double r = expected_px - window_px; r <= expected_px + window_px; r += kStep) {
    const Eigen::Vector2d p = centre + r * direction;
    if (p.x() < 0 || p.y() < 0 || p.x() >= gray.cols - 1 || p.y() >= gray.rows - 1) continue;
    level.push_back(camera::SampleBilinear(gray, p.x(), p.y()));
    radius.push_back(r);
  }
  if (level.size() < 3) return std::nan("");
  const auto [lo, hi] = std::minmax_element(level.begin(), level.end());
  if (*hi - *lo < 8.0) return std::nan("");
  const double mid = 0.5 * (*lo + *hi);
  double best = std::nan("");
  for (size_t i = 0; i + 1 < level.size(); ++i) {
    if (level[i] < mid && level[i + 1] >= mid) {
      const double r = radius[i] + kStep * (mid - level[i]) / (level[i + 1] - level[i]);
      if (std::isnan(best) || std::abs(r - expected_px) < std::abs(best - expected_px)) best = r;
    }
  }
  return best;
}

// Thesis Table 5.10 (= Table A.2): height (cm), mean and standard deviation of the error (%).
constexpr double kTable510[17][3] = {{30.8, 1.85, 0.89},  {37.4, 2.35, 0.99},  {47.3, 2.80, 1.23},
                                     {58.0, 2.72, 1.46},  {67.8, 3.21, 1.33},  {76.6, 3.27, 1.28},
                                     {87.2, 3.36, 1.41},  {97.4, 3.73, 1.51},  {106.3, 3.93, 1.53},
                                     {115.6, 3.96, 1.43}, {125.8, 3.42, 1.73}, {136.4, 4.20, 1.75},
                                     {144.2, 4.90, 1.91}, {162.2, 5.05, 1.62}, {168.8, 5.30, 1.53},
                                     {174.2, 4.82, 1.72}, {187.9, 3.98, 1.38}};

// The rendered rig of Table 5.10 and the simulated Table 5.5: corridor-4f, one LMS-100 scan at
// 0.9 m, and the lower-line model built from the calibration chain on renders — centre (Table
// 5.4's search), mirror (Eq. 5.7's fit), HPVCL radius (the band edge at the viewpoint's height,
// Fig. 5.15–5.16) — never from the truth.
struct CalibratedRenderedRig {
  world::Scene scene;
  camera::HyperbolicCamera truth;
  camera::OmniRig rig;
  camera::OmniRenderOptions render_options;
  sensors::LaserScan scan;
  calibration::MirrorFit mirror;
  calibration::LowerLineModel model;

  // Gray (float) render with every element dark from the floor to `height`.
  cv::Mat RenderBand(double height) const {
    cv::Mat gray;
    cv::cvtColor(
        camera::RenderOmniImage(WithDarkBand(scene, height), {}, truth, rig, render_options), gray,
        cv::COLOR_BGR2GRAY);
    gray.convertTo(gray, CV_32F);
    return gray;
  }
  // The image azimuth of beam i (through the rig's rotation offset).
  double Azimuth(size_t i) const {
    return scan.BeamAngle(i) - core::DegreesToRadians(model.rotation_offset_degrees);
  }
};

CalibratedRenderedRig CalibrateRenderedRig(const RunContext& context, const std::string& name) {
  CalibratedRenderedRig c{.scene = world::LoadScene("corridor-4f")};
  c.rig = camera::OmniRig{.pose = c.scene.sensor_pose()};
  c.render_options = camera::OmniRenderOptions{.seed = context.seed};
  const calibration::CentreSearchResult centre = calibration::SearchProjectionCentre(
      RenderCentreScene(c.truth, core::DeriveSeed(context.seed, name + "/centre")));
  c.mirror = calibration::FitMirrorProfile(
      camera::RenderMirrorProfile(c.truth, 18.0, 25.0, {960, 520}, {480.0, 470.0}),
      {.px_per_mm = 25.0});
  const sensors::LrfSimulator lrf(sensors::LrfSpec::ByName("lms100"));
  core::Rng lrf_rng(core::DeriveSeed(context.seed, name + "/lrf"));
  c.scan = lrf.Simulate(c.scene, c.rig.pose, 0.9, 0.0, lrf_rng);
  c.model = calibration::LowerLineModel{.a_mm = c.mirror.a_mm,
                                        .b_mm = c.mirror.b_mm,
                                        .center_px = centre.fit.circle.center_px,
                                        .viewpoint_height_meters = c.rig.viewpoint_height_meters,
                                        .rotation_offset_degrees = c.rig.rotation_offset_degrees};
  // HPVCL: every edge at the viewpoint's height lies on one circle; its median radius.
  const cv::Mat gray = c.RenderBand(c.rig.viewpoint_height_meters);
  std::vector<double> radii;
  for (size_t i = 0; i < c.scan.size(); ++i) {
    if (!c.scan.IsValid(i)) continue;
    const double r = MeasureBandEdgePx(gray, c.model.center_px, c.Azimuth(i), 300.0, 40.0);
    if (std::isfinite(r)) radii.push_back(r);
  }
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  c.model.horizon_radius_px = radii[radii.size() / 2];
  return c;
}

// Table 5.5 / Fig. 5.19 on the rendered rig: LRF-range / image-radius pairs measured on a
// render, the quartic fitted to them, and how far that quartic is from the mirror's true curve.
io::ResultTable RunTable55Sim(const RunContext& context) {
  const CalibratedRenderedRig c = CalibrateRenderedRig(context, "table-5.5-sim");
  const double lrf_height = 0.9;
  const cv::Mat gray = c.RenderBand(lrf_height);
  // Every valid beam's pair: the range, and the band edge at the LRF's height along its azimuth
  // (searched ±25 px around the calibrated lower-line model's radius, as in Table 5.10).
  std::vector<double> range, radius;
  for (size_t i = 0; i < c.scan.size(); ++i) {
    if (!c.scan.IsValid(i) || c.scan.ranges[i] < 2.0 || c.scan.ranges[i] > 11.0) continue;
    const double prior = c.model.RadiusPx(c.scan.ranges[i], lrf_height);
    if (!std::isfinite(prior) || prior > c.truth.rim_radius_px - 5.0) continue;
    const double measured = MeasureBandEdgePx(gray, c.model.center_px, c.Azimuth(i), prior, 25.0);
    if (!std::isfinite(measured)) continue;
    range.push_back(c.scan.ranges[i]);
    radius.push_back(measured);
  }
  if (range.size() < 20) throw core::DataError("table-5.5-sim", 0, "fewer than 20 pairs measured");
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
    return c.truth.RadiusAtElevationPx(std::atan2(lrf_height - c.rig.viewpoint_height_meters, d))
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

io::ResultTable RunTable510(const RunContext& context) {
  const CalibratedRenderedRig c = CalibrateRenderedRig(context, "table-5.10");
  const sensors::LaserScan& scan = c.scan;
  const camera::HyperbolicCamera& truth = c.truth;
  const calibration::MirrorFit& mirror = c.mirror;
  const calibration::LowerLineModel& model = c.model;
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
      const double azimuth =
          scan.BeamAngle(i) - core::DegreesToRadians(model.rotation_offset_degrees);
      const double measured = MeasureBandEdgePx(gray, model.center_px, azimuth, predicted, 25.0);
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
    r.table.AddRow({kTable510[k][0], mean, std::sqrt(var), worst,
                    static_cast<double>(errors.size()), pixel_sum / n});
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
          FormatFixed(model.center_px.x(), 3) + ", " + FormatFixed(model.center_px.y(), 3) +
          ") px from the gray-board search, a = " + FormatFixed(mirror.a_mm, 4) +
          " mm, b = " + FormatFixed(mirror.b_mm, 4) + " mm from the profile fit, HPVCL radius " +
          FormatFixed(model.horizon_radius_px, 2) + " px (truth " +
          FormatFixed(truth.HorizonRadiusPx(), 2) +
          ") as the median edge radius at the viewpoint's height; the rotation offset is the "
          "rig's true 4.75 deg (its calibration on renders is not built yet).",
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

io::ResultTable RunFig517(const RunContext& context) {
  // Ming-Da 6F's lab (the thesis' Fig. 5.10-5.11 site): cabinets, pillars and desks give vertical
  // edges at many azimuths.
  const world::Scene scene = world::LoadScene("ncslab");
  const camera::HyperbolicCamera truth;
  const std::uint64_t seed = core::DeriveSeed(context.seed, "fig-5.17");
  // The centre from the thesis' search (same camera), then per rig pose: a render without the
  // board, its panorama and vertical lines, and one LRF scan with its corners.
  const calibration::CentreSearchResult centre =
      calibration::SearchProjectionCentre(RenderCentreScene(truth, seed));
  const camera::PanoramaOptions panorama{.center_px = centre.fit.circle.center_px,
                                         .min_radius_px = truth.inner_radius_px + 5.0,
                                         .max_radius_px = truth.rim_radius_px - 5.0};
  const sensors::LrfSimulator lrf(sensors::LrfSpec::ByName("lms100"));
  struct View {
    camera::OmniRig rig;
    cv::Mat image, pano;
    camera::VerticalLineResult lines;
    calibration::AngleFeatures features;
  };
  std::vector<View> views;
  const double offsets[4][3] = {{0, 0, 0}, {0.4, 0.3, 25}, {-0.4, -0.3, -30}, {0.3, -0.4, 60}};
  const int pose_count = context.quick ? 2 : 4;
  std::vector<sensors::SurfaceHit> hits;
  for (int k = 0; k < pose_count; ++k) {
    View view;
    view.rig.pose = scene.sensor_pose() * core::Pose2(offsets[k][0], offsets[k][1],
                                                      core::DegreesToRadians(offsets[k][2]));
    const camera::OmniRenderOptions options{.seed = core::DeriveSeed(seed, "view", k)};
    view.image = camera::RenderOmniImage(scene, {}, truth, view.rig, options);
    view.pano = camera::UnwrapPanorama(view.image, panorama);
    view.lines = camera::DetectVerticalLines(view.pano, panorama, {.min_length_fraction = 0.08});
    core::Rng lrf_rng(core::DeriveSeed(seed, "lrf", k));
    view.features.lrf_degrees =
        calibration::ScanCornerDegrees(lrf.Simulate(scene, view.rig.pose, 0.9, 0.0, lrf_rng));
    for (const auto& line : view.lines.lines) {
      view.features.camera_degrees.push_back(line.azimuth_degrees);
    }
    views.push_back(std::move(view));
    context.progress(0.2 * (k + 1));
  }
  const camera::OmniRig& rig = views.front().rig;
  size_t corner_count = 0, line_count = 0;
  std::vector<calibration::AngleFeatures> features;
  for (const View& view : views) {
    corner_count += view.features.lrf_degrees.size();
    line_count += view.features.camera_degrees.size();
    features.push_back(view.features);
  }
  const calibration::AngleMatch match = calibration::MatchAngles(features);
  const std::vector<calibration::AnglePair>& pairs = match.pairs;
  const calibration::RotationOffset& fit = match.offset;
  const std::vector<double>& corners = views.front().features.lrf_degrees;
  const camera::VerticalLineResult& lines = views.front().lines;
  const cv::Mat& image = views.front().image;
  const cv::Mat& pano = views.front().pano;
  io::ResultTable r;
  r.table.columns = {"feature", "LRF angle (deg)", "camera angle (deg)", "difference (deg)",
                     "residual (deg)"};
  for (size_t i = 0; i < pairs.size(); ++i) {
    r.table.AddRow({"pair " + std::to_string(i + 1), pairs[i].lrf_degrees, pairs[i].camera_degrees,
                    fit.differences_degrees[i], fit.residuals_degrees[i]});
  }
  r.table.AddRow({std::string("offset (circular mean)"), io::Cell{}, io::Cell{}, fit.offset_degrees,
                  io::Cell{}});
  r.table.AddRow({std::string("standard error"), io::Cell{}, io::Cell{}, fit.standard_error_degrees,
                  io::Cell{}});
  r.table.AddRow(
      {std::string("truth"), io::Cell{}, io::Cell{}, rig.rotation_offset_degrees, io::Cell{}});
  r.table.AddRow({std::string("error (offset - truth)"), io::Cell{}, io::Cell{},
                  fit.offset_degrees - rig.rotation_offset_degrees, io::Cell{}});
  r.thesis = io::Table{};
  r.thesis->columns = {"item", "angle 1 (deg)", "angle 2 (deg)", "angle 3 (deg)", "angle 4 (deg)"};
  r.thesis->AddRow({std::string("LRF"), 158.0, 117.5, 25.5, 14.5});
  r.thesis->AddRow({std::string("omnidirectional camera"), 156.5, 113.0, 19.0, 9.0});
  r.thesis_source = "thesis Table 5.6 (its four hand-matched pairs; printed mean 4.75)";
  r.notes = {
      "Rendered ncslab (Ming-Da 601, the thesis' 6F site) from " + std::to_string(pose_count) +
          " rig poses (true rotation offset " + FormatFixed(rig.rotation_offset_degrees, 2) +
          " deg). Camera side (Fig. 4.13): projection centre from the gray-board search, "
          "panorama 350x721 (0.5 deg columns) between the inner disc and the rim, histogram "
          "equalisation, Sobel vertical edges, area filter, vertical lines with their azimuths. "
          "LRF side: one simulated LMS-100 scan per pose; break points (Eq. 4.4-4.5, the edge "
          "placed "
          "between the two beams of the jump) and angular points (split at > 0.1 m from the "
          "chord) within 8 m.",
      "Association (automatic, where the thesis matched by hand): the offset most corner/line "
      "differences agree on, then each corner's nearest line within 1.5 deg, refitted and "
      "re-paired within 0.75 deg. " +
          std::to_string(corner_count) + " LRF corners, " + std::to_string(line_count) +
          " vertical lines, " + std::to_string(pairs.size()) + " pairs; offset " +
          FormatFixed(fit.offset_degrees, 3) + " ± " + FormatFixed(fit.standard_error_degrees, 3) +
          " deg, error " + FormatFixed(fit.offset_degrees - rig.rotation_offset_degrees, 3) +
          " deg (done-when: 0.2 deg).",
      "Fig. 5.14 (fig-5.17-fig-5.14.png): the first pose's render and its panorama; Fig. 5.17 "
      "(fig-5.17-vertical-lines.png): its equalised panorama's vertical edges with the detected "
      "lines (red) and "
      "the LRF corners moved by the fitted offset (green ticks)."};
  r.config = {{"scene", "corridor-4f"},
              {"panorama", "350x721"},
              {"corner_max_range_meters", 8.0},
              {"angular_delta_meters", 0.1},
              {"pair_tolerance_degrees", 0.75}};
  r.seeds = {seed};
  // Figures.
  cv::Mat small;
  cv::resize(image, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::Mat pano_small = pano.clone();
  cv::Mat left(std::max(small.rows, pano_small.rows), small.cols + pano_small.cols, CV_8UC3,
               cv::Scalar(255, 255, 255));
  small.copyTo(left(cv::Rect(0, 0, small.cols, small.rows)));
  pano_small.copyTo(left(cv::Rect(small.cols, 0, pano_small.cols, pano_small.rows)));
  figures::WritePng((fs::path(context.out_dir) / "fig-5.17-fig-5.14.png").string(), left);
  cv::Mat edges;
  cv::cvtColor(lines.edges, edges, cv::COLOR_GRAY2BGR);
  cv::Mat equalised = camera::EqualizeHistogram(pano);
  cv::Mat figure;
  cv::vconcat(equalised, edges, figure);
  for (const auto& line : lines.lines) {
    const int x = static_cast<int>(std::lround(line.column_px));
    cv::line(figure, {x, pano.rows}, {x, 2 * pano.rows - 1}, cv::Scalar(0, 0, 255), 1);
  }
  for (double c : corners) {
    const double column =
        (core::RadiansToDegrees(c) - fit.offset_degrees) / 360.0 * (panorama.width_px - 1);
    const double wrapped = column < 0 ? column + panorama.width_px - 1 : column;
    const int x = static_cast<int>(std::lround(wrapped));
    cv::line(figure, {x, pano.rows - 12}, {x, pano.rows + 12}, cv::Scalar(0, 255, 0), 2);
  }
  figures::WritePng((fs::path(context.out_dir) / "fig-5.17-vertical-lines.png").string(), figure);
  r.figures = {"fig-5.17-fig-5.14.png", "fig-5.17-vertical-lines.png"};
  r.figure_captions = {"Fig. 5.14 — rendered omnidirectional image and its 350x721 panorama",
                       "Fig. 5.17 — equalised panorama, Sobel vertical edges, detected lines "
                       "(red) and LRF corners at the fitted offset (green)"};
  return r;
}

// Fig. 5.16: how constant the HPVCL radius is. Every element is dark up to the viewpoint's height,
// so the edge it makes lies on the HPVCL circle in every direction; its radius is measured every
// 0.5° around the calibrated centre and compared with their median (the thesis' Pixel_Radius).
io::ResultTable RunFig516(const RunContext& context) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  const camera::HyperbolicCamera truth;
  const camera::OmniRig rig{.pose = scene.sensor_pose()};
  const std::uint64_t seed = core::DeriveSeed(context.seed, "fig-5.16");
  const Eigen::Vector2d centre =
      calibration::SearchProjectionCentre(RenderCentreScene(truth, seed)).fit.circle.center_px;
  cv::Mat gray;
  cv::cvtColor(camera::RenderOmniImage(WithDarkBand(scene, rig.viewpoint_height_meters), {}, truth,
                                       rig, {.seed = seed}),
               gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(gray, CV_32F);
  std::vector<double> radii;
  for (int k = 0; k < 720; ++k) {
    const double azimuth = core::DegreesToRadians(0.5 * k);
    const double r = MeasureBandEdgePx(gray, centre, azimuth, truth.HorizonRadiusPx(), 40.0);
    if (std::isfinite(r)) radii.push_back(r);
  }
  std::vector<double> sorted = radii;
  std::sort(sorted.begin(), sorted.end());
  const double pixel_radius = sorted[sorted.size() / 2];
  figures::PlotSeries differences{.label = "azimuths", .style = figures::PlotSeries::Style::kBars};
  figures::PlotSeries errors{.label = "azimuths", .style = figures::PlotSeries::Style::kBars};
  constexpr double kBin = 0.1;  // px
  std::map<int, int> difference_counts, error_counts;
  double sum_abs = 0.0, max_abs = 0.0;
  for (double r : radii) {
    const double d = r - pixel_radius;
    ++difference_counts[static_cast<int>(std::floor(d / kBin))];
    ++error_counts[static_cast<int>(std::floor(100.0 * std::abs(d) / pixel_radius / 0.01))];
    sum_abs += std::abs(d);
    max_abs = std::max(max_abs, std::abs(d));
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
  const double n = static_cast<double>(radii.size());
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
      "Mean |difference| " + FormatFixed(sum_abs / n, 3) + " px, max " + FormatFixed(max_abs, 3) +
          " px; Error Pixel (Eq. 5.4) mean " + FormatFixed(100.0 * sum_abs / n / pixel_radius, 4) +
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

Experiment Fig517() {
  return {"fig-5.17",
          "Vertical lines and LRF corners on a render: the rotation offset (Table 5.6, Figs. "
          "5.14, 5.17)",
          RunFig517};
}

Experiment Table510() {
  return {"table-5.10",
          "Lower line of the bounding box from the mirror model at the thesis' heights",
          RunTable510};
}

Experiment Table55Sim() {
  return {"table-5.5-sim",
          "Distance to pixel on renders: the quartic fitted to measured LRF-range / image-radius "
          "pairs (Table 5.5, Fig. 5.19)",
          RunTable55Sim};
}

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
