// table-5.4: the thesis' projection-centre search (§4.2.3, §5.2.2 II) and its iterations on
// rendered images with known truth (Fig. 5.13).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>

#include "calibration/thesis_centre_search.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/omni_fixtures.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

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
      mirror.centre_px += Eigen::Vector2d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));
    }
    const cv::Mat image = RenderCentreScene(mirror, seed);
    const calibration::CentreSearchResult result = calibration::SearchProjectionCentre(image);
    const double error = (result.fit.circle.centre_px - mirror.centre_px).norm();
    max_error = std::max(max_error, error);
    sum_error += error;
    trials.AddRow({static_cast<double>(k), std::to_string(seed),
                   static_cast<double>(result.iterations.size() - 1), mirror.centre_px.x(),
                   mirror.centre_px.y(), result.fit.circle.centre_px.x(),
                   result.fit.circle.centre_px.y(), error});
    if (k == 0) {
      for (size_t i = 0; i < result.iterations.size(); ++i) {
        const auto& it = result.iterations[i];
        const double move =
            i == 0 ? 0.0 : (it.centre_px - result.iterations[i - 1].centre_px).norm();
        r.table.AddRow({i == 0 ? std::string("initial guess (image centre)")
                               : "iteration " + std::to_string(i),
                        it.centre_px.x(), it.centre_px.y(),
                        i == 0 ? io::Cell{} : io::Cell{it.radius_px},
                        i == 0 ? io::Cell{} : io::Cell{move},
                        i == 0 ? io::Cell{} : io::Cell{static_cast<double>(it.boundary_points)},
                        (it.centre_px - mirror.centre_px).norm()});
      }
      r.table.AddRow({std::string("truth (render 0)"), mirror.centre_px.x(), mirror.centre_px.y(),
                      io::Cell{}, io::Cell{}, io::Cell{}, 0.0});
      // Fig. 5.13: the render, the filled board region, and the fit.
      cv::Mat overlay = image.clone();
      for (const auto& p : result.boundary) {
        overlay.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x())) = {0, 255, 255};
      }
      const auto& c = result.fit.circle;
      cv::circle(overlay, cv::Point2d(c.centre_px.x(), c.centre_px.y()),
                 static_cast<int>(std::lround(c.radius_px)), cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
      cv::drawMarker(overlay, cv::Point2d(c.centre_px.x(), c.centre_px.y()), cv::Scalar(0, 0, 255),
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

}  // namespace

Experiment Table54() {
  return {"table-5.4",
          "Projection centre search on rendered images (iterations from the image "
          "centre, Fig. 5.13)",
          RunTable54};
}

}  // namespace omnilrf::experiments::tables
