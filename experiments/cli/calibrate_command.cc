// `omnilrf calibrate center|mirror|intrinsics|unified|distance-pixel|rotation`: calibrate a new LRF
// + omnidirectional-camera rig (thesis §4.2, §5.2.2, §5.5.1). Each subcommand prints its result
// with its uncertainty, writes it as JSON (--json OUT), merges it into a rig file (--rig FILE, one
// JSON object with one key per calibration step) and, where there is an image, writes an overlay
// PNG for a person to check. Every output is written atomically and only after the whole
// computation succeeded, so a failure never damages an existing rig file.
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
#include "calibration/intrinsics.h"
#include "calibration/mirror_fit.h"
#include "calibration/polynomial_fit.h"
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
#include "experiments/io/rig_file.h"
#include "models/camera/image_io.h"
#include "models/camera/image_ops.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {
namespace {

using io::FormatFixed;

// Writes --json and --rig outputs; `key` names the step in the rig file.
void WriteOutputs(const std::string& json_path, const std::string& rig_path, nlohmann::json rig,
                  const std::string& key, const nlohmann::json& value) {
  if (!json_path.empty()) io::WriteFileAtomically(json_path, value.dump(2) + "\n");
  if (!rig_path.empty()) {
    rig[key] = value;
    io::WriteFileAtomically(rig_path, rig.dump(2) + "\n");
  }
}

// "AxB" (or "AXB") as two positive integers; throws core::InvalidOptions naming `what` and the
// expected form.
std::pair<int, int> ParseTimes(const std::string& text, const std::string& what,
                               const std::string& expected) {
  int a = 0, b = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> a >> x >> b) || (x != 'x' && x != 'X') || !in.eof() || a <= 0 || b <= 0) {
    throw core::InvalidOptions(what + " \"" + text + "\"; expected " + expected);
  }
  return {a, b};
}

nlohmann::json CircleJson(const calibration::CircleFitResult& fit) {
  return {{"centre", {fit.circle.center_px.x(), fit.circle.center_px.y()}},
          {"centre_stddev_px", {fit.center_stddev_px.x(), fit.center_stddev_px.y()}},
          {"radius_px", fit.circle.radius_px},
          {"radius_stddev_px", fit.radius_stddev_px},
          {"residual_rms_px", fit.residual_rms_px},
          {"points", fit.residuals_px.size()}};
}

