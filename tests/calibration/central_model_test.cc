// The central camera models (calibration/central_model.h) against what every model promises:
// Unproject inverts Project, the Jacobians equal central differences, and the bundle adjustment
// (calibration/central_calibration.h) recovers a model it is given corners of, with no start.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/central_calibration.h"
#include "calibration/central_model.h"
#include "calibration/rig.h"
#include "models/camera/hyperbolic_camera.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

// A plausible camera of each model: about the VMR rig (1024 × 768, centre near (515, 385)).
std::vector<double> TypicalParameters(const std::string& name) {
  if (name == "scaramuzza") return {515.3, 384.6, 1.0004, 0.0002, -206.0, 2.0e-3, -2.2e-6, 8.6e-9};
  if (name == "unified") return {380.0, 381.0, 515.0, 385.0, 0.85, -0.12, 0.03, 4e-4, -3e-4, -0.6};
  if (name == "eucm") return {260.0, 261.0, 515.0, 385.0, 0.6, 1.1};
  return {240.0, 241.0, 515.0, 385.0, -0.1, 0.55};
}

class CentralModelTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CentralModelTest, UnprojectInvertsProjectAcrossTheMirror) {
  const auto model = MakeCentralModel(GetParam());
  const std::vector<double> p = TypicalParameters(GetParam());
  for (double u = 150; u <= 880; u += 73) {
    for (double v = 60; v <= 700; v += 64) {
      const double r = std::hypot(u - 515, v - 385);
      if (r < 90 || r > 430) continue;
      Eigen::Vector3d ray;
      ASSERT_TRUE(model->Unproject(p, {u, v}, &ray)) << u << ", " << v;
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      Eigen::Vector2d pixel;
      ASSERT_TRUE(model->Project(p, 3.7 * ray, &pixel)) << u << ", " << v;
      EXPECT_NEAR(pixel.x(), u, 1e-6);
      EXPECT_NEAR(pixel.y(), v, 1e-6);
    }
  }
}

TEST_P(CentralModelTest, JacobiansEqualCentralDifferences) {
  const auto model = MakeCentralModel(GetParam());
  const std::vector<double> p = TypicalParameters(GetParam());
  const size_t n = model->NumParameters();
  ASSERT_EQ(p.size(), n);
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(1.2, -0.4, 0.3), Eigen::Vector3d(-0.3, 0.8, 0.9),
        Eigen::Vector3d(0.5, 0.6, -0.2)}) {
    Eigen::Vector2d pixel;
    std::vector<double> d_params(2 * n);
    double d_point[6];
    ASSERT_TRUE(model->Project(p, point, &pixel, d_params.data(), d_point));
    for (size_t i = 0; i < n; ++i) {
      const double h = 1e-6 * (p[i] != 0.0 ? std::abs(p[i]) : 1e-3);
      std::vector<double> plus = p, minus = p;
      plus[i] += h;
      minus[i] -= h;
      Eigen::Vector2d a, b;
      ASSERT_TRUE(model->Project(plus, point, &a) && model->Project(minus, point, &b));
      const Eigen::Vector2d numeric = (a - b) / (2 * h);
      for (int r = 0; r < 2; ++r) {
        EXPECT_NEAR(d_params[r * n + i], numeric[r], 1e-5 * std::max(1.0, std::abs(numeric[r])))
            << model->ParameterNames()[i] << " row " << r;
      }
    }
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d plus = point, minus = point;
      plus[k] += 1e-6;
      minus[k] -= 1e-6;
      Eigen::Vector2d a, b;
      ASSERT_TRUE(model->Project(p, plus, &a) && model->Project(p, minus, &b));
      const Eigen::Vector2d numeric = (a - b) / 2e-6;
      for (int r = 0; r < 2; ++r) {
        EXPECT_NEAR(d_point[r * 3 + k], numeric[r], 1e-4 * std::max(1.0, std::abs(numeric[r])));
      }
    }
  }
}

// Boards around the camera, below the horizon, as a person holds one in front of the mirror.
std::vector<UnifiedView> SyntheticViews(const CentralModel& model, const std::vector<double>& p) {
  std::vector<UnifiedView> views;
  for (int k = 0; k < 12; ++k) {
    // Around the axis, 40°–85° from it, 350–550 mm away, facing the camera give or take 20°.
    const double azimuth = 0.52 * k, polar = (40.0 + 45.0 * ((k * 5) % 12) / 11.0) * M_PI / 180;
    const double distance = 350.0 + 200.0 * ((k * 7) % 12) / 11.0;
    const Eigen::Vector3d centre =
        distance * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                   std::sin(polar) * std::sin(azimuth), std::cos(polar));
    const Eigen::Vector3d normal =
        Eigen::AngleAxisd(0.35 * std::sin(1.7 * k), Eigen::Vector3d(std::cos(k), std::sin(k), 0)) *
        (-centre.normalized());
    const Eigen::Vector3d x_axis = normal.unitOrthogonal();
    Eigen::Matrix3d r;
    r << x_axis, normal.cross(x_axis), normal;
    UnifiedView view{.name = "view" + std::to_string(k)};
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 7; ++j) {
        const Eigen::Vector3d board(30.0 * j, 30.0 * i, 0.0);
        const Eigen::Vector3d camera = r * (board - Eigen::Vector3d(90, 75, 0)) + centre;
        Eigen::Vector2d pixel;
        if (!model.Project(p, camera, &pixel)) continue;
        view.object.emplace_back(board.x(), board.y(), 0.0f);
        // Deterministic corner noise of ±0.2 px.
        const double noise_u = 0.2 * std::sin(12.9898 * (k * 42 + i * 7 + j)),
                     noise_v = 0.2 * std::cos(78.233 * (k * 42 + i * 7 + j));
        view.image_px.emplace_back(pixel.x() + noise_u, pixel.y() + noise_v);
      }
    }
    views.push_back(std::move(view));
  }
  return views;
}

