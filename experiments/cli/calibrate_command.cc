// `omnilrf calibrate centre|mirror|intrinsics|unified|distance-pixel|rotation|horizon`: calibrate
// a new LRF + omnidirectional-camera rig (thesis §4.2, §5.2.2, §5.5.1). Each subcommand is parse →
// call → print → write: it reads the rig file (--rig FILE, calibration/rig.h: one JSON object with
// one key per calibration step) before any work, so a malformed rig fails first with its
// file:line; runs the calibration; prints the result with its uncertainty; writes the step's JSON
// (--json OUT) and merges it into the rig file and, where there is an image, writes an overlay PNG
// for a person to check. Every output is written atomically and only after the whole computation
// succeeded, so a failure never damages an existing rig file. `calibrate center` is kept as an
// alias of `calibrate centre`.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "calibration/angle_matching.h"
#include "calibration/circle_fit.h"
#include "calibration/horizon_radius.h"
#include "calibration/intrinsics.h"
#include "calibration/mirror_fit.h"
#include "calibration/polynomial_fit.h"
#include "calibration/rig.h"
#include "calibration/rim_detector.h"
#include "calibration/rotation_offset.h"
#include "calibration/thesis_centre_search.h"
#include "calibration/unified_model.h"
#include "experiments/cli/command.h"
#include "experiments/figures/plot.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/corners_csv.h"
#include "experiments/io/pairs_csv.h"
#include "experiments/io/result_table.h"
#include "experiments/io/ros_bag.h"
#include "experiments/pipelines/rig_calibration.h"
#include "models/camera/image_io.h"
#include "models/camera/image_ops.h"
#include "models/core/error.h"
#include "models/sensors/lrf_spec.h"