void AddCenterCommand(CLI::App& calibrate) {
  struct Args {
    std::vector<std::string> images;
    std::string json;
    std::string rig;
    std::string overlay;
    std::string feature = "rim";
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "center",
      "Projection centre of omnidirectional images from the circular mirror rim, the inner black "
      "disc, or the thesis' gray-board search (§4.2.3): centre ± 1σ, radius, residual RMS");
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
    nlohmann::json rig = io::ReadRigFile(args->rig);
    const calibration::RimDetectorOptions options =
        args->feature == "rim" ? calibration::RimDetectorOptions{}
                               : calibration::RimDetectorOptions::InnerDisc();
    nlohmann::json per_image = nlohmann::json::array();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double radius_sum = 0.0, rms_sq_sum = 0.0;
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
      const auto& fit = detection.fit;
      std::cout << path << ": centre (" << FormatFixed(fit.circle.center_px.x(), 2) << " ± "
                << FormatFixed(fit.center_stddev_px.x(), 2) << ", "
                << FormatFixed(fit.circle.center_px.y(), 2) << " ± "
                << FormatFixed(fit.center_stddev_px.y(), 2) << ") px, radius "
                << FormatFixed(fit.circle.radius_px, 2) << " px, residual RMS "
                << FormatFixed(fit.residual_rms_px, 3) << " px, "
                << (iterations.empty() ? std::to_string(detection.rays_with_rim) + " rays"
                                       : std::to_string(iterations.size() - 1) + " iterations")
                << "\n";
      nlohmann::json entry = CircleJson(fit);
      entry["image"] = path;
      if (iterations.empty()) {
        entry["rays_with_rim"] = detection.rays_with_rim;
      } else {
        nlohmann::json steps = nlohmann::json::array();
        for (const auto& it : iterations) steps.push_back({it.center_px.x(), it.center_px.y()});
        entry["iterations"] = steps;
      }
      per_image.push_back(entry);
      sum += fit.circle.center_px;
      radius_sum += fit.circle.radius_px;
      rms_sq_sum += fit.residual_rms_px * fit.residual_rms_px;
      if (overlay.empty() && !args->overlay.empty()) {
        overlay = calibration::DrawRimOverlay(image, detection);
      }
    }
    nlohmann::json result;
    const double n = static_cast<double>(per_image.size());
    if (per_image.size() == 1) {
      result = per_image.front();
    } else {
      const Eigen::Vector2d mean = sum / n;
      double var_x = 0.0, var_y = 0.0;
      for (const auto& e : per_image) {
        var_x += std::pow(e["centre"][0].get<double>() - mean.x(), 2);
        var_y += std::pow(e["centre"][1].get<double>() - mean.y(), 2);
      }
      result = {{"centre", {mean.x(), mean.y()}},
                {"centre_spread_px", {std::sqrt(var_x / n), std::sqrt(var_y / n)}},
                {"radius_px", radius_sum / n},
                {"residual_rms_px", std::sqrt(rms_sq_sum / n)},
                {"images", per_image}};
      std::cout << "mean centre (" << FormatFixed(mean.x(), 2) << ", " << FormatFixed(mean.y(), 2)
                << ") px, spread (" << FormatFixed(std::sqrt(var_x / n), 2) << ", "
                << FormatFixed(std::sqrt(var_y / n), 2) << ") px over " << per_image.size()
                << " images\n";
    }
    result["feature"] = args->feature;
    if (!args->overlay.empty()) figures::WritePng(args->overlay, overlay);
    WriteOutputs(args->json, args->rig, std::move(rig), "centre", result);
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
    nlohmann::json rig = io::ReadRigFile(args->rig);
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
    const calibration::IntrinsicsResult r =
        calibration::CalibrateIntrinsics(corners, size, options);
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
    const nlohmann::json result = {
        {"fc", {r.fx_px, r.fy_px}},
        {"fc_stddev", {r.fx_stddev_px, r.fy_stddev_px}},
        {"cc", {r.cx_px, r.cy_px}},
        {"cc_stddev", {r.cx_stddev_px, r.cy_stddev_px}},
        {"kc", r.distortion},
        {"kc_stddev", r.distortion_stddev},
        {"alpha_c", 0.0},
        {"rms_px", r.rms_px},
        {"per_view_rms_px", r.per_view_rms_px},
        {"image_size", {size.width, size.height}},
        {"board", {{"columns", cols}, {"rows", rows}, {"square_mm", args->square_mm}}},
        {"views", r.views}};
    if (!args->overlay.empty()) figures::WritePng(args->overlay, overlay);
    WriteOutputs(args->json, args->rig, std::move(rig), "intrinsics", result);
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
    nlohmann::json rig = io::ReadRigFile(args->rig);
    std::vector<calibration::UnifiedView> views;
    for (const io::CornerView& c : io::ReadCornersCsv(args->corners)) {
      views.push_back(
          calibration::MakeUnifiedView(c.image, c.board_x, c.board_y, c.board_z, c.u_px, c.v_px));
    }
    const calibration::UnifiedModelResult r =
        calibration::CalibrateUnifiedModel(views, {width, height});
    std::cout << "views " << r.used_views.size() << " of " << r.given_views << " kept by OpenCV\n"
              << "fc = [" << FormatFixed(r.fx_px, 2) << ", " << FormatFixed(r.fy_px, 2)
              << "] px, cc = [" << FormatFixed(r.cx_px, 2) << ", " << FormatFixed(r.cy_px, 2)
              << "] px, xi = " << FormatFixed(r.xi, 4) << "\nreprojection RMS "
              << FormatFixed(r.rms_px, 4) << " px\n";
    const nlohmann::json result = {{"fc", {r.fx_px, r.fy_px}},
                                   {"cc", {r.cx_px, r.cy_px}},
                                   {"skew", r.skew},
                                   {"xi", r.xi},
                                   {"kc", r.distortion},
                                   {"rms_px", r.rms_px},
                                   {"image_size", {width, height}},
                                   {"views_given", r.given_views},
                                   {"views_used", r.used_views}};
    WriteOutputs(args->json, args->rig, std::move(rig), "unified", result);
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
    nlohmann::json rig = io::ReadRigFile(args->rig);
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
    const nlohmann::json result = {{"degree", args->degree},
                                   {"coefficients_ascending", fit.coefficients},
                                   {"coefficient_stddev", fit.coefficient_stddev},
                                   {"residual_rms_px", fit.residual_rms},
                                   {"max_abs_residual_px", fit.max_abs_residual},
                                   {"pairs", pairs.size()}};
    WriteOutputs(args->json, args->rig, std::move(rig), "distance_pixel", result);
  });
}

