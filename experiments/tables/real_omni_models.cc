// real-omni-models: every central camera model (calibration/central_model.h) fitted by the bundle
// adjustment of `omnilrf calibrate rig` (experiments/pipelines/camera_calibration.h) on the real
// catadioptric sets of ../shared/data/omni — VMR with its reference corners, mei-gsoc2015 with the
// corners found in its images, then both with those corners refined on the images
// (what `calibrate rig` does by default, calibration/corner_refinement.h) — beside cv::omnidir
// (calibration/unified_model.h) on the same corners in the same run: RMS, each view's RMS, the
// principal point ± 1σ and its distance to the mirror rim's centre. No seed: the rim fit's RANSAC
// and everything after it are seeded by their own defaults. --quick runs VMR only.
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/unified_model.h"
#include "experiments/pipelines/camera_calibration.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

std::string PerViewRms(const calibration::CentralCalibration& fit) {
  std::string out;
  for (const calibration::CalibratedView& v : fit.views) {
    out += (out.empty() ? "" : " ") + io::FormatFixed(v.rms_px, 3);
  }
  return out;
}

io::ResultTable RunRealOmniModels(const RunContext& context) {
  const std::vector<CheckerboardSet>& sets = CatadioptricCheckerboardSets();
  if (!RealDataPresent(context, sets[0].images)) return RealDataNotFound(context, sets[0].images);
  io::ResultTable r;
  r.table.columns = {"set",
                     "corners",
                     "model",
                     "views used",
                     "views rejected",
                     "RMS (px)",
                     "mean error (px)",
                     "per-view RMS (px)",
                     "principal point u (px)",
                     "u sigma (px)",
                     "principal point v (px)",
                     "v sigma (px)",
                     "distance to rim centre (px)"};
  size_t done = 0;
  std::vector<std::string> refinement_notes;
  for (const CheckerboardSet& s : sets) {
    const fs::path images = fs::path(context.data_dir) / s.images;
    if (!fs::exists(images) || (context.quick && done > 0)) continue;  // --quick: VMR only
    // The corners as given (the table's or the detector's), then refined on the images
    // (`calibrate rig`'s default, and its defaults); every fit of a row pair sees the same
    // corners.
    for (const bool refine : {false, true}) {
      pipelines::CameraCalibrationInput input{.images_dir = images.string(),
                                              .board_columns = s.columns,
                                              .board_rows = s.rows,
                                              .refine_corners = refine};
      if (*s.corners) input.corners_csv = (fs::path(context.data_dir) / s.corners).string();
      const pipelines::CameraCalibrationRun run = pipelines::CalibrateCameraFromImages(input);
      const std::string corners = refine ? "refined" : (*s.corners ? "reference" : "detected");
      const Eigen::Vector2d rim = run.rim ? run.rim->centre_px : Eigen::Vector2d::Zero();
      for (const calibration::CentralCalibration& fit : run.fits) {
        const Eigen::Vector2d pp = fit.PrincipalPointPx(), sigma = fit.PrincipalPointSigmaPx();
        r.table.AddRow({std::string(s.name), corners, fit.model,
                        static_cast<double>(fit.views.size()),
                        static_cast<double>(fit.rejected.size()), fit.rms_px, fit.mean_error_px,
                        PerViewRms(fit), pp.x(), sigma.x(), pp.y(), sigma.y(), (pp - rim).norm()});
      }
      // cv::omnidir on the same corners, its skew fixed (the default of calibrate unified) and
      // free (the unified model here); it reports no σ.
      for (const bool fix_skew : {true, false}) {
        const calibration::UnifiedModelResult u =
            calibration::CalibrateUnifiedModel(run.views, run.image_size, {.fix_skew = fix_skew});
        const Eigen::Vector2d pp(u.cx_px, u.cy_px);
        r.table.AddRow(
            {std::string(s.name), corners,
             std::string(fix_skew ? "cv::omnidir (skew fixed)" : "cv::omnidir (skew free)"),
             static_cast<double>(u.used_views.size()),
             static_cast<double>(run.views.size() - u.used_views.size()), u.rms_px, io::Cell{},
             io::Cell{}, pp.x(), io::Cell{}, pp.y(), io::Cell{}, (pp - rim).norm()});
      }
      if (refine) {
        refinement_notes.push_back(std::string(s.name) + ": refinement moved the corners by " +
                                   io::FormatFixed(run.refinement_mean_shift_px, 3) +
                                   " px on average; " + std::to_string(run.refinement_kept_seeds) +
                                   " kept their seed.");
      }
    }
    context.progress(static_cast<double>(++done) / static_cast<double>(sets.size()));
  }
  r.notes = {
      "Each model by the bundle adjustment of `omnilrf calibrate rig` (Ceres, Huber 1 px, every "
      "board pose free; started from the rim centre and a sweep of parabolic cameras, no user "
      "input); RMS is the root mean square of the corners' reprojection distances, 'mean error' "
      "their mean. The model `calibrate rig` chooses is the one with the least RMS.",
      "VMR: the 42 reference corners of each of the 10 views (VMRImage_corners.csv); "
      "mei-gsoc2015: the 9x6 corners OpenCV's classic detector finds in the images (the images "
      "without a board are rejected views, named in the rig file). cv::omnidir runs on exactly "
      "the same corners, with its skew fixed and free; the unified model here has Mei's skew "
      "free, as the data README's cv::omnidir figure has it.",
      "'refined': the same corners refined on their images as `calibrate rig` does by default "
      "(a saddle-point fit, Lucchese & Mitra 2002, in a window of at most 4 px about each corner "
      "after a 1 px Gaussian blur; the same defaults for both sets), and every model and "
      "cv::omnidir fitted again to them. The reference corners' own localisation noise is part "
      "of the 'reference' RMS; what the refinement removes is that part ('reference' / 'detected' "
      "rows: `calibrate rig --no-refine-corners`).",
      "Scaramuzza's polynomial, EUCM and the double sphere have no tangential term: on "
      "mei-gsoc2015, whose mirror is decentred (the unified fit's p1 is large), they cannot follow "
      "the image and their RMS is several times the unified model's.",
      "The principal point and the rim's centre differ by the rig's misalignment (see "
      "real-omnidir)."};
  r.notes.insert(r.notes.end(), refinement_notes.begin(), refinement_notes.end());
  const calibration::CentralCalibrationOptions defaults;
  r.config = {{"huber_px", defaults.huber_px},
              {"reject_rms_multiple", defaults.reject_rms_multiple},
              {"reject_min_rms_px", defaults.reject_min_rms_px},
              {"sweep_steps", defaults.sweep_steps}};
  r.config["quick"] = context.quick;
  return r;
}

}  // namespace

Experiment RealOmniModels() {
  return {"real-omni-models",
          "Central camera models (Scaramuzza, unified, EUCM, double sphere) by bundle adjustment "
          "on real catadioptric corners, beside cv::omnidir",
          RunRealOmniModels, /*cost_seconds=*/30};
}

}  // namespace omnilrf::experiments::tables