namespace omnilrf::experiments::cli {
namespace {

using io::FormatFixed;

// The rig file at `path`; empty when `path` is empty or does not exist yet (the first calibration
// step creates it). Throws core::DataError(path, line, ...) for a malformed one.
calibration::Rig ReadRig(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return {};
  return calibration::ParseRig(path, io::ReadFile(path));
}

// Writes the step's JSON to --json and `rig` (with the step merged in) to --rig.
void WriteOutputs(const std::string& json_path, const std::string& rig_path,
                  const calibration::Rig& rig, const nlohmann::json& step) {
  if (!json_path.empty()) io::WriteFileAtomically(json_path, step.dump(2) + "\n");
  if (!rig_path.empty()) {
    io::WriteFileAtomically(rig_path, calibration::ToJson(rig).dump(2) + "\n");
  }
}

// The projection centre as --centre U V gives it, else the rig's "centre"; throws naming `command`
// when there is neither.
Eigen::Vector2d CentreFrom(const std::vector<double>& option, const calibration::Rig& rig,
                           const std::string& command) {
  if (option.size() == 2) return {option[0], option[1]};
  if (rig.centre) return rig.centre->centre_px;
  throw core::InvalidInput(command +
                           " needs the projection centre (--centre U V, or a --rig file with "
                           "\"centre\" from `calibrate centre`)");
}

calibration::RigCentreImage CentreImage(
    const std::string& path, const calibration::RimDetection& detection,
    const std::vector<calibration::CentreSearchIteration>& steps) {
  calibration::RigCentreImage image = calibration::CentreImageFromFit(path, detection.fit);
  if (steps.empty()) image.rays_with_rim = detection.rays_with_rim;
  for (const auto& step : steps) image.iterations.push_back(step.centre_px);
  return image;
}

void PrintCentre(const calibration::RigCentre& centre) {
  for (const calibration::RigCentreImage& c : centre.images) {
    std::cout << c.image << ": centre (" << FormatFixed(c.centre_px.x(), 2) << " ± "
              << FormatFixed(c.centre_stddev_px.x(), 2) << ", " << FormatFixed(c.centre_px.y(), 2)
              << " ± " << FormatFixed(c.centre_stddev_px.y(), 2) << ") px, radius "
              << FormatFixed(c.radius_px, 2) << " px, residual RMS "
              << FormatFixed(c.residual_rms_px, 3) << " px, "
              << (c.rays_with_rim ? std::to_string(*c.rays_with_rim) + " rays"
                                  : std::to_string(c.iterations.size() - 1) + " iterations")
              << "\n";
  }
  if (centre.images.size() > 1) {
    std::cout << "mean centre (" << FormatFixed(centre.centre_px.x(), 2) << ", "
              << FormatFixed(centre.centre_px.y(), 2) << ") px, spread ("
              << FormatFixed(centre.spread_px.x(), 2) << ", "
              << FormatFixed(centre.spread_px.y(), 2) << ") px over " << centre.images.size()
              << " images\n";
  }
}

void AddCentreCommand(CLI::App& calibrate) {
  struct Args {
    std::vector<std::string> images;
    std::string json;
    std::string rig;
    std::string overlay;
    std::string feature = "rim";
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "centre",
      "Projection centre of omnidirectional images from the circular mirror rim, the inner black "
      "disc, or the thesis' gray-board search (§4.2.3): centre ± 1σ, radius, residual RMS");
  command->alias("center");
  command->add_option("--image", args->images, "omnidirectional image(s)")->required();
  command->add_option("--json", args->json,
                      "write {\"centre\": [u, v], \"radius_px\": r, \"residual_rms_px\": e, ...}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"centre\")");
  command->add_option("--overlay", args->overlay,
                      "write the first image with the circle and its edge points (PNG)");
  command
      ->add_option("--feature", args->feature,
                   "rim (outer mirror boundary), inner-disc (the camera's reflection) or "
                   "gray-board (the thesis' search from a round gray floor board, §4.2.3)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rim", "inner-disc", "gray-board"}));
  command->callback([args] {
    calibration::Rig rig = ReadRig(args->rig);
    const calibration::RimDetectorOptions options =
        args->feature == "rim" ? calibration::RimDetectorOptions{}
                               : calibration::RimDetectorOptions::InnerDisc();
    std::vector<calibration::RigCentreImage> images;
    cv::Mat overlay;
    for (const auto& path : args->images) {
      const cv::Mat image = camera::LoadColorImage(path);
      calibration::RimDetection detection;
      std::vector<calibration::CentreSearchIteration> iterations;
      try {
        if (args->feature == "gray-board") {
          const calibration::CentreSearchResult search = calibration::SearchProjectionCentre(image);
          detection.fit = search.fit;
          detection.edge_points_px = search.boundary;
          iterations = search.iterations;
        } else {
          detection = calibration::DetectRim(image, options);
        }
      } catch (const core::InvalidInput& e) {
        throw core::DataError(path, 0, e.what());
      } catch (const core::InvalidOptions&) {
        throw;
      } catch (const core::Error& e) {
        throw core::DataError(path, 0, e.what());
      }
      images.push_back(CentreImage(path, detection, iterations));
      if (overlay.empty() && !args->overlay.empty()) {
        overlay = calibration::DrawRimOverlay(image, detection);
      }
    }
    rig.centre = calibration::RigCentre::Combine(args->feature, std::move(images));
    PrintCentre(*rig.centre);
    if (!args->overlay.empty()) figures::WritePng(args->overlay, overlay);
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.centre));
  });
}