void AddRotationCommand(CLI::App& calibrate) {
  struct Args {
    std::string pairs;
    std::string scan;
    std::string image;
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
      "--scan", args->scan,
      "CARMEN log whose first scan is matched with --image (LRF break and angular points vs the "
      "image's vertical lines, paired automatically)");
  command->add_option("--image", args->image, "omnidirectional image taken with --scan");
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
    nlohmann::json rig = io::ReadRigFile(args->rig);
    std::vector<calibration::AnglePair> pairs;
    if (!args->pairs.empty()) {
      for (const auto& [a, b] : io::ReadPairsCsv(args->pairs)) pairs.push_back({a, b});
    } else if (!args->scan.empty() && !args->image.empty()) {
      Eigen::Vector2d centre;
      if (args->centre.size() == 2) {
        centre = {args->centre[0], args->centre[1]};
      } else if (rig.contains("centre")) {
        centre = {rig["centre"]["centre"][0].get<double>(),
                  rig["centre"]["centre"][1].get<double>()};
      } else {
        throw core::InvalidInput(
            "calibrate rotation: --scan needs the projection centre (--centre U V, or a --rig "
            "file with \"centre\" from `calibrate center`)");
      }
      const io::CarmenLog log = io::ReadCarmenLog(args->scan);
      if (log.scans.empty()) throw core::DataError(args->scan, 0, "no laser scan in the log");
      const cv::Mat image = camera::LoadColorImage(args->image);
      const camera::PanoramaOptions panorama{.center_px = centre,
                                             .min_radius_px = args->min_radius_px,
                                             .max_radius_px = args->max_radius_px};
      calibration::AngleFeatures features;
      features.lrf_degrees = calibration::ScanCornerDegrees(log.scans.front().scan);
      for (const auto& line : camera::DetectVerticalLines(camera::UnwrapPanorama(image, panorama),
                                                          panorama, {.min_length_fraction = 0.08})
                                  .lines) {
        features.camera_degrees.push_back(line.azimuth_degrees);
      }
      std::cout << features.lrf_degrees.size() << " LRF corners, " << features.camera_degrees.size()
                << " vertical lines\n";
      try {
        pairs = calibration::MatchAngles(std::span(&features, 1)).pairs;
      } catch (const core::InvalidInput& e) {
        throw core::DataError(args->image, 0, e.what());
      }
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
    const nlohmann::json result = {{"offset_degrees", r.offset_degrees},
                                   {"standard_error_degrees", r.standard_error_degrees},
                                   {"stddev_degrees", r.stddev_degrees},
                                   {"arithmetic_mean_degrees", r.arithmetic_mean_degrees},
                                   {"differences_degrees", r.differences_degrees},
                                   {"pairs", pairs.size()}};
    WriteOutputs(args->json, args->rig, std::move(rig), "rotation", result);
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
      ->check(CLI::PositiveNumber);
  command->add_option("--region", args->region, "the mirror's region: X Y WIDTH HEIGHT (px)")
      ->expected(4);
  command->add_option("--json", args->json,
                      "write {\"a_mm\", \"b_mm\", \"c_mm\", \"conic\", \"residual_rms_px\", ...}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"mirror\")");
  command->add_option("--overlay", args->overlay, "write the edges and the fitted curve (PNG)");
  command->callback([args] {
    nlohmann::json rig = io::ReadRigFile(args->rig);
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
    const nlohmann::json result = {
        {"a_mm", fit.a_mm},
        {"b_mm", fit.b_mm},
        {"c_mm", fit.c_mm},
        {"conic", fit.hyperbola.conic},
        {"centre_px", {fit.hyperbola.center.x(), fit.hyperbola.center.y()}},
        {"residual_rms_px", fit.hyperbola.residual_rms},
        {"edge_points", fit.edge_points_px.size()},
        {"px_per_mm", args->px_per_mm},
        {"image", args->image}};
    if (!args->overlay.empty())
      figures::WritePng(args->overlay, calibration::DrawMirrorOverlay(image, fit));
    WriteOutputs(args->json, args->rig, std::move(rig), "mirror", result);
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate an LRF + omnidirectional-camera rig, one step at a time");
  calibrate->require_subcommand(1);
  AddCenterCommand(*calibrate);
  AddMirrorCommand(*calibrate);
  AddIntrinsicsCommand(*calibrate);
  AddUnifiedCommand(*calibrate);
  AddDistancePixelCommand(*calibrate);
  AddRotationCommand(*calibrate);
}

}  // namespace omnilrf::experiments::cli