TEST_P(CentralModelTest, BundleAdjustmentRecoversTheCameraFromCornersWithoutAStart) {
  const auto model = MakeCentralModel(GetParam());
  const std::vector<double> p = TypicalParameters(GetParam());
  const CentralCalibration c =
      CalibrateCentralModel(*model, SyntheticViews(*model, p), {1024, 768});
  EXPECT_TRUE(c.rejected.empty());
  EXPECT_EQ(c.views.size(), 12u);
  EXPECT_LT(c.rms_px, 0.25);
  // Every parameter within 4σ of the truth (so each σ is honest), the centre within 1.5 px.
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(std::isfinite(c.parameter_sigma[i])) << c.parameter_names[i];
    EXPECT_NEAR(c.parameters[i], p[i], 4 * c.parameter_sigma[i]) << c.parameter_names[i];
  }
  EXPECT_LT((c.PrincipalPointPx() - Eigen::Vector2d(p[model->PrincipalPointIndices()[0]],
                                                    p[model->PrincipalPointIndices()[1]]))
                .norm(),
            1.5);
}

TEST(CentralCalibration, AFixedParameterStaysAtItsStartWithZeroSigma) {
  const auto model = MakeCentralModel("unified");
  std::vector<double> p = TypicalParameters("unified");
  p.back() = 0.0;  // no skew: what Kalibr's omni-radtan holds
  CentralCalibrationOptions options;
  options.fixed_parameters = {"skew"};
  const CentralCalibration c =
      CalibrateCentralModel(*model, SyntheticViews(*model, p), {1024, 768}, options);
  EXPECT_EQ(c.parameters.back(), 0.0);
  EXPECT_EQ(c.parameter_sigma.back(), 0.0);
  EXPECT_NEAR(c.parameters[4], p[4], 4 * c.parameter_sigma[4]);
  options.fixed_parameters = {"gamma"};
  EXPECT_THROW(CalibrateCentralModel(*model, SyntheticViews(*model, p), {1024, 768}, options),
               core::InvalidOptions);
}

// A camera held fixed on other views (`calibrate check`, real-omni-consistency): started at the
// calibration of the first six views with every parameter fixed, only the last six boards' poses
// are fitted; the RMS there is what the noise leaves, and a wrong camera shows. A start of the
// wrong length is refused.
TEST(CentralCalibration, AStartHeldFixedFitsOnlyTheBoardPosesOfOtherViews) {
  const auto model = MakeCentralModel("unified");
  const std::vector<double> p = TypicalParameters("unified");
  const std::vector<UnifiedView> views = SyntheticViews(*model, p);
  const std::vector<UnifiedView> first(views.begin(), views.begin() + 6),
      last(views.begin() + 6, views.end());
  const CentralCalibration fit = CalibrateCentralModel(*model, first, {1024, 768});
  CentralCalibrationOptions options;
  options.initial_parameters = fit.parameters;
  options.fixed_parameters = fit.parameter_names;
  const CentralCalibration check = CalibrateCentralModel(*model, last, {1024, 768}, options);
  EXPECT_EQ(check.parameters, fit.parameters);
  EXPECT_EQ(check.views.size(), 6u);
  EXPECT_LT(check.rms_px, 0.3);
  EXPECT_EQ(check.parameter_sigma, std::vector<double>(p.size(), 0.0));
  std::vector<double> wrong = fit.parameters;
  // A focal length 5 % off (a centre a few pixels off is not: each board's pose turns it away).
  wrong[0] *= 1.05;
  wrong[1] *= 1.05;
  options.initial_parameters = wrong;
  EXPECT_GT(CalibrateCentralModel(*model, last, {1024, 768}, options).rms_px, 2 * check.rms_px);
  options.initial_parameters = std::vector<double>(3, 1.0);
  EXPECT_THROW(CalibrateCentralModel(*model, last, {1024, 768}, options), core::InvalidOptions);
}

