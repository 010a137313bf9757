// rig-sim: the camera fit of `omnilrf calibrate rig` (calibration/central_calibration.h) on a rig
// whose truth is known — the thesis' simulated hyperbolic camera (camera::HyperbolicCamera:
// centre (530, 394), a single viewpoint, so exactly the unified model without distortion) looking
// at a 9x6 board of 40 mm squares, each corner projected through the mirror and moved by Gaussian
// noise. Per seeded trial and model: the RMS, the principal point's error and whether it lies
// within 3σ of the truth (the claim of the reported σ); per session and model the summary. The
// start knows nothing: the image centre and the parabolic sweep. The corners are projected, not
// rendered and detected (the renderer draws no checkerboard), so detection error is only in the
// noise.
//
// The session is the one a user shoots, measured on the real VMR set (real-omni-models): its
// boards are 165–340 mm from the viewpoint, a board diagonal of 234 mm, so a board subtends
// 40–80°; they spread over every azimuth and the whole annulus, each covering 150–200 px of image
// radius, and are held at a slant to the line of sight. Here: board centres 250–550 mm from the
// viewpoint (the 377 mm diagonal subtends what VMR's does), elevations −50° to +5° (the annulus
// from near the camera's own reflection to the horizon and just above it), azimuths spread evenly
// round the rig with jitter (the user walks round it), each board tilted 15–45° from facing the
// viewpoint about a random axis and turned in its plane at random; every corner inside the annulus
// (redrawn until it is).
//
// The noise: 0.25 px per axis, which leaves a reprojection RMS of 0.34 px, that of the real
// detectors' corners (VMR's reference 0.333, mei-gsoc2015's detected 0.356 px; with 2 N residuals
// and p unknowns RMS² = 2 σ² (1 − p / 2N), so VMR's 0.333 px is σ = 0.246 px). The former session
// (boards 540–1280 mm away, tilts ≤ 25°, 12 views at 0.3 px, a reprojection RMS of 0.41 px) gave
// a σ of 2–3 px: a far board subtends a small angle, so a shift of the centre is absorbed by
// turning that board's pose, and only the spread of directions within a board tells them apart
// (measured: fixing the distortion k1, k2, p1, p2 and skew changes the σ by < 10 %; halving the
// distance divides it by ~2, the slant by a further ~1.3).
//
// Two sessions: 14 views (VMR's 10, mei-gsoc2015's 12 usable, a little more) and 40 views, which
// shows what the bound of 0.5 px in 95 % of trials takes (only with --full: it takes
// minutes; --quick: 3 trials of the first).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "calibration/central_calibration.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/hyperbolic_camera.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr double kCornerNoisePx = 0.25;  // per axis; see the file comment
constexpr double kMinRangeMm = 250.0, kMaxRangeMm = 550.0;
constexpr double kMinElevationDegrees = -50.0, kMaxElevationDegrees = 5.0;
constexpr double kMinTiltDegrees = 15.0, kMaxTiltDegrees = 45.0;
constexpr double kAzimuthJitter = 0.3;  // of the even spacing
constexpr double kCentreBoundPx = 0.5;  // issue 20's bound on the centre

struct Session {
  const char* name;
  int views;
};
constexpr Session kSessions[] = {{"14 views", 14}, {"40 views", 40}};

double Radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// View `index` of `views`, as the file comment describes, with its corners noisy and, in
// `clean`, exactly where the mirror puts them.
calibration::UnifiedView SimulatedView(const camera::HyperbolicCamera& truth, core::Rng& rng,
                                       int index, int views, calibration::UnifiedView* clean) {
  for (;;) {
    const double azimuth = 2 * std::numbers::pi *
                           (index + rng.Uniform(-kAzimuthJitter, kAzimuthJitter)) /
                           static_cast<double>(views);
    const double range = rng.Uniform(kMinRangeMm, kMaxRangeMm);
    const double elevation = Radians(rng.Uniform(kMinElevationDegrees, kMaxElevationDegrees));
    const Eigen::Vector3d centre =
        range * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const Eigen::Vector3d tilt_axis =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Eigen::Vector3d normal =
        Eigen::AngleAxisd(Radians(rng.Uniform(kMinTiltDegrees, kMaxTiltDegrees)), tilt_axis) *
        (-centre.normalized());
    const Eigen::Vector3d x_axis =
        Eigen::AngleAxisd(rng.Uniform(0.0, 2 * std::numbers::pi), normal) * normal.unitOrthogonal();
    Eigen::Matrix3d r;
    r << x_axis, normal.cross(x_axis), normal;
    calibration::UnifiedView view{.name = "view" + std::to_string(index)};
    *clean = view;
    bool inside = true;
    for (int i = 0; i < 6 && inside; ++i) {
      for (int j = 0; j < 9 && inside; ++j) {
        const Eigen::Vector3d board(40.0 * j, 40.0 * i, 0.0);
        const auto pixel = truth.Project(r * (board - Eigen::Vector3d(160, 100, 0)) + centre);
        inside = pixel && truth.SeesWorld(*pixel);
        if (!inside) break;
        view.object.emplace_back(static_cast<float>(board.x()), static_cast<float>(board.y()), 0.f);
        clean->object.push_back(view.object.back());
        clean->image_px.emplace_back(static_cast<float>(pixel->x()),
                                     static_cast<float>(pixel->y()));
        view.image_px.emplace_back(static_cast<float>(pixel->x() + rng.Normal(0, kCornerNoisePx)),
                                   static_cast<float>(pixel->y() + rng.Normal(0, kCornerNoisePx)));
      }
    }
    if (inside) return view;
  }
}

