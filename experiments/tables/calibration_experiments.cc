// Rig calibration from the thesis' own numbers and from real public images (thesis §5.2.2 III,
// §5.5.1): Table 5.5 + Fig. 5.19 (quartic distance → pixel, refitted to the thesis' 20 pairs),
// Table 5.6 (LRF ↔ camera rotation offset recomputed from its four angle pairs), the projection
// centre of real catadioptric images (outer mirror rim and inner black disc) and pinhole
// intrinsics of real checkerboard views beside the Bouguet toolbox's result (Table 5.9's tool).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/intrinsics.h"
#include "calibration/polynomial_fit.h"
#include "calibration/rim_detector.h"
#include "calibration/rotation_offset.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_io.h"
#include "models/camera/pinhole_camera.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

// Thesis Table 5.5 (= Table A.1): LRF distance (m) and image radius from the projection centre
// (px), in the thesis' printed order (left half, then right half).
constexpr double kTable55Distance[20] = {2.48, 3.12, 3.93, 4.09,  4.70,  5.23, 5.66,
                                         5.63, 6.40, 6.89, 7.21,  7.70,  8.11, 8.50,
                                         8.91, 9.43, 9.71, 10.23, 10.32, 10.46};
constexpr double kTable55Pixel[20] = {208, 223, 226, 236, 241, 244, 250, 255, 259, 263,
                                      263, 261, 268, 268, 272, 271, 272, 271, 270, 272};
// The thesis' printed quartic (§5.2.2 III, Fig. 5.19), ascending powers.
constexpr double kThesisQuartic[5] = {160.0462, 22.4902, -1.0363, -0.0245, 0.0015};

// Thesis Table 5.6: feature azimuths and the printed differences (mean printed as 4.75°).
constexpr double kTable56Lrf[4] = {158.0, 117.5, 25.5, 14.5};
constexpr double kTable56Camera[4] = {156.5, 113.0, 19.0, 9.0};
constexpr double kTable56PrintedDifference[4] = {2.5, 4.5, 6.5, 5.5};
constexpr double kTable56PrintedMean = 4.75;

using io::FormatFixed;

