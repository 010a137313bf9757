// table-5.9: pinhole intrinsics on rendered checkerboard views with the thesis' printed
// intrinsics as the truth (Table 5.9).
#include <cmath>
#include <string>
#include <vector>

#include "calibration/intrinsics.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/pinhole_camera.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

using io::FormatFixed;

// Table 5.9 on rendered views: the thesis' printed intrinsics as the truth (with a mild barrel
// distortion, since a real lens has one), seeded board poses, the same detector and calibration
// as real-intrinsics.
io::ResultTable RunTable59(const RunContext& context) {
  const camera::PinholeCamera truth{.fx_px = 688.99,
                                    .fy_px = 688.99,
                                    .cx_px = 319.50,
                                    .cy_px = 239.50,
                                    .distortion = {-0.12, 0.05, 0.0, 0.0, 0.0}};
  const camera::CheckerboardSpec board{.inner_columns = 9, .inner_rows = 6, .square_size = 0.03};
  const calibration::CheckerboardOptions detect{.columns = 9, .rows = 6, .square_size_mm = 30.0};
  const int views = context.quick ? 4 : 8;
  const std::uint64_t seed = core::DeriveSeed(context.seed, "table-5.9");
  core::Rng rng(seed);
  std::vector<std::vector<cv::Point2f>> corners;
  int rejected = 0;
  for (int k = 0; k < views; ++k) {
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(rng.Uniform(-0.3, 0.3), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rng.Uniform(-0.45, 0.45), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rng.Uniform(-0.45, 0.45), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d t =
        Eigen::Vector3d(rng.Uniform(-0.03, 0.03), rng.Uniform(-0.03, 0.03), rng.Uniform(0.5, 0.7)) +
        rotation * Eigen::Vector3d(-0.12, -0.075, 0.0);
    const auto found = calibration::DetectCheckerboard(
        camera::RenderCheckerboard(truth, board, rotation, t, 2), detect);
    if (found) {
      corners.push_back(*found);
    } else {
      ++rejected;
    }
    context.progress(0.8 * (k + 1) / views);
  }
  const calibration::IntrinsicsResult fit =
      calibration::CalibrateIntrinsics(corners, cv::Size(640, 480), {.board = detect});
  io::ResultTable r;
  r.table.columns = {"parameter", "fitted", "fitted 1 sigma", "truth", "error (%)"};
  const auto add = [&](const char* name, double value, double sigma, double t) {
    r.table.AddRow({std::string(name), value, sigma, t,
                    t != 0.0 ? io::Cell{100.0 * (value - t) / t} : io::Cell{}});
  };
  add("fc x (px)", fit.fx_px, fit.fx_stddev_px, truth.fx_px);
  add("fc y (px)", fit.fy_px, fit.fy_stddev_px, truth.fy_px);
  add("cc x (px)", fit.cx_px, fit.cx_stddev_px, truth.cx_px);
  add("cc y (px)", fit.cy_px, fit.cy_stddev_px, truth.cy_px);
  add("kc 1", fit.distortion[0], fit.distortion_stddev[0], truth.distortion[0]);
  add("kc 2", fit.distortion[1], fit.distortion_stddev[1], truth.distortion[1]);
  add("kc 3 (p1)", fit.distortion[2], fit.distortion_stddev[2], 0.0);
  add("kc 4 (p2)", fit.distortion[3], fit.distortion_stddev[3], 0.0);
  r.table.AddRow(
      {std::string("reprojection RMS (px)"), fit.rms_px, io::Cell{}, io::Cell{}, io::Cell{}});
  double worst = 0.0;
  for (double e : {fit.fx_px / truth.fx_px, fit.fy_px / truth.fy_px, fit.cx_px / truth.cx_px,
                   fit.cy_px / truth.cy_px}) {
    worst = std::max(worst, 100.0 * std::abs(e - 1.0));
  }
  r.thesis = io::Table{};
  r.thesis->columns = {"parameter", "thesis Table 5.9 (px)"};
  r.thesis->AddRow({std::string("fc"), std::string("688.99, 688.99")});
  r.thesis->AddRow({std::string("cc"), std::string("319.50, 239.50")});
  r.thesis->AddRow({std::string("skew"), 0.0});
  r.thesis->AddRow({std::string("kc"), std::string("0, 0, 0, 0")});
  r.thesis_source = "thesis Table 5.9";
  r.notes = {
      std::to_string(corners.size()) +
          " rendered 640x480 views of a 9x6-inner-corner board "
          "(30 mm squares, seeded poses 0.5-0.7 m away, tilted up to 26 deg, 2x2 supersampled; " +
          std::to_string(rejected) +
          " views where the board was not found were dropped), a camera with the thesis' "
          "printed fc and cc and a barrel distortion kc = (-0.12, 0.05, 0, 0); detection and "
          "calibration as in real-intrinsics (cornerSubPix, calibrateCamera with k3 fixed). "
          "Worst fc/cc error " +
          FormatFixed(worst, 3) + " % (done-when: 0.5 %).",
      "kc 2 is not determined by a few near, moderately tilted views (its 1 sigma exceeds its "
      "value), as on the real views; fc, cc and kc 1 are.",
      "The thesis' Table 5.9 values are the Bouguet toolbox's initial guesses (see "
      "real-intrinsics); here they only serve as a plausible truth."};
  r.config = {{"views", views}, {"board", "9x6"}, {"fix_k3", true}, {"supersample", 2}};
  r.seeds = {seed};
  return r;
}

}  // namespace

Experiment Table59() {
  return {"table-5.9", "Pinhole intrinsics recovered from rendered checkerboard views", RunTable59};
}

}  // namespace omnilrf::experiments::tables
