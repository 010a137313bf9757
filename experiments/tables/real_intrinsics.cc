// real-intrinsics: pinhole intrinsics of real checkerboard views beside the Bouguet toolbox's
// result (the tool of thesis Table 5.9).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/intrinsics.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_io.h"
#include "models/camera/pinhole_camera.h"
#include "models/core/error.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

io::ResultTable RunRealIntrinsics(const RunContext& context) {
  const std::string folder = "camera/lcct-checkerboards";
  if (!RealDataPresent(context, folder)) return RealDataNotFound(context, folder);
  calibration::IntrinsicsOptions options;
  options.board = {.columns = 7, .rows = 5};
  std::vector<std::vector<cv::Point2f>> corners;
  cv::Size size;
  for (int k = 1; k <= 15; ++k) {
    const std::string file =
        (fs::path(context.data_dir) / folder / ("img_target" + std::to_string(k) + ".jpg"))
            .string();
    const cv::Mat image = camera::LoadColorImage(file);
    size = image.size();
    auto found = calibration::DetectCheckerboard(image, options.board);
    if (!found) throw core::DataError(file, 0, "checkerboard 7x5 not found");
    corners.push_back(std::move(*found));
    context.progress(k / 16.0);
  }
  const calibration::IntrinsicsResult ours =
      calibration::CalibrateIntrinsics(corners, size, options);
  struct Row {
    const char* name;
    double value, sigma, bouguet, bouguet_error;
  };
  const Row rows[] = {
      {"fc x (px)", ours.fx_px, ours.fx_stddev_px, 1588.853342543797, 31.8015809041168},
      {"fc y (px)", ours.fy_px, ours.fy_stddev_px, 1589.141065148706, 29.31413224592395},
      {"cc x (px)", ours.cx_px, ours.cx_stddev_px, 336.8521046847094, 49.27375602847652},
      {"cc y (px)", ours.cy_px, ours.cy_stddev_px, 166.2204834948582, 39.98539537337805},
      {"kc 1", ours.distortion[0], ours.distortion_stddev[0], -0.183448717338282,
       0.066741056034172},
      {"kc 2", ours.distortion[1], ours.distortion_stddev[1], -0.034396151458065,
       0.873747062658826},
      {"kc 3 (p1)", ours.distortion[2], ours.distortion_stddev[2], -0.005473481906443,
       0.006527073109278},
      {"kc 4 (p2)", ours.distortion[3], ours.distortion_stddev[3], 0.004392952805618,
       0.004504614774849},
  };
  io::ResultTable r;
  r.table.columns = {"parameter",     "ours",           "ours 1 sigma",        "Bouguet toolbox",
                     "Bouguet error", "ours - Bouguet", "within Bouguet error"};
  for (const auto& row : rows) {
    const double diff = row.value - row.bouguet;
    r.table.AddRow({std::string(row.name), row.value, row.sigma, row.bouguet, row.bouguet_error,
                    diff, std::string(std::abs(diff) <= row.bouguet_error ? "yes" : "no")});
  }
  r.table.AddRow({std::string("reprojection RMS (px)"), ours.rms_px, io::Cell{}, io::Cell{},
                  io::Cell{}, io::Cell{}, std::string(ours.rms_px <= 0.2 ? "<= 0.2" : "> 0.2")});
  r.thesis = io::Table{};
  r.thesis->columns = {"parameter", "thesis Table 5.9 (its own camera, 640x480)"};
  r.thesis->AddRow({std::string("fc x (px)"), 688.99});
  r.thesis->AddRow({std::string("fc y (px)"), 688.99});
  r.thesis->AddRow({std::string("cc x (px)"), 319.50});
  r.thesis->AddRow({std::string("cc y (px)"), 239.50});
  r.thesis->AddRow({std::string("skew"), 0.0});
  r.thesis->AddRow({std::string("kc"), std::string("0, 0, 0, 0")});
  r.thesis_source = "thesis Table 5.9 (a different camera; shown for its fields)";
  r.notes = {
      "15 real 640x480 views of a 7x5-inner-corner board (CMU LCCT sample data); corners by "
      "cv::findChessboardCorners + cornerSubPix (11x11), cv::calibrateCamera with k3 fixed "
      "(the Bouguet toolbox's est_dist = [1 1 1 1 0]); 1 sigma from stdDeviationsIntrinsics.",
      "The Bouguet toolbox's *_error fields are about three times the standard deviation "
      "(toolbox documentation); ours are 1 sigma and come out at about half of theirs.",
      "Thesis discrepancy: Table 5.9 gives fc = (688.99, 688.99), cc = (319.50, 239.50) = "
      "((640-1)/2, (480-1)/2) and kc = 0, which are exactly the toolbox's initial values "
      "(principal "
      "point at the image centre, no distortion, equal focal lengths) rather than an optimised "
      "result; the thesis' camera cannot be re-measured, so this table reports the toolbox's "
      "fields on public views instead."};
  r.config = {{"board", "7x5"}, {"fix_k3", true}, {"views", ours.views}};
  return r;
}

}  // namespace

Experiment RealIntrinsics() {
  return {"real-intrinsics",
          "Pinhole intrinsics of real checkerboard views vs the Bouguet toolbox (Table 5.9's tool)",
          RunRealIntrinsics};
}

}  // namespace omnilrf::experiments::tables