io::ResultTable RunTable55(const RunContext& context) {
  const std::vector<double> x(std::begin(kTable55Distance), std::end(kTable55Distance));
  const std::vector<double> y(std::begin(kTable55Pixel), std::end(kTable55Pixel));
  const calibration::PolynomialFit fit = calibration::FitPolynomial(x, y, {.degree = 4});
  io::ResultTable r;
  r.table.columns = {"term", "fitted to the thesis' 20 pairs", "1 sigma", "thesis published",
                     "difference (fitted - published)"};
  const char* names[5] = {"x^0", "x^1", "x^2", "x^3", "x^4"};
  for (int k = 4; k >= 0; --k) {
    r.table.AddRow({std::string(names[k]), fit.coefficients[k], fit.coefficient_stddev[k],
                    kThesisQuartic[k], fit.coefficients[k] - kThesisQuartic[k]});
  }
  // Residuals of both curves over the pairs.
  double thesis_sq = 0.0, max_curve_gap = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = calibration::EvaluatePolynomial(kThesisQuartic, x[i]);
    thesis_sq += (y[i] - t) * (y[i] - t);
    max_curve_gap = std::max(max_curve_gap, std::abs(t - fit.Evaluate(x[i])));
  }
  const double thesis_rms = std::sqrt(thesis_sq / static_cast<double>(x.size()));
  r.table.AddRow({std::string("residual RMS (px)"), fit.residual_rms, io::Cell{}, thesis_rms,
                  fit.residual_rms - thesis_rms});
  r.thesis = io::Table{};
  r.thesis->columns = {"distance (m)", "pixel from projection centre (px)"};
  for (size_t i = 0; i < x.size(); ++i) r.thesis->AddRow({x[i], y[i]});
  r.thesis_source = "thesis Table 5.5 / Table A.1 and the quartic printed under Fig. 5.19";
  // Where the fitted curve stops rising (a real mirror's radius grows with distance).
  double turn = 0.0;
  for (double d = 2.48; d <= 10.46; d += 0.01) {
    if (fit.Evaluate(d + 0.01) < fit.Evaluate(d)) {
      turn = d;
      break;
    }
  }
  r.notes = {
      "Least-squares quartic (column-pivoted QR on the Vandermonde matrix, metres and pixels as "
      "printed) fitted to the 20 pairs of Table 5.5. The coefficients agree with the published "
      "y = 0.0015x^4 - 0.0245x^3 - 1.0363x^2 + 22.4902x + 160.0462 to the printed 4 decimals; "
      "the largest gap between the two curves over the pairs is " +
          FormatFixed(max_curve_gap, 4) + " px, so the thesis' curve is reproduced from its data.",
      "The fit is poorly conditioned: the 1-sigma of each coefficient (from sigma^2 (A^T A)^-1, "
      "sigma = residual scatter) exceeds the coefficient itself for x^2..x^4; the curve is "
      "determined, its individual coefficients are not. Residual RMS " +
          FormatFixed(fit.residual_rms, 2) + " px, max " + FormatFixed(fit.max_abs_residual, 2) +
          " px (the pixels are integers and the suitcase corner was picked by hand).",
      "Thesis discrepancies: the text calls the quartic a \"Quadratic function\"; the 8th pair "
      "(5.63 m, 255 px) lies at a shorter distance than the 7th (5.66 m, 250 px) but further "
      "out in the image, against the monotone mirror geometry (probably a typo, e.g. 5.93 m); "
      "the fitted curve stops rising at " +
          (turn > 0.0 ? FormatFixed(turn, 2) + " m" : std::string("no point")) +
          " inside the data range, so it cannot be inverted there; Fig. 5.18 places the LRF at "
          "60 cm for this experiment while the rig of §1 and Table 5.10 has it at 90 cm.",
      "Fig. 5.19 (table-5.5-fig-5.19.png) is written by this experiment: the 20 pairs, our fit and "
      "the published curve."};
  r.config = {{"degree", 4}, {"pairs", x.size()}};
  // Fig. 5.19.
  figures::PlotSeries points{.label = "Table 5.5 pairs",
                             .style = figures::PlotSeries::Style::kMarkers};
  points.x = x;
  points.y = y;
  figures::PlotSeries ours{.label = "quartic fitted here"};
  figures::PlotSeries theirs{.label = "thesis' printed quartic"};
  for (double d = 2.3; d <= 10.7; d += 0.05) {
    ours.x.push_back(d);
    ours.y.push_back(fit.Evaluate(d));
    theirs.x.push_back(d);
    theirs.y.push_back(calibration::EvaluatePolynomial(kThesisQuartic, d));
  }
  const std::string figure = "table-5.5-fig-5.19.png";
  figures::WritePlotPng(
      (fs::path(context.out_dir) / figure).string(),
      figures::PlotSpec{.title = "Fig. 5.19: distance to pixel, quartic least squares",
                        .x_label = "LRF distance (m)",
                        .y_label = "radius from the projection centre (px)",
                        .series = {points, ours, theirs}});
  r.figures = {figure};
  r.figure_captions = {
      "Fig. 5.19 — the thesis' 20 distance/pixel pairs, the quartic fitted to "
      "them here and the thesis' printed quartic (they coincide)"};
  return r;
}

