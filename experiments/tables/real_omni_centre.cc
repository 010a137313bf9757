// real-omni-centre: the projection centre of real catadioptric images from the outer mirror rim
// and the inner black disc (calibration/rim_detector.h).
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/rim_detector.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_io.h"
#include "models/core/error.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

io::ResultTable RunRealOmniCentre(const RunContext& context) {
  if (!RealDataPresent(context, "omni/ocamcalib-vmr"))
    return RealDataNotFound(context, "omni/ocamcalib-vmr");
  struct Set {
    std::string name;
    std::vector<std::string> files;
    Eigen::Vector2d reference;
  };
  const fs::path root(context.data_dir);
  std::vector<Set> sets;
  {
    Set vmr{.name = "ocamcalib-vmr", .reference = {516.8, 384.1}};
    for (int k = 0; k < 10; ++k) {
      vmr.files.push_back(
          (root / "omni/ocamcalib-vmr" / ("VMRImage" + std::to_string(k) + ".jpg")).string());
    }
    sets.push_back(vmr);
  }
  if (fs::is_directory(root / "omni/mei-gsoc2015/omnidir_images")) {
    Set mei{.name = "mei-gsoc2015", .reference = {630.0, 432.0}};
    const int count = context.quick ? 6 : 18;
    for (int k = 1; k <= count; ++k) {
      mei.files.push_back(
          (root / "omni/mei-gsoc2015/omnidir_images" / (std::to_string(k) + ".jpg")).string());
    }
    sets.push_back(mei);
  }
  io::ResultTable r;
  r.table.columns = {"set",
                     "image",
                     "rim u (px)",
                     "rim v (px)",
                     "rim 1 sigma u (px)",
                     "rim 1 sigma v (px)",
                     "rim radius (px)",
                     "rim residual RMS (px)",
                     "rim distance to reference (px)",
                     "inner disc u (px)",
                     "inner disc v (px)",
                     "inner disc radius (px)"};
  size_t total = 0, done = 0;
  for (const auto& s : sets) total += s.files.size();
  std::vector<std::string> summaries;
  std::string first_overlay;
  for (const auto& s : sets) {
    std::vector<Eigen::Vector2d> centres;
    double worst = 0.0;
    for (const auto& file : s.files) {
      const cv::Mat image = camera::LoadColorImage(file);
      calibration::RimDetectorOptions rim_options;
      rim_options.robust.seed = context.seed;  // the RANSAC sample stream
      const calibration::RimDetection rim = calibration::DetectRim(image, rim_options);
      io::Cell disc_u, disc_v, disc_r;
      try {
        calibration::RimDetectorOptions disc_options = calibration::RimDetectorOptions::InnerDisc();
        disc_options.robust.seed = context.seed;
        const calibration::RimDetection disc = calibration::DetectRim(image, disc_options);
        // The camera's reflection is concentric with the rim to a few pixels; anything else is
        // another dark blob (the mount, a monitor) and is reported as not found.
        if ((disc.fit.circle.centre_px - rim.fit.circle.centre_px).norm() <= 20.0) {
          disc_u = disc.fit.circle.centre_px.x();
          disc_v = disc.fit.circle.centre_px.y();
          disc_r = disc.fit.circle.radius_px;
        } else {
          disc_u = std::string("not found (not concentric)");
        }
      } catch (const core::Error&) {
        disc_u = std::string("not found");
      }
      const auto& c = rim.fit.circle;
      const double distance = (c.centre_px - s.reference).norm();
      worst = std::max(worst, distance);
      centres.push_back(c.centre_px);
      r.table.AddRow({s.name, fs::path(file).filename().string(), c.centre_px.x(), c.centre_px.y(),
                      rim.fit.centre_stddev_px.x(), rim.fit.centre_stddev_px.y(), c.radius_px,
                      rim.fit.residual_rms_px, distance, disc_u, disc_v, disc_r});
      if (first_overlay.empty()) {
        first_overlay = "real-omni-centre-" + s.name + ".png";
        figures::WritePng((fs::path(context.out_dir) / first_overlay).string(),
                          calibration::DrawRimOverlay(image, rim));
      }
      context.progress(static_cast<double>(++done) / static_cast<double>(total));
    }
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& c : centres) mean += c;
    mean /= static_cast<double>(centres.size());
    Eigen::Vector2d var = Eigen::Vector2d::Zero();
    for (const auto& c : centres) var += (c - mean).cwiseAbs2();
    var /= static_cast<double>(centres.size());
    const Eigen::Vector2d spread = var.cwiseSqrt();
    r.table.AddRow({s.name, std::string("mean (population std in the sigma columns)"), mean.x(),
                    mean.y(), spread.x(), spread.y(), io::Cell{}, io::Cell{},
                    (mean - s.reference).norm(), io::Cell{}, io::Cell{}, io::Cell{}});
    summaries.push_back(
        s.name + ": mean rim centre (" + FormatFixed(mean.x(), 2) + ", " +
        FormatFixed(mean.y(), 2) + ") px, spread (" + FormatFixed(spread.x(), 2) + ", " +
        FormatFixed(spread.y(), 2) + ") px, worst distance to the reference (" +
        FormatFixed(s.reference.x(), 1) + ", " + FormatFixed(s.reference.y(), 1) + ") " +
        FormatFixed(worst, 2) + " px over " + std::to_string(centres.size()) + " images.");
  }
  r.notes = {
      "Outer rim: 720 radial profiles from the image centre, the strongest radial-derivative "
      "peaks (plus the outermost) in 0.45-0.8 of the short side, RANSAC over 3-point circles, "
      "geometric fit (Gander et al. 1994) trimmed at 2 sigma, antipodally balanced, repeated "
      "from the fitted centre. Inner disc: the same with radii 0.04-0.15 and dark-inside "
      "polarity, accepted only within 20 px of the rim centre. Centre 1 sigma is the fit's formal "
      "uncertainty; the image-to-image spread is "
      "the honest figure (content next to the rim moves the edge by a few tenths of a pixel).",
      "References: VMR rim centre (516.8 ± 0.14, 384.1 ± 0.20) px by a geometric circle fit "
      "(data README); mei-gsoc2015 principal point (629.9, 431.9) px from a unified-model "
      "calibration (cv::omnidir on the shipped corners, data README)."};
  for (auto& s : summaries) r.notes.push_back(s);
  r.notes.push_back(
      "On the Mei rig the rim centre lies about 4 px below the calibrated principal point, "
      "consistently over all images, and the inner disc about 2-3 px: the principal point of a "
      "unified-model calibration is not the centre of the rim's image when the mirror axis is "
      "not exactly the camera's optical axis. On VMR the inner disc centre (about (516, 386)) is "
      "likewise nearer the unified-model principal point (515.6, 385.3) than the rim centre is. "
      "The rim is the projection-centre estimate that needs no calibration target; the principal "
      "point needs one.");
  r.figures = {first_overlay};
  r.figure_captions = {"The first image with its fitted rim circle, centre cross and rim points"};
  r.config = {{"rays", 720},
              {"min_radius_fraction", 0.45},
              {"max_radius_fraction", 0.80},
              {"inlier_threshold_px", 2.0},
              {"ransac_iterations", 4000}};
  r.seeds = {context.seed};
  return r;
}

}  // namespace

Experiment RealOmniCentre() {
  return {"real-omni-centre",
          "Projection centre of real catadioptric images: outer mirror rim and inner disc",
          RunRealOmniCentre};
}

}  // namespace omnilrf::experiments::tables
