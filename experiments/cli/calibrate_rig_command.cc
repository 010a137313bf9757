// `omnilrf calibrate rig`: the camera of a new rig in one command (issue 20) — the mirror rim's
// centre, a central camera model fitted by bundle adjustment to checkerboard corners (found in the
// images or read from a table, refined on the images unless --no-refine-corners,
// calibration/corner_refinement.h), each parameter ± 1σ, every view used or its rejection named;
// the chain is experiments/pipelines/camera_calibration.h. The rig file (--out) gets "centre" and
// "camera" (calibration/rig.h), merged into the one there, written atomically after the whole
// computation succeeded; --json writes the camera part; --report writes overlays; --scan adds
// "rotation" (the LRF ↔ camera offset of `calibrate rotation --scan`).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "calibration/camera_formats.h"
#include "calibration/rig.h"
#include "calibration/rim_detector.h"
#include "experiments/cli/command.h"
#include "experiments/figures/plot.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/result_table.h"
#include "experiments/pipelines/camera_calibration.h"
#include "models/camera/image_io.h"
#include "models/core/error.h"
#include "models/sensors/lrf_spec.h"

namespace omnilrf::experiments::cli {
namespace {

using io::FormatFixed;

void PrintCalibration(const pipelines::CameraCalibrationRun& run) {
  if (run.rim) {
    std::cout << "rim centre (" << FormatFixed(run.rim->centre_px.x(), 2) << ", "
              << FormatFixed(run.rim->centre_px.y(), 2) << ") px over " << run.rim->images.size()
              << " images\n";
  }
  for (const calibration::RejectedView& r : run.no_rim) {
    std::cout << "no rim in " << r.view << ": " << r.why << "\n";
  }
  for (const calibration::CentralCalibration& fit : run.fits) {
    std::cout << fit.model << ": RMS " << FormatFixed(fit.rms_px, 4) << " px (mean "
              << FormatFixed(fit.mean_error_px, 4) << " px), " << fit.views.size() << " views, "
              << fit.rejected.size() << " rejected\n";
  }
  const calibration::CentralCalibration& best = run.Best();
  std::cout << "chosen: " << best.model << (run.fits.size() > 1 ? " (least RMS)" : "") << "\n";
  for (size_t i = 0; i < best.parameters.size(); ++i) {
    std::cout << "  " << best.parameter_names[i] << " = " << best.parameters[i] << " ± "
              << best.parameter_sigma[i] << "\n";
  }
  for (const calibration::HeldTerms& h : best.held_terms) {
    std::string names;
    for (const std::string& p : h.parameters) names += (names.empty() ? "" : ", ") + p;
    std::cout << "  " << h.group << " (" << names << ") held at 0: not needed by the corners (rise "
              << FormatFixed(h.statistic, 2) << " < " << FormatFixed(h.threshold, 2)
              << ", --term-significance)\n";
  }
  for (const calibration::CalibratedView& v : best.views) {
    std::cout << "  view " << v.name << ": " << v.corners << " corners, RMS "
              << FormatFixed(v.rms_px, 4) << " px\n";
  }
  for (const calibration::RejectedView& r : best.rejected) {
    std::cout << "  rejected " << r.view << ": " << r.why << "\n";
  }
}

// The checkerboard images and their corners, as `calibrate rig` and `calibrate check` take them.
void AddCheckerboardOptions(CLI::App* command, pipelines::CameraCalibrationInput* input,
                            std::string* board) {
  command->add_option("--images", input->images_dir, "folder of checkerboard images")->required();
  command->add_option("--board", *board, "inner corners COLSxROWS")->required();
  command->add_option("--square-mm", input->square_mm, "square side (mm) of a detected board")
      ->capture_default_str()
      ->check(Positive());
  command->add_option("--corners", input->corners_csv,
                      "corner table instead of detection (CSV with a header: image, u0_opencv, "
                      "v0_opencv, X_*, Y_*, Z*; the format of ../shared/data/omni)");
  command->add_flag("--sector-based", input->sector_based_fallback,
                    "where the classic checkerboard detector finds no board, try OpenCV's "
                    "sector-based one (findChessboardCornersSB)");
  command->add_flag(
      "--refine-corners,!--no-refine-corners", input->refine_corners,
      "refine every view's corners (the table's or the detector's) on its image: a saddle-point "
      "fit in a small window about each (calibration/corner_refinement.h; the default); "
      "--no-refine-corners takes them as they are");
}

// --board COLSxROWS into `input`.
void SetBoard(const std::string& board, const std::string& command,
              pipelines::CameraCalibrationInput* input) {
  const auto [columns, rows] =
      ParseTimes(board, command + ": --board", "COLSxROWS inner corners, e.g. 9x6");
  input->board_columns = columns;
  input->board_rows = rows;
}

// Per view: the image with the corners given (green) and reprojected (red); the rim overlay.
void WriteReport(const std::string& dir, const pipelines::CameraCalibrationRun& run) {
  namespace fs = std::filesystem;
  const calibration::CentralCalibration& best = run.Best();
  for (const calibration::CalibratedView& v : best.views) {
    const auto view = std::find_if(run.views.begin(), run.views.end(),
                                   [&](const auto& u) { return u.name == v.name; });
    const auto image = std::find_if(run.images.begin(), run.images.end(), [&](const auto& p) {
      return fs::path(p).filename().string() == v.name;
    });
    if (view == run.views.end() || image == run.images.end()) continue;
    cv::Mat overlay = camera::LoadColorImage(*image);
    for (size_t k = 0; k < v.reprojected_px.size(); ++k) {
      cv::drawMarker(overlay, view->image_px[k], cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 9);
      cv::drawMarker(
          overlay,
          cv::Point2f(v.reprojected_px[k].cast<float>().x(), v.reprojected_px[k].cast<float>().y()),
          cv::Scalar(0, 0, 255), cv::MARKER_SQUARE, 5);
    }
    figures::WritePng(
        (fs::path(dir) / ("corners-" + fs::path(v.name).stem().string() + ".png")).string(),
        overlay);
  }
  if (!run.images.empty()) {
    const cv::Mat first = camera::LoadColorImage(run.images.front());
    try {
      figures::WritePng((fs::path(dir) / "rim.png").string(),
                        calibration::DrawRimOverlay(first, calibration::DetectRim(first)));
    } catch (const core::Error&) {
      // no rim: nothing to draw (PrintCalibration named the image)
    }
  }
}

}  // namespace

void AddCalibrateRigCommand(CLI::App& calibrate) {
  struct Args {
    pipelines::CameraCalibrationInput input;
    std::string board;
    std::string out;
    std::string json;
    std::string report;
    std::vector<std::string> scans;
    std::vector<std::string> scan_images;
    std::string lrf;
    double min_radius_px = 65.0;
    double max_radius_px = 375.0;
    std::optional<double> lrf_below_viewpoint_m;
    std::vector<double> distance_range_m = {2.0, 11.0};
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "rig",
      "The camera of a new rig in one command: the mirror rim's centre and a central camera model "
      "(scaramuzza, unified, eucm, double-sphere) fitted by bundle adjustment to checkerboard "
      "corners, each parameter ± 1σ, every view used or its rejection named");
  AddCheckerboardOptions(command, &args->input, &args->board);
  command->add_option("--model", args->input.model,
                      "scaramuzza, unified, eucm or double-sphere (default: fit every model, "
                      "keep the least RMS)");
  command
      ->add_option("--fix", args->input.options.fixed_parameters,
                   "parameters held at their start, by name (e.g. skew: 0, which Kalibr's "
                   "omni-radtan needs)")
      ->delimiter(',');
  command
      ->add_option("--term-significance", args->input.options.term_significance,
                   "a model's optional terms (the unified model's radial and tangential "
                   "distortion, its skew) kept only if they lower the squared reprojection error "
                   "significantly at this level (a likelihood-ratio test; 0 keeps every term)")
      ->default_val(args->input.options.term_significance)
      ->check(CLI::Range(0.0, 0.5));
  command->add_option("--out", args->out, "the rig file (\"centre\" and \"camera\" merged in)")
      ->required();
  command->add_option("--json", args->json,
                      "write the camera part: {\"model\", \"rms_px\", \"views_used\", "
                      "\"views_rejected\": [{\"view\", \"why\"}], \"principal_point_px\", "
                      "\"principal_point_sigma_px\", \"parameters\", ...}");
  command->add_option("--report", args->report,
                      "write overlays: each view's given (green) and reprojected (red) corners, "
                      "the rim (PNG)");
  command->add_option(
      "--scan", args->scans,
      "CARMEN log whose first scan was taken with --scan-image: adds the LRF ↔ "
      "camera rotation offset (as calibrate rotation --scan, about the rim centre); repeat "
      "with --scan-image for more rig poses, pooled");
  command->add_option("--scan-image", args->scan_images,
                      "the omnidirectional image taken with --scan, one per --scan in order "
                      "(default, for one --scan: the first of --images)");
  command->add_option("--lrf", args->lrf, "--scan: " + LrfOptionHelp())
      ->check(CLI::IsMember(sensors::LrfSpec::KnownNames()));
  command->add_option("--min-radius", args->min_radius_px, "--scan: panorama inner radius (px)")
      ->capture_default_str();
  command->add_option("--max-radius", args->max_radius_px, "--scan: panorama outer radius (px)")
      ->capture_default_str();
  command->add_option("--lrf-below-viewpoint-m", args->lrf_below_viewpoint_m,
                      "adds the rig file's \"distance_pixel\" from the chosen camera: the LRF's "
                      "scan plane this far (m) from the camera's viewpoint along the direction its "
                      "image centre sees (for a camera looking up into its mirror: the LRF's "
                      "height below the viewpoint), the quartic of image radius against LRF "
                      "distance over --distance-range-m");
  command
      ->add_option("--distance-range-m", args->distance_range_m,
                   "--lrf-below-viewpoint-m: the LRF distances MIN,MAX (m) the quartic covers")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  command->callback([args] {
    SetBoard(args->board, "calibrate rig", &args->input);
    calibration::Rig rig;
    if (std::filesystem::exists(args->out)) {
      rig = calibration::ParseRig(args->out, io::ReadFile(args->out));
    }
    const pipelines::CameraCalibrationRun run = pipelines::CalibrateCameraFromImages(args->input);
    if (args->input.refine_corners) {
      std::cout << "corners refined on the images: mean shift "
                << FormatFixed(run.refinement_mean_shift_px, 3) << " px, "
                << run.refinement_kept_seeds << " kept at their seed\n";
    }
    PrintCalibration(run);
    if (run.rim) rig.centre = run.rim;
    rig.camera = run.Best();
    std::optional<calibration::MirrorShape> mirror;
    if (rig.camera->model == "unified") {
      mirror = calibration::HyperbolicMirrorShapeFromXi(rig.camera->parameters.at(4));
      if (mirror) {
        std::cout << "mirror (from xi, a hyperbola Z^2/b^2 - R^2/a^2 = 1): a/b "
                  << FormatFixed(mirror->a_over_b, 4) << ", c/b "
                  << FormatFixed(mirror->c_over_b, 4)
                  << " (the scale needs a length: calibrate mirror)\n";
      }
    }
    if (args->lrf_below_viewpoint_m) {
      rig.distance_pixel = calibration::DistancePixelFromCamera(
          *rig.camera, *args->lrf_below_viewpoint_m, args->distance_range_m[0],
          args->distance_range_m[1]);
      std::cout << "distance_pixel from the camera (LRF " << *args->lrf_below_viewpoint_m
                << " m from the viewpoint, " << args->distance_range_m[0] << "-"
                << args->distance_range_m[1] << " m): quartic misfit RMS "
                << FormatFixed(rig.distance_pixel->residual_rms_px, 3) << " px, max "
                << FormatFixed(rig.distance_pixel->max_abs_residual_px, 3) << " px\n";
    }
    if (!args->scans.empty()) {
      if (!rig.centre) {
        throw core::DataError(args->input.images_dir, 0,
                              "--scan needs the projection centre, and no image shows the rim");
      }
      std::vector<std::string> images = args->scan_images;
      if (images.empty() && args->scans.size() == 1) images.push_back(run.images.front());
      const calibration::RotationOffset r =
          AnglePairsFromScansAndImages(args->scans, images, rig.centre->centre_px,
                                       args->min_radius_px, args->max_radius_px, args->lrf)
              .offset;
      std::cout << "rotation offset " << FormatFixed(r.offset_degrees, 3) << " ± "
                << FormatFixed(r.standard_error_degrees, 3) << " deg over "
                << r.differences_degrees.size() << " pairs\n";
      rig.rotation = calibration::RotationFromFit(r);
    }
    if (!args->report.empty()) WriteReport(args->report, run);
    if (!args->json.empty()) {
      nlohmann::json camera = calibration::ToJson(*rig.camera);
      // Where the corners the fit saw came from (the rig file's "camera" has the fit alone).
      camera["corners"] = {{"source", args->input.corners_csv.empty() ? "detected" : "table"},
                           {"refined_on_images", args->input.refine_corners}};
      if (args->input.refine_corners) {
        camera["corners"]["mean_shift_px"] = run.refinement_mean_shift_px;
        camera["corners"]["kept_at_seed"] = run.refinement_kept_seeds;
      }
      if (mirror) {
        camera["mirror_shape"] = {{"a_over_b", mirror->a_over_b}, {"c_over_b", mirror->c_over_b}};
      }
      // The model's optional terms the corners did not need (held at 0; σ 0 in parameter_sigma).
      camera["held_terms"] = nlohmann::json::array();
      for (const calibration::HeldTerms& h : run.Best().held_terms) {
        camera["held_terms"].push_back({{"group", h.group},
                                        {"parameters", h.parameters},
                                        {"statistic", h.statistic},
                                        {"threshold", h.threshold}});
      }
      io::WriteFileAtomically(args->json, camera.dump(2) + "\n");
    }
    io::WriteFileAtomically(args->out, calibration::ToJson(rig).dump(2) + "\n");
  });
}

void AddCalibrateCheckCommand(CLI::App& calibrate) {
  struct Args {
    pipelines::CameraCalibrationInput input;
    std::string rig;
    std::string board;
    std::string json;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "check",
      "A rig file's camera on other checkerboard images: its parameters held fixed, only each "
      "board's pose fitted; the RMS beside the one the rig's own calibration reached");
  command->add_option("--rig", args->rig, "rig file with a \"camera\" (from calibrate rig)")
      ->required();
  AddCheckerboardOptions(command, &args->input, &args->board);
  command->add_option("--json", args->json,
                      "write {\"model\", \"rig_rms_px\", \"rms_px\", \"views_used\", "
                      "\"views_rejected\", \"views\", ...} here");
  command->callback([args] {
    SetBoard(args->board, "calibrate check", &args->input);
    const calibration::Rig rig = calibration::ParseRig(args->rig, io::ReadFile(args->rig));
    if (!rig.camera) {
      throw core::DataError(args->rig, 0, "no \"camera\" member (run omnilrf calibrate rig)");
    }
    args->input.model = rig.camera->model;
    args->input.options = calibration::HeldFixedOptions(*rig.camera);
    const pipelines::CameraCalibrationRun run = pipelines::CalibrateCameraFromImages(args->input);
    if (run.image_size != rig.camera->image_size) {
      throw core::DataError(args->input.images_dir, 0,
                            "images of " + std::to_string(run.image_size.width) + "x" +
                                std::to_string(run.image_size.height) + " px, the camera of " +
                                args->rig + " was calibrated on " +
                                std::to_string(rig.camera->image_size.width) + "x" +
                                std::to_string(rig.camera->image_size.height) + " px");
    }
    const calibration::CentralCalibration& check = run.Best();
    std::cout << args->rig << ": " << check.model << " camera on " << check.views.size()
              << " views of " << args->input.images_dir << ": RMS " << FormatFixed(check.rms_px, 4)
              << " px (its own calibration: " << FormatFixed(rig.camera->rms_px, 4) << " px over "
              << rig.camera->views.size() << " views)\n";
    for (const calibration::CalibratedView& v : check.views) {
      std::cout << "  view " << v.name << ": " << v.corners << " corners, RMS "
                << FormatFixed(v.rms_px, 4) << " px\n";
    }
    for (const calibration::RejectedView& r : check.rejected) {
      std::cout << "  rejected " << r.view << ": " << r.why << "\n";
    }
    if (!args->json.empty()) {
      nlohmann::json out = calibration::ToJson(check);
      out["rig_rms_px"] = rig.camera->rms_px;
      out.erase("parameter_sigma");  // held fixed: no σ of their own here
      out.erase("principal_point_sigma_px");
      io::WriteFileAtomically(args->json, out.dump(2) + "\n");
    }
  });
}

void AddCalibrateFormatCommands(CLI::App& calibrate) {
  struct Args {
    std::string rig;
    std::string format;
    std::string file;
  };
  const std::string formats =
      "ocamcalib (calib_results.txt), kalibr (camchain.yaml) or opencv "
      "(omnidir YAML)";
  auto out = std::make_shared<Args>();
  CLI::App* to = calibrate.add_subcommand(
      "export", "Write a rig file's \"camera\" in the format of OCamCalib, Kalibr or OpenCV");
  to->add_option("--rig", out->rig, "rig file with a \"camera\" (from calibrate rig)")->required();
  to->add_option("--format", out->format, formats)->required();
  to->add_option("--out", out->file, "the file to write")->required();
  to->callback([out] {
    const calibration::CameraFormat format = calibration::CameraFormatFromName(out->format);
    const calibration::Rig rig = calibration::ParseRig(out->rig, io::ReadFile(out->rig));
    if (!rig.camera) {
      throw core::DataError(out->rig, 0, "no \"camera\" member (run omnilrf calibrate rig)");
    }
    io::WriteFileAtomically(out->file, calibration::ExportCamera(*rig.camera, format));
  });
  auto in = std::make_shared<Args>();
  CLI::App* from = calibrate.add_subcommand(
      "import",
      "Read a camera calibrated by OCamCalib, Kalibr or OpenCV into a rig file's "
      "\"camera\"");
  from->add_option("--format", in->format, formats)->required();
  from->add_option("--file", in->file, "the file to read")->required();
  from->add_option("--out", in->rig, "the rig file (\"camera\" merged in)")->required();
  from->callback([in] {
    const calibration::CameraFormat format = calibration::CameraFormatFromName(in->format);
    calibration::Rig rig;
    if (std::filesystem::exists(in->rig)) {
      rig = calibration::ParseRig(in->rig, io::ReadFile(in->rig));
    }
    rig.camera = calibration::ImportCamera(in->file, io::ReadFile(in->file), format);
    io::WriteFileAtomically(in->rig, calibration::ToJson(rig).dump(2) + "\n");
  });
}

}  // namespace omnilrf::experiments::cli