io::ResultTable RunTable56(const RunContext&) {
  std::vector<calibration::AnglePair> pairs;
  for (int i = 0; i < 4; ++i) pairs.push_back({kTable56Lrf[i], kTable56Camera[i]});
  const calibration::RotationOffset offset = calibration::FitRotationOffset(pairs);
  io::ResultTable r;
  r.table.columns = {"feature",
                     "LRF angle (deg)",
                     "camera angle (deg)",
                     "difference from the pair (deg)",
                     "thesis printed difference (deg)",
                     "printed - computed (deg)"};
  for (int i = 0; i < 4; ++i) {
    r.table.AddRow({std::string("feature ") + std::to_string(i + 1), kTable56Lrf[i],
                    kTable56Camera[i], offset.differences_degrees[i], kTable56PrintedDifference[i],
                    kTable56PrintedDifference[i] - offset.differences_degrees[i]});
  }
  double printed_mean = 0.0;
  for (double d : kTable56PrintedDifference) printed_mean += d / 4.0;
  r.table.AddRow({std::string("mean (arithmetic)"), io::Cell{}, io::Cell{},
                  offset.arithmetic_mean_degrees, kTable56PrintedMean,
                  kTable56PrintedMean - offset.arithmetic_mean_degrees});
  r.table.AddRow({std::string("offset (circular mean)"), io::Cell{}, io::Cell{},
                  offset.offset_degrees, kTable56PrintedMean,
                  kTable56PrintedMean - offset.offset_degrees});
  r.table.AddRow({std::string("standard error of the offset"), io::Cell{}, io::Cell{},
                  offset.standard_error_degrees, io::Cell{}, io::Cell{}});
  r.thesis = io::Table{};
  r.thesis->columns = {"item", "angle 1 (deg)", "angle 2 (deg)", "angle 3 (deg)", "angle 4 (deg)"};
  r.thesis->AddRow({std::string("LRF"), 158.0, 117.5, 25.5, 14.5});
  r.thesis->AddRow({std::string("omnidirectional camera"), 156.5, 113.0, 19.0, 9.0});
  r.thesis->AddRow({std::string("difference (printed mean 4.75)"), 2.5, 4.5, 6.5, 5.5});
  r.thesis_source = "thesis Table 5.6";
  r.notes = {
      "The offset is computed from the thesis' angle pairs (LRF minus camera), not copied from its "
      "difference column: differences 1.5, 4.5, 6.5, 5.5 deg, arithmetic mean 4.5 deg, circular "
      "mean " +
          FormatFixed(offset.offset_degrees, 4) + " deg ± " +
          FormatFixed(offset.standard_error_degrees, 2) + " deg (standard error, circular std " +
          FormatFixed(offset.stddev_degrees, 2) + " deg, n = 4).",
      "Thesis discrepancy: the first printed difference is 2.5 deg, but its pair gives "
      "158.0 - 156.5 = 1.5 deg. The printed mean 4.75 deg is exactly the mean of the printed "
      "column (2.5 + 4.5 + 6.5 + 5.5) / 4 = " +
          FormatFixed(printed_mean, 2) +
          " deg; from the pairs the mean is 4.5 deg. Either the difference or one angle of the "
          "first pair is mistyped; the 0.25 deg gap is a quarter of the standard error, so the "
          "offset is 4.5 ± 0.9 deg either way.",
      "The simulated rig keeps the thesis' 4.75 deg as its true offset (DESIGN.md); this table "
      "only concerns the thesis' own numbers."};
  r.config = {{"pairs", 4}, {"difference", "LRF - camera"}};
  return r;
}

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
        if ((disc.fit.circle.center_px - rim.fit.circle.center_px).norm() <= 20.0) {
          disc_u = disc.fit.circle.center_px.x();
          disc_v = disc.fit.circle.center_px.y();
          disc_r = disc.fit.circle.radius_px;
        } else {
          disc_u = std::string("not found (not concentric)");
        }
      } catch (const core::Error&) {
        disc_u = std::string("not found");
      }
      const auto& c = rim.fit.circle;
      const double distance = (c.center_px - s.reference).norm();
      worst = std::max(worst, distance);
      centres.push_back(c.center_px);
      r.table.AddRow({s.name, fs::path(file).filename().string(), c.center_px.x(), c.center_px.y(),
                      rim.fit.center_stddev_px.x(), rim.fit.center_stddev_px.y(), c.radius_px,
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

Experiment Table55() {
  return {"table-5.5",
          "Distance to pixel: quartic refitted to the thesis' 20 pairs (and Fig. 5.19)",
          RunTable55};
}

Experiment Table56() {
  return {"table-5.6", "LRF to camera rotation offset from the thesis' four angle pairs",
          RunTable56};
}

Experiment RealOmniCentre() {
  return {"real-omni-centre",
          "Projection centre of real catadioptric images: outer mirror rim and inner disc",
          RunRealOmniCentre};
}

Experiment RealIntrinsics() {
  return {"real-intrinsics",
          "Pinhole intrinsics of real checkerboard views vs the Bouguet toolbox (Table 5.9's tool)",
          RunRealIntrinsics};
}

}  // namespace omnilrf::experiments::tables
