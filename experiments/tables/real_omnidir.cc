// real-omnidir: the unified (Mei) camera model by cv::omnidir on the real catadioptric corner
// sets of ../shared/data/omni (calibration/unified_model.h) — a target-based cross-check of the
// target-free projection-centre estimate (the mirror rim, real-omni-centre).
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/rim_detector.h"
#include "calibration/unified_model.h"
#include "experiments/io/corners_csv.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_io.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

struct CornerSet {
  const char* name;
  const char* folder;   // under data_dir
  const char* corners;  // file in folder
  const char* images;   // image sub-folder of folder ("" = folder itself)
  cv::Size size;
  Eigen::Vector2d reference_pp;  // README: cv::omnidir on the same corners
  double reference_rms_px;
};

io::ResultTable RunRealOmnidir(const RunContext& context) {
  const std::vector<CornerSet> sets = {{"ocamcalib-vmr",
                                        "omni/ocamcalib-vmr",
                                        "VMRImage_corners.csv",
                                        "",
                                        {1024, 768},
                                        {515.6, 385.3},
                                        0.333},
                                       {"mei-gsoc2015",
                                        "omni/mei-gsoc2015",
                                        "opencv_detected_corners_9x6.csv",
                                        "omnidir_images",
                                        {1280, 960},
                                        {629.9, 431.9},
                                        0.363}};
  if (!RealDataPresent(context, sets[0].folder)) return RealDataNotFound(context, sets[0].folder);
  io::ResultTable r;
  r.table.columns = {"set",
                     "views given",
                     "views used",
                     "fx (px)",
                     "fy (px)",
                     "cx (px)",
                     "cy (px)",
                     "xi (unitless)",
                     "RMS (px)",
                     "data README cx, cy (px)",
                     "data README RMS (px)",
                     "mean rim centre u, v (px)",
                     "principal point - rim centre (px)"};
  size_t done = 0;
  for (const CornerSet& s : sets) {
    const fs::path folder = fs::path(context.data_dir) / s.folder;
    if (!fs::exists(folder / s.corners)) continue;
    std::vector<calibration::UnifiedView> views;
    for (const io::CornerView& c : io::ReadCornersCsv((folder / s.corners).string())) {
      views.push_back(
          calibration::MakeUnifiedView(c.image, c.board_x, c.board_y, c.board_z, c.u_px, c.v_px));
    }
    const calibration::UnifiedModelResult u = calibration::CalibrateUnifiedModel(views, s.size);
    // The rim on the same images (the views OpenCV used).
    Eigen::Vector2d rim = Eigen::Vector2d::Zero();
    for (const std::string& image : u.used_views) {
      calibration::RimDetectorOptions rim_options;
      rim_options.robust.seed = context.seed;
      rim += calibration::DetectRim(camera::LoadColorImage((folder / s.images / image).string()),
                                    rim_options)
                 .fit.circle.centre_px;
    }
    rim /= static_cast<double>(u.used_views.size());
    const Eigen::Vector2d pp(u.cx_px, u.cy_px);
    r.table.AddRow(
        {std::string(s.name), static_cast<double>(u.given_views),
         static_cast<double>(u.used_views.size()), u.fx_px, u.fy_px, u.cx_px, u.cy_px, u.xi,
         u.rms_px,
         io::FormatFixed(s.reference_pp.x(), 1) + ", " + io::FormatFixed(s.reference_pp.y(), 1),
         s.reference_rms_px, io::FormatFixed(rim.x(), 2) + ", " + io::FormatFixed(rim.y(), 2),
         (pp - rim).norm()});
    context.progress(static_cast<double>(++done) / static_cast<double>(sets.size()));
  }
  r.notes = {
      "cv::omnidir::calibrate (OpenCV 4.6 ccalib; skew fixed at 0, 300 iterations, eps 1e-8) on "
      "the shipped corners: VMR's 42 reference corners per view (0-based u0/v0_opencv, 30 mm "
      "squares), Mei's OpenCV-detected 9x6 corners on 15 of its 18 images (board in squares). "
      "'views used' is what OpenCV kept: it drops, silently, views whose initial error is >= 100 "
      "px (calibration/unified_model.h reports them).",
      "The principal point of the unified model and the centre of the rim's image are different "
      "things: they coincide only when the mirror axis is the camera's optical axis. Their "
      "distance is the rig's misalignment as seen in the image, about 1-2 px on VMR and about "
      "4 px on the Mei rig, in v: so the rim centre of mei-gsoc2015 cannot be within 3 px of "
      "(630, 432), which is this principal point.",
      "The data README's figures are the same calibration made when the data was prepared; they "
      "are the check on this run."};
  r.config = {{"flags", "CALIB_FIX_SKEW"}, {"max_iterations", 300}, {"epsilon", 1e-8}};
  r.seeds = {context.seed};
  return r;
}

}  // namespace

Experiment RealOmnidir() {
  return {"real-omnidir",
          "Unified (Mei) model by cv::omnidir on real catadioptric corners: principal point vs "
          "the mirror rim's centre",
          RunRealOmnidir};
}

}  // namespace omnilrf::experiments::tables