void AddIntrinsicsCommand(CLI::App& calibrate) {
  struct Args {
    std::vector<std::string> images;
    std::string board = "9x6";
    double square_mm = 30.0;
    std::string json;
    std::string rig;
    std::string overlay;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "intrinsics",
      "Pinhole intrinsics from checkerboard views (Zhang / OpenCV calibrateCamera, k3 fixed): fc, "
      "cc, kc ± 1σ and the reprojection RMS (thesis Table 5.9)");
  command->add_option("--images", args->images, "checkerboard views")->required();
  command->add_option("--board", args->board, "inner corners COLSxROWS")->capture_default_str();
  command->add_option("--square-mm", args->square_mm, "square side (mm); scales extrinsics only")
      ->capture_default_str();
  command->add_option(
      "--json", args->json,
      "write {\"fc\": [fx, fy], \"cc\": [cx, cy], \"kc\": [...], \"rms_px\": e, ...}");
  command->add_option("--rig", args->rig,
                      "merge the result into this rig file (key \"intrinsics\")");
  command->add_option("--overlay", args->overlay, "write the first view with its corners (PNG)");
  command->callback([args] {
    calibration::IntrinsicsOptions options;
    const auto [cols, rows] = ParseTimes(args->board, "calibrate intrinsics: --board",
                                         "COLSxROWS inner corners, e.g. 9x6");
    options.board.columns = cols;
    options.board.rows = rows;
    options.board.square_size_mm = args->square_mm;
    options.Validate();
    calibration::Rig rig = ReadRig(args->rig);
    std::vector<std::vector<cv::Point2f>> corners;
    cv::Size size;
    cv::Mat overlay;
    for (const auto& path : args->images) {
      const cv::Mat image = camera::LoadColorImage(path);
      if (size.area() == 0) size = image.size();
      if (image.size() != size) {
        throw core::DataError(path, 0,
                              "image is " + std::to_string(image.cols) + "x" +
                                  std::to_string(image.rows) + ", the first view is " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height));
      }
      auto found = calibration::DetectCheckerboard(image, options.board);
      if (!found) {
        throw core::DataError(path, 0,
                              "checkerboard with " + args->board + " inner corners not found");
      }
      if (overlay.empty() && !args->overlay.empty()) {
        overlay = image.clone();
        cv::drawChessboardCorners(overlay, cv::Size(cols, rows), *found, true);
      }
      corners.push_back(std::move(*found));
    }
    rig.intrinsics = calibration::RigIntrinsics{
        .result = calibration::CalibrateIntrinsics(corners, size, options), .board = options.board};
    const calibration::IntrinsicsResult& r = rig.intrinsics->result;
    std::cout << "views " << r.views << ", image " << size.width << "x" << size.height << "\n"
              << "fc = [" << FormatFixed(r.fx_px, 2) << ", " << FormatFixed(r.fy_px, 2) << "] ± ["
              << FormatFixed(r.fx_stddev_px, 2) << ", " << FormatFixed(r.fy_stddev_px, 2)
              << "] px (1σ)\n"
              << "cc = [" << FormatFixed(r.cx_px, 2) << ", " << FormatFixed(r.cy_px, 2) << "] ± ["
              << FormatFixed(r.cx_stddev_px, 2) << ", " << FormatFixed(r.cy_stddev_px, 2)
              << "] px (1σ)\n"
              << "kc = [";
    for (int i = 0; i < 5; ++i) std::cout << (i ? ", " : "") << FormatFixed(r.distortion[i], 5);
    std::cout << "]\nreprojection RMS " << FormatFixed(r.rms_px, 4) << " px\n";
    if (!args->overlay.empty()) figures::WritePng(args->overlay, overlay);
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.intrinsics));
  });
}

