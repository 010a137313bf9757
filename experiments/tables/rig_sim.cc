// rig-sim: the camera fit of `omnilrf calibrate rig` (calibration/central_calibration.h) on a rig
// whose truth is known — the thesis' simulated hyperbolic camera (camera::HyperbolicCamera:
// centre (530, 394), a single viewpoint, so exactly the unified model without distortion) looking
// at a 9x6 board held in 12 seeded poses around it, each corner projected through the mirror and
// moved by Gaussian noise. Per seeded trial and model: the RMS, the principal point's error and
// whether it lies within 3σ of the truth (the claim of the reported σ). The start knows nothing:
// the image centre and the parabolic sweep. The corners are projected, not rendered and
// detected (the renderer draws no checkerboard), so detection error is not in these numbers.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "calibration/central_calibration.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/hyperbolic_camera.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr double kCornerNoisePx = 0.3;  // about the RMS a real detector leaves (real-omni-models)
constexpr int kViews = 12;

// A 9x6 board of 40 mm squares, 500–1000 mm from the viewpoint and 200–800 mm below it, facing
// it give or take 25°, every corner inside the mirror's annulus (redrawn until it is).
calibration::UnifiedView SimulatedView(const camera::HyperbolicCamera& truth, core::Rng& rng,
                                       int index) {
  for (;;) {
    const double azimuth = rng.Uniform(0.0, 2 * std::numbers::pi);
    const double distance = rng.Uniform(500.0, 1000.0), depth = rng.Uniform(200.0, 800.0);
    const Eigen::Vector3d centre(distance * std::cos(azimuth), distance * std::sin(azimuth),
                                 -depth);
    const Eigen::Vector3d tilt_axis =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Eigen::Vector3d normal =
        Eigen::AngleAxisd(rng.Uniform(0.0, 25.0) * std::numbers::pi / 180, tilt_axis) *
        (-centre.normalized());
    const Eigen::Vector3d x_axis = normal.unitOrthogonal();
    Eigen::Matrix3d r;
    r << x_axis, normal.cross(x_axis), normal;
    calibration::UnifiedView view{.name = "view" + std::to_string(index)};
    bool inside = true;
    for (int i = 0; i < 6 && inside; ++i) {
      for (int j = 0; j < 9 && inside; ++j) {
        const Eigen::Vector3d board(40.0 * j, 40.0 * i, 0.0);
        const auto pixel = truth.Project(r * (board - Eigen::Vector3d(160, 100, 0)) + centre);
        inside = pixel && truth.SeesWorld(*pixel);
        if (!inside) break;
        view.object.emplace_back(static_cast<float>(board.x()), static_cast<float>(board.y()), 0.f);
        view.image_px.emplace_back(static_cast<float>(pixel->x() + rng.Normal(0, kCornerNoisePx)),
                                   static_cast<float>(pixel->y() + rng.Normal(0, kCornerNoisePx)));
      }
    }
    if (inside) return view;
  }
}

io::ResultTable RunRigSim(const RunContext& context) {
  const camera::HyperbolicCamera truth;
  const int trials = context.quick ? 3 : 20;
  io::ResultTable r;
  r.table.columns = {"trial",         "model",         "views used",
                     "RMS (px)",      "cx error (px)", "cy error (px)",
                     "cx sigma (px)", "cy sigma (px)", "centre within 3 sigma"};
  std::vector<int> within(calibration::CentralModelNames().size(), 0);
  for (int k = 0; k < trials; ++k) {
    const std::uint64_t seed = core::DeriveSeed(context.seed, "rig-sim", k);
    core::Rng rng(seed);
    std::vector<calibration::UnifiedView> views;
    for (int v = 0; v < kViews; ++v) views.push_back(SimulatedView(truth, rng, v));
    const std::vector<std::string> names = calibration::CentralModelNames();
    for (size_t m = 0; m < names.size(); ++m) {
      const calibration::CentralCalibration fit = calibration::CalibrateCentralModel(
          *calibration::MakeCentralModel(names[m]), views, {truth.width_px, truth.height_px});
      const Eigen::Vector2d error = fit.PrincipalPointPx() - truth.centre_px;
      const Eigen::Vector2d sigma = fit.PrincipalPointSigmaPx();
      const bool ok = std::abs(error.x()) <= 3 * sigma.x() && std::abs(error.y()) <= 3 * sigma.y();
      within[m] += ok ? 1 : 0;
      r.table.AddRow({static_cast<double>(k), names[m], static_cast<double>(fit.views.size()),
                      fit.rms_px, error.x(), error.y(), sigma.x(), sigma.y(),
                      std::string(ok ? "yes" : "no")});
    }
    context.progress(static_cast<double>(k + 1) / trials);
  }
  for (size_t m = 0; m < within.size(); ++m) {
    r.notes.push_back(calibration::CentralModelNames()[m] + ": the centre within 3 sigma in " +
                      std::to_string(within[m]) + " of " + std::to_string(trials) + " trials.");
  }
  r.notes.push_back(
      "The truth is a single-viewpoint hyperbolic mirror: the unified model (and EUCM, the double "
      "sphere, which contain it) can fit it exactly, Scaramuzza's quartic only approximately.");
  r.config = {{"trials", trials},
              {"views", kViews},
              {"corner_noise_px", kCornerNoisePx},
              {"board", "9x6, 40 mm"},
              {"truth_centre_px", {truth.centre_px.x(), truth.centre_px.y()}}};
  for (int k = 0; k < trials; ++k) r.seeds.push_back(core::DeriveSeed(context.seed, "rig-sim", k));
  return r;
}

}  // namespace

Experiment RigSim() {
  return {"rig-sim",
          "The camera fit of calibrate rig on a simulated hyperbolic rig with known centre: "
          "principal point error and 3-sigma coverage over seeded trials",
          RunRigSim};
}

}  // namespace omnilrf::experiments::tables