// The unified model's optional terms (radial, tangential distortion, skew): a camera without them
// gets them held at 0, each by a likelihood-ratio statistic below its threshold, and its focal
// lengths and ξ — which radial terms would otherwise trade with along a valley — within 4σ of the
// truth; a camera with them keeps them; term_significance 0 keeps every term.
TEST(CentralCalibration, OptionalTermsTheCornersDoNotNeedAreHeldAtZero) {
  const auto model = MakeCentralModel("unified");
  std::vector<double> plain = TypicalParameters("unified");
  for (size_t i = 5; i < plain.size(); ++i) plain[i] = 0.0;
  const CentralCalibration c =
      CalibrateCentralModel(*model, SyntheticViews(*model, plain), {1024, 768});
  ASSERT_EQ(c.held_terms.size(), 3u);
  EXPECT_EQ(c.held_terms[0].group, "radial distortion");
  EXPECT_EQ(c.held_terms[0].parameters, (std::vector<std::string>{"k1", "k2"}));
  for (const HeldTerms& h : c.held_terms) EXPECT_LT(h.statistic, h.threshold) << h.group;
  for (size_t i = 5; i < plain.size(); ++i) {
    EXPECT_EQ(c.parameters[i], 0.0) << c.parameter_names[i];
    EXPECT_EQ(c.parameter_sigma[i], 0.0) << c.parameter_names[i];
  }
  for (size_t i : {0u, 1u, 4u}) {
    EXPECT_GT(c.parameter_sigma[i], 0.0) << c.parameter_names[i];
    EXPECT_NEAR(c.parameters[i], plain[i], 4 * c.parameter_sigma[i]) << c.parameter_names[i];
  }
  const std::vector<double> distorted = TypicalParameters("unified");
  EXPECT_TRUE(CalibrateCentralModel(*model, SyntheticViews(*model, distorted), {1024, 768})
                  .held_terms.empty());
  CentralCalibrationOptions keep_all;
  keep_all.term_significance = 0.0;
  const CentralCalibration all =
      CalibrateCentralModel(*model, SyntheticViews(*model, plain), {1024, 768}, keep_all);
  EXPECT_TRUE(all.held_terms.empty());
  EXPECT_GT(all.parameter_sigma[5], 0.0);
}

// A hyperbolic-mirror camera (models/camera/hyperbolic_camera.h, the thesis' mirror) as the unified
// model it is exactly (ξ = c / √(c² + a⁴/(4b²)), the horizon at fx / ξ = f a² / (2bc), no
// distortion): the mirror's shape ratios come back from ξ, and the distance → pixel curve the
// camera implies for an LRF 0.9 m below the viewpoint is the mirror's own radius of each scan-plane
// distance to a tenth of a pixel.
TEST(CentralCameraGeometry, AUnifiedCameraGivesItsMirrorsShapeAndTheDistanceToPixelCurve) {
  const camera::HyperbolicCamera truth;
  const double a = truth.a_mm, b = truth.b_mm, c = truth.c_mm();
  const double xi = c / std::sqrt(c * c + a * a * a * a / (4 * b * b));
  const double fx = xi * truth.HorizonRadiusPx();
  CentralCalibration camera{.model = "unified"};
  camera.parameters = {fx, fx, truth.centre_px.x(), truth.centre_px.y(), xi, 0, 0, 0, 0, 0};
  const auto shape = HyperbolicMirrorShapeFromXi(xi);
  ASSERT_TRUE(shape.has_value());
  EXPECT_NEAR(shape->a_over_b, a / b, 1e-9);
  EXPECT_NEAR(shape->c_over_b, c / b, 1e-9);
  EXPECT_FALSE(HyperbolicMirrorShapeFromXi(1.0).has_value());  // a parabola

  const double below_m = 0.9;
  const auto model = MakeCentralModel("unified");
  // The geometry itself: the model's +z is what the principal point sees (down to the floor).
  for (double d : {1.0, 2.0, 3.5, 5.0, 8.0, 11.0}) {
    Eigen::Vector2d pixel;
    ASSERT_TRUE(model->Project(camera.parameters, Eigen::Vector3d(d, 0.0, below_m), &pixel));
    const auto radius = truth.RadiusAtElevationPx(std::atan2(-below_m, d));
    ASSERT_TRUE(radius.has_value()) << d;
    EXPECT_NEAR(pixel.x() - truth.centre_px.x(), *radius, 1e-6) << d << " m";
  }
  // The quartic over the thesis' range of Table 5.5 (2-11 m): as close as its reported misfit.
  const RigDistancePixel curve = DistancePixelFromCamera(camera, below_m, 2.0, 11.0);
  EXPECT_EQ(curve.degree, 4);
  EXPECT_EQ(curve.pairs, 50);
  EXPECT_LT(curve.max_abs_residual_px,
            1.5);  // a quartic over 2-11 m: about a pixel (table-5.5-sim)
  for (double d : {2.0, 3.5, 5.0, 8.0, 11.0}) {
    const auto radius = truth.RadiusAtElevationPx(std::atan2(-below_m, d));
    EXPECT_NEAR(EvaluatePolynomial(curve.coefficients, d), *radius,
                curve.max_abs_residual_px + 1e-6)
        << d << " m";
  }
  EXPECT_THROW(DistancePixelFromCamera(camera, below_m, 2.0, 1.0), core::InvalidInput);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, CentralModelTest, ::testing::ValuesIn(CentralModelNames()),
                         [](const auto& test_info) {
                           std::string name = test_info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace omnilrf::calibration