void AddUnifiedCommand(CLI::App& calibrate) {
  struct Args {
    std::string corners;
    std::string image_size;
    std::string json;
    std::string rig;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "unified",
      "Unified (Mei) omnidirectional model from checkerboard corners by cv::omnidir: K, xi, "
      "distortion, RMS and the views OpenCV kept (a target-based cross-check of the centre)");
  command
      ->add_option("--corners", args->corners,
                   "corner table (CSV with a header: image, u0_opencv, v0_opencv, X_*, Y_*, Z*; "
                   "the format of ../shared/data/omni)")
      ->required();
  command->add_option("--image-size", args->image_size, "image size WIDTHxHEIGHT (px)")->required();
  command->add_option("--json", args->json,
                      "write {\"fc\": [fx, fy], \"cc\": [cx, cy], \"xi\": x, \"kc\": [k1, k2, "
                      "p1, p2], \"rms_px\": e, \"views_used\": [...]}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"unified\")");
  command->callback([args] {
    const auto [width, height] = ParseTimes(args->image_size, "calibrate unified: --image-size",
                                            "WIDTHxHEIGHT, e.g. 1024x768");
    calibration::Rig rig = ReadRig(args->rig);
    std::vector<calibration::UnifiedView> views;
    for (const io::CornerView& c : io::ReadCornersCsv(args->corners)) {
      views.push_back(
          calibration::MakeUnifiedView(c.image, c.board_x, c.board_y, c.board_z, c.u_px, c.v_px));
    }
    rig.unified = calibration::CalibrateUnifiedModel(views, {width, height});
    const calibration::UnifiedModelResult& r = *rig.unified;
    std::cout << "views " << r.used_views.size() << " of " << r.given_views << " kept by OpenCV\n"
              << "fc = [" << FormatFixed(r.fx_px, 2) << ", " << FormatFixed(r.fy_px, 2)
              << "] px, cc = [" << FormatFixed(r.cx_px, 2) << ", " << FormatFixed(r.cy_px, 2)
              << "] px, xi = " << FormatFixed(r.xi, 4) << "\nreprojection RMS "
              << FormatFixed(r.rms_px, 4) << " px\n";
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.unified));
  });
}

void AddDistancePixelCommand(CLI::App& calibrate) {
  struct Args {
    std::string pairs;
    int degree = 4;
    std::string json;
    std::string rig;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "distance-pixel",
      "Least-squares polynomial from LRF distance (m) to image radius (px) (thesis Table 5.5, "
      "Fig. 5.19)");
  command->add_option("--pairs", args->pairs, "CSV: distance_m,pixel per line")->required();
  command->add_option("--degree", args->degree, "polynomial degree")->capture_default_str();
  command->add_option("--json", args->json, "write the coefficients and residuals");
  command->add_option("--rig", args->rig, "merge into this rig file (key \"distance_pixel\")");
  command->callback([args] {
    calibration::Rig rig = ReadRig(args->rig);
    const auto pairs = io::ReadPairsCsv(args->pairs);
    std::vector<double> x, y;
    for (const auto& [a, b] : pairs) {
      x.push_back(a);
      y.push_back(b);
    }
    calibration::PolynomialFit fit;
    try {
      fit = calibration::FitPolynomial(x, y, {.degree = args->degree});
    } catch (const core::InvalidInput& e) {
      throw core::DataError(args->pairs, 0, e.what());
    }
    std::cout << "pixel(d) =";
    for (size_t k = fit.coefficients.size(); k-- > 0;) {
      std::cout << " " << (k + 1 < fit.coefficients.size() ? "+ " : "") << "("
                << FormatFixed(fit.coefficients[k], 4) << " ± "
                << FormatFixed(fit.coefficient_stddev[k], 4) << ")"
                << (k ? "·d^" + std::to_string(k) : "");
    }
    std::cout << "\nresidual RMS " << FormatFixed(fit.residual_rms, 3) << " px, max "
              << FormatFixed(fit.max_abs_residual, 3) << " px over " << pairs.size() << " pairs\n";
    rig.distance_pixel = calibration::DistancePixelFromFit(fit);
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.distance_pixel));
  });
}

}  // namespace

std::string LrfOptionHelp() {
  std::string names;
  for (const std::string& name : sensors::LrfSpec::KnownNames()) {
    names += (names.empty() ? "" : ", ") + name;
  }
  return "the LRF that took the scans (" + names +
         "): each break point moved back by half its beam divergence, where a first-echo LRF "
         "reads the near surface (default: none, the midpoint of the jump's beams)";
}