// One session and model over the trials.
struct Summary {
  int trials = 0, within_3_sigma = 0, within_bound = 0, with_sigma = 0, all_within_3_sigma = 0;
  double sum_sq_error_x = 0, sum_sq_error_y = 0, sum_sigma_x = 0, sum_sigma_y = 0, sum_rms = 0;
  double max_error = 0;
};

io::ResultTable RunRigSim(const RunContext& context) {
  const camera::HyperbolicCamera truth;
  const int trials = context.quick ? 3 : 20;
  const std::vector<std::string> names = calibration::CentralModelNames();
  io::ResultTable r;
  r.table.columns = {"session",
                     "model",
                     "trials",
                     "RMS (px)",
                     "cx error RMS (px)",
                     "cy error RMS (px)",
                     "mean cx sigma (px)",
                     "mean cy sigma (px)",
                     "trials without sigma",
                     "largest centre error (px)",
                     "centre within 0.5 px",
                     "centre within 3 sigma",
                     "every parameter within 3 sigma"};
  io::Table per_trial;
  per_trial.columns = {"session",
                       "trial",
                       "model",
                       "views used",
                       "RMS (px)",
                       "cx error (px)",
                       "cy error (px)",
                       "cx sigma (px)",
                       "cy sigma (px)",
                       "centre within 3 sigma",
                       "parameters beyond 3 sigma"};
  // The long session only with --full (it takes minutes, beyond the main job's budget).
  const size_t sessions = context.full ? std::size(kSessions) : 1;
  size_t done = 0;
  for (const Session& session : std::span(kSessions, sessions)) {
    std::vector<Summary> summary(names.size());
    for (int k = 0; k < trials; ++k) {
      const std::uint64_t seed =
          core::DeriveSeed(context.seed, std::string("rig-sim/") + session.name, k);
      core::Rng rng(seed);
      r.seeds.push_back(seed);
      std::vector<calibration::UnifiedView> views, clean_views(static_cast<size_t>(session.views));
      for (int v = 0; v < session.views; ++v) {
        views.push_back(SimulatedView(truth, rng, v, session.views, &clean_views[v]));
      }
      for (size_t m = 0; m < names.size(); ++m) {
        const auto model = calibration::MakeCentralModel(names[m]);
        const calibration::CentralCalibration fit =
            calibration::CalibrateCentralModel(*model, views, {truth.width_px, truth.height_px});
        // The model's own truth: its fit to the same views' noise-free corners (exact for the
        // unified model and those containing it, the best quartic for Scaramuzza's).
        const calibration::CentralCalibration reference = calibration::CalibrateCentralModel(
            *model, clean_views, {truth.width_px, truth.height_px});
        std::string beyond;
        for (size_t i = 0; i < fit.parameters.size(); ++i) {
          const double sigma = fit.parameter_sigma[i];
          if (sigma == 0.0) continue;  // held fixed
          if (!(std::abs(fit.parameters[i] - reference.parameters[i]) <= 3 * sigma)) {
            beyond += (beyond.empty() ? "" : " ") + fit.parameter_names[i];
          }
        }
        const Eigen::Vector2d error = fit.PrincipalPointPx() - truth.centre_px;
        const Eigen::Vector2d sigma = fit.PrincipalPointSigmaPx();
        const bool ok =
            std::abs(error.x()) <= 3 * sigma.x() && std::abs(error.y()) <= 3 * sigma.y();
        Summary& s = summary[m];
        ++s.trials;
        s.within_3_sigma += ok ? 1 : 0;
        s.within_bound += error.norm() <= kCentreBoundPx ? 1 : 0;
        s.all_within_3_sigma += beyond.empty() ? 1 : 0;
        s.sum_sq_error_x += error.x() * error.x();
        s.sum_sq_error_y += error.y() * error.y();
        if (std::isfinite(sigma.x()) && std::isfinite(sigma.y())) {
          ++s.with_sigma;
          s.sum_sigma_x += sigma.x();
          s.sum_sigma_y += sigma.y();
        }
        s.sum_rms += fit.rms_px;
        s.max_error = std::max(s.max_error, error.norm());
        per_trial.AddRow({std::string(session.name), static_cast<double>(k), names[m],
                          static_cast<double>(fit.views.size()), fit.rms_px, error.x(), error.y(),
                          sigma.x(), sigma.y(), std::string(ok ? "yes" : "no"),
                          beyond.empty() ? std::string("none") : beyond});
      }
      context.progress(static_cast<double>(++done) / static_cast<double>(trials * sessions));
    }
    for (size_t m = 0; m < names.size(); ++m) {
      const Summary& s = summary[m];
      const double n = s.trials;
      const auto fraction = [&](int count) {
        return std::to_string(count) + " of " + std::to_string(s.trials);
      };
      const double with_sigma = s.with_sigma;
      r.table.AddRow(
          {std::string(session.name), names[m], n, s.sum_rms / n, std::sqrt(s.sum_sq_error_x / n),
           std::sqrt(s.sum_sq_error_y / n), s.sum_sigma_x / with_sigma, s.sum_sigma_y / with_sigma,
           static_cast<double>(s.trials - s.with_sigma), s.max_error, fraction(s.within_bound),
           fraction(s.within_3_sigma), fraction(s.all_within_3_sigma)});
    }
  }
  r.trials = std::move(per_trial);
  r.notes = {
      "Per session and model over the seeded trials: the mean reprojection RMS, the RMS over "
      "trials of the principal point's error per axis beside the mean reported 1-sigma (an honest "
      "sigma makes the two alike), the largest error, the trials whose centre is within 0.5 px "
      "(Euclidean) and those within 3 sigma on both axes (a trial without a sigma, where the "
      "covariance is singular, counts as outside); each trial in the trials table.",
      "Every parameter within 3 sigma: each fitted parameter (fx, fy, xi, distortion, ...) within "
      "3 of its reported sigmas of the same model fitted to the same views' noise-free corners "
      "(the model's own truth: exact for the unified model and those containing it, the closest "
      "quartic for Scaramuzza's), both fits holding at 0 the optional terms their corners do not "
      "need (the unified model's distortion and skew, CentralCalibrationOptions::"
      "term_significance; held terms have no sigma and are not scored); the trials table names "
      "the parameters beyond. With about ten "
      "parameters a trial passes only if all do, so an honest sigma passes in about 97 % of "
      "trials, not 99.7 %.",
      "The session (see rig_sim.cc): a 9x6 board of 40 mm squares 250-550 mm from the viewpoint, "
      "elevations -50 to +5 deg, azimuths spread round the rig, tilted 15-45 deg; 0.25 px of "
      "corner noise per axis, which leaves the reprojection RMS of real detectors' corners "
      "(real-omni-models). 14 views is a session like VMR's (10 views, where the unified model's "
      "centre sigma is 0.39 px); 40 views show how the error and the sigma shrink with the "
      "session's length (as 1 / sqrt(views)) towards issue 20's bound of 0.5 px.",
      "The truth is a single-viewpoint hyperbolic mirror: the unified model (and EUCM, the double "
      "sphere, which contain it) can fit it exactly, Scaramuzza's quartic only approximately."};
  r.config = {{"trials", trials},
              {"sessions_views", {kSessions[0].views, kSessions[1].views}},
              {"corner_noise_px", kCornerNoisePx},
              {"board", "9x6, 40 mm"},
              {"range_mm", {kMinRangeMm, kMaxRangeMm}},
              {"elevation_deg", {kMinElevationDegrees, kMaxElevationDegrees}},
              {"tilt_deg", {kMinTiltDegrees, kMaxTiltDegrees}},
              {"truth_centre_px", {truth.centre_px.x(), truth.centre_px.y()}}};
  r.config["quick"] = context.quick;
  r.config["full"] = context.full;
  return r;
}

}  // namespace

Experiment RigSim() {
  return {"rig-sim",
          "The camera fit of calibrate rig on a simulated hyperbolic rig with known centre, in a "
          "session like a real one: principal point error, sigma and 3-sigma coverage over seeded "
          "trials",
          RunRigSim, /*cost_seconds=*/20};
}

}  // namespace omnilrf::experiments::tables