calibration::AngleMatch AnglePairsFromScansAndImages(std::span<const std::string> scan_paths,
                                                     std::span<const std::string> image_paths,
                                                     const Eigen::Vector2d& centre,
                                                     double min_radius_px, double max_radius_px,
                                                     const std::string& lrf) {
  if (scan_paths.size() != image_paths.size()) {
    throw core::InvalidInput(std::to_string(scan_paths.size()) + " scans but " +
                             std::to_string(image_paths.size()) +
                             " images: give one image per scan, in the same order");
  }
  const calibration::ScanCornerOptions corners =
      lrf.empty() ? calibration::ScanCornerOptions{}
                  : pipelines::CornerOptionsFor(sensors::LrfSpec::ByName(lrf));
  const pipelines::RigCalibrationOptions chain;
  const camera::PanoramaOptions panorama{.centre_px = centre,
                                         .min_radius_px = min_radius_px,
                                         .max_radius_px = max_radius_px,
                                         .width_px = chain.panorama_width_px};
  std::vector<calibration::AngleFeatures> features;
  for (size_t k = 0; k < scan_paths.size(); ++k) {
    const io::CarmenLog log = io::ReadLaserLog(scan_paths[k]);
    if (log.scans.empty()) throw core::DataError(scan_paths[k], 0, "no laser scan in the log");
    features.push_back(pipelines::FindRotationFeatures(camera::LoadColorImage(image_paths[k]),
                                                       log.scans.front().scan, panorama, corners)
                           .features);
    std::cout << image_paths[k] << ": " << features.back().lrf_degrees.size() << " LRF corners, "
              << features.back().camera_degrees.size() << " vertical lines\n";
  }
  try {
    return calibration::MatchAngles(features, chain.angle_match);
  } catch (const core::InvalidInput& e) {
    const std::string poses = scan_paths.size() > 1
                                  ? " (pooled over " + std::to_string(scan_paths.size()) + " poses)"
                                  : std::string();
    throw core::DataError(image_paths.empty() ? std::string("--scan") : image_paths.front(), 0,
                          e.what() + poses);
  }
}

namespace {

void AddRotationCommand(CLI::App& calibrate) {
  struct Args {
    std::string pairs;
    std::vector<std::string> scans;
    std::vector<std::string> images;
    std::string lrf;
    std::vector<double> centre;
    double min_radius_px = 65.0;
    double max_radius_px = 375.0;
    std::string json;
    std::string rig;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "rotation",
      "LRF ↔ camera rotation offset from matched feature azimuths, given as pairs or found in a "
      "scan and an image (thesis Table 5.6): circular mean of LRF − camera ± its standard error");
  CLI::Option* pairs_option =
      command->add_option("--pairs", args->pairs, "CSV: lrf_degrees,camera_degrees per line");
  CLI::Option* scan_option = command->add_option(
      "--scan", args->scans,
      "CARMEN log whose first scan is matched with --image (LRF break and angular points vs the "
      "image's vertical lines, paired automatically); repeat with --image for more rig poses, "
      "pooled");
  command->add_option("--image", args->images,
                      "omnidirectional image taken with --scan (one per --scan, in order)");
  command->add_option("--lrf", args->lrf, LrfOptionHelp())
      ->check(CLI::IsMember(sensors::LrfSpec::KnownNames()));
  command
      ->add_option("--centre", args->centre,
                   "projection centre U V (px; default: the rig file's \"centre\")")
      ->expected(2);
  command->add_option("--min-radius", args->min_radius_px, "panorama inner radius (px)")
      ->capture_default_str();
  command->add_option("--max-radius", args->max_radius_px, "panorama outer radius (px)")
      ->capture_default_str();
  pairs_option->excludes(scan_option);
  command->add_option("--json", args->json, "write the offset and per-pair differences");
  command->add_option("--rig", args->rig, "merge into this rig file (key \"rotation\")");
  command->callback([args] {
    calibration::Rig rig = ReadRig(args->rig);
    std::vector<calibration::AnglePair> pairs;
    if (!args->pairs.empty()) {
      for (const auto& [a, b] : io::ReadPairsCsv(args->pairs)) pairs.push_back({a, b});
    } else if (!args->scans.empty() && !args->images.empty()) {
      const Eigen::Vector2d centre = CentreFrom(args->centre, rig, "calibrate rotation: --scan");
      pairs = AnglePairsFromScansAndImages(args->scans, args->images, centre, args->min_radius_px,
                                           args->max_radius_px, args->lrf)
                  .pairs;
    } else {
      throw core::InvalidInput("calibrate rotation: give --pairs CSV, or --scan LOG and --image F");
    }
    const calibration::RotationOffset r = calibration::FitRotationOffset(pairs);
    std::cout << "differences (LRF − camera):";
    for (double d : r.differences_degrees) std::cout << " " << FormatFixed(d, 2);
    std::cout << " deg\noffset " << FormatFixed(r.offset_degrees, 3) << " ± "
              << FormatFixed(r.standard_error_degrees, 3)
              << " deg (circular mean ± standard error; "
              << "spread " << FormatFixed(r.stddev_degrees, 3) << " deg)\n";
    rig.rotation = calibration::RotationFromFit(r);
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.rotation));
  });
}

void AddMirrorCommand(CLI::App& calibrate) {
  struct Args {
    std::string image;
    double px_per_mm = 0.0;
    std::vector<int> region;
    std::string json;
    std::string rig;
    std::string overlay;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "mirror",
      "Hyperbolic mirror a, b, c (mm) from a side photograph of the mirror: Canny edges and an "
      "SVD hyperbola fit (thesis §4.3.2, Eq. 5.7)");
  command->add_option("--image", args->image, "side photograph, mirror axis vertical")->required();
  command->add_option("--px-per-mm", args->px_per_mm, "scale of the photograph at the mirror")
      ->required()
      ->check(Positive());
  command->add_option("--region", args->region, "the mirror's region: X Y WIDTH HEIGHT (px)")
      ->expected(4);
  command->add_option("--json", args->json,
                      "write {\"a_mm\", \"b_mm\", \"c_mm\", \"conic\", \"residual_rms_px\", ...}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"mirror\")");
  command->add_option("--overlay", args->overlay, "write the edges and the fitted curve (PNG)");
  command->callback([args] {
    calibration::Rig rig = ReadRig(args->rig);
    const cv::Mat image = camera::LoadColorImage(args->image);
    calibration::MirrorFitOptions options{.px_per_mm = args->px_per_mm};
    if (!args->region.empty()) {
      options.region = cv::Rect(args->region[0], args->region[1], args->region[2], args->region[3]);
    }
    calibration::MirrorFit fit;
    try {
      fit = calibration::FitMirrorProfile(image, options);
    } catch (const core::InvalidOptions&) {
      throw;
    } catch (const core::Error& e) {
      throw core::DataError(args->image, 0, e.what());
    }
    std::cout << args->image << ": a = " << FormatFixed(fit.a_mm, 3)
              << " mm, b = " << FormatFixed(fit.b_mm, 3) << " mm, c = " << FormatFixed(fit.c_mm, 3)
              << " mm (" << fit.edge_points_px.size() << " edge points, Sampson RMS "
              << FormatFixed(fit.hyperbola.residual_rms, 3) << " px"
              << (fit.hyperbola.constrained ? ", hyperbola constraint active" : "") << ")\n";
    rig.mirror = calibration::MirrorFromFit(fit, args->px_per_mm, args->image);
    if (!args->overlay.empty()) {
      figures::WritePng(args->overlay, calibration::DrawMirrorOverlay(image, fit));
    }
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.mirror));
  });
}

void AddHorizonCommand(CLI::App& calibrate) {
  struct Args {
    std::string image;
    std::vector<double> centre;
    calibration::BandEdgeOptions edge;
    int azimuths = 720;
    std::string json;
    std::string rig;
    std::string overlay;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "horizon",
      "HPVCL radius: the image radius of points at the mirror viewpoint's height, from a "
      "dark-to-bright band edge at that height (the thesis' gray board, Fig. 5.15-5.16) measured "
      "along rays about the projection centre: median (Pixel_Radius), mean and max |difference| "
      "and the error pixel (Eq. 5.3-5.4)");
  command->add_option("--image", args->image, "omnidirectional image with the band edge")
      ->required();
  command
      ->add_option("--centre", args->centre,
                   "projection centre U V (px; default: the rig file's \"centre\")")
      ->expected(2);
  command
      ->add_option("--expected-radius", args->edge.expected_radius_px,
                   "where to look for the edge (px)")
      ->capture_default_str();
  command->add_option("--window", args->edge.window_px, "search ± this about it (px)")
      ->check(Positive())
      ->capture_default_str();
  command->add_option("--azimuths", args->azimuths, "rays, evenly spaced from azimuth 0")
      ->capture_default_str()
      ->check(Positive());
  command->add_option("--json", args->json,
                      "write {\"radius_px\": r, \"mean_abs_difference_px\": d, ...}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"horizon\")");
  command->add_option("--overlay", args->overlay,
                      "write the image with the edge points and the median circle (PNG)");
  command->callback([args] {
    args->edge.Validate();
    calibration::Rig rig = ReadRig(args->rig);
    const Eigen::Vector2d centre = CentreFrom(args->centre, rig, "calibrate horizon");
    const cv::Mat image = camera::LoadColorImage(args->image);
    calibration::HorizonRadius h;
    try {
      h = calibration::MeasureHorizonRadius(image, centre, args->azimuths, args->edge);
    } catch (const core::InvalidInput& e) {
      throw core::DataError(args->image, 0, e.what());
    }
    rig.horizon = calibration::HorizonFromMeasurement(h, args->image, centre);
    std::cout << args->image << ": HPVCL radius " << FormatFixed(h.radius_px, 3)
              << " px (median of " << h.radii_px.size() << " of " << h.azimuths
              << " rays), mean |difference| " << FormatFixed(h.mean_abs_difference_px, 3)
              << " px, max " << FormatFixed(h.max_abs_difference_px, 3) << " px, error pixel "
              << FormatFixed(h.error_percent, 4) << " %\n";
    if (!args->overlay.empty()) {
      cv::Mat overlay = image.clone();
      const auto at = [&](double azimuth, double r) {
        return cv::Point(static_cast<int>(std::lround(centre.x() + r * std::cos(azimuth))),
                         static_cast<int>(std::lround(centre.y() + r * std::sin(azimuth))));
      };
      cv::circle(overlay, at(0.0, 0.0), static_cast<int>(std::lround(h.radius_px)),
                 cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
      for (size_t k = 0; k < h.radii_px.size(); ++k) {
        cv::drawMarker(overlay, at(h.azimuths_radians[k], h.radii_px[k]), cv::Scalar(0, 255, 0),
                       cv::MARKER_SQUARE, 2);
      }
      figures::WritePng(args->overlay, overlay);
    }
    WriteOutputs(args->json, args->rig, rig, calibration::ToJson(*rig.horizon));
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate an LRF + omnidirectional-camera rig, one step at a time");
  calibrate->require_subcommand(1);
  AddCentreCommand(*calibrate);
  AddMirrorCommand(*calibrate);
  AddIntrinsicsCommand(*calibrate);
  AddUnifiedCommand(*calibrate);
  AddDistancePixelCommand(*calibrate);
  AddRotationCommand(*calibrate);
  AddHorizonCommand(*calibrate);
  AddCalibrateRigCommand(*calibrate);
  AddCalibrateCheckCommand(*calibrate);
  AddCalibrateFormatCommands(*calibrate);
}

}  // namespace omnilrf::experiments::cli
