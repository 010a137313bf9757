// Calibration fitters against rendered omnidirectional images with known truth
// (models/camera/omni_renderer.h): render → fit → recover the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "calibration/angle_matching.h"
#include "calibration/hyperbola_fit.h"
#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "calibration/thesis_centre_search.h"
#include "models/camera/omni_renderer.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::calibration {
namespace {

cv::Mat RenderWithBoard(const camera::HyperbolicCamera& mirror, std::uint64_t seed) {
  world::Scene scene = world::LoadScene("corridor-4f");
  const camera::OmniRig rig{.pose = scene.sensor_pose()};
  const auto walkers = camera::PlaceWalkers(scene, Eigen::Vector2d::Zero(), 3, seed);
  camera::AddRoundFloorBoard(&scene, Eigen::Vector2d::Zero());
  return camera::RenderOmniImage(scene, walkers, mirror, rig, {.seed = seed});
}

TEST(ThesisCentreSearch, RecoversTheProjectionCentreOfARenderWithinATenthOfAPixel) {
  const camera::HyperbolicCamera mirror;  // centre (530, 394), as the thesis' Table 5.4
  const CentreSearchResult result = SearchProjectionCentre(RenderWithBoard(mirror, 3));
  EXPECT_TRUE(result.converged);
  ASSERT_GE(result.iterations.size(), 3u);
  EXPECT_EQ(result.iterations.front().centre_px, Eigen::Vector2d(512.0, 384.0));
  EXPECT_LT((result.fit.circle.centre_px - mirror.centre_px).norm(), 0.1)
      << result.fit.circle.centre_px.transpose();
}

TEST(ThesisCentreSearch, FollowsACentreThatIsNotTheThesisOne) {
  camera::HyperbolicCamera mirror;
  mirror.centre_px = {497.3, 371.6};
  const CentreSearchResult result = SearchProjectionCentre(RenderWithBoard(mirror, 4));
  EXPECT_LT((result.fit.circle.centre_px - mirror.centre_px).norm(), 0.1)
      << result.fit.circle.centre_px.transpose();
}

TEST(ThesisCentreSearch, AnImageWithoutABoardIsAClearError) {
  const cv::Mat black(768, 1024, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(SearchProjectionCentre(black), core::Error);
  EXPECT_THROW(SearchProjectionCentre(cv::Mat()), core::InvalidInput);
}

}  // namespace
}  // namespace omnilrf::calibration

namespace omnilrf::calibration {
namespace {

TEST(FitHyperbola, RecoversARotatedShiftedBranchFromAShortArc) {
  const double a = 8.1, b = 7.9, angle = 0.2;
  const Eigen::Vector2d centre(40.0, -12.0);
  const Eigen::Vector2d t_axis(std::sin(angle), std::cos(angle));
  const Eigen::Vector2d c_axis(t_axis.y(), -t_axis.x());
  std::vector<Eigen::Vector2d> points;
  for (double t = -1.0; t <= 1.0; t += 0.01) {
    points.push_back(centre + b * std::cosh(t) * t_axis + a * std::sinh(t) * c_axis);
  }
  const HyperbolaFit fit = FitHyperbola(points);
  EXPECT_NEAR(fit.transverse_semi_axis, b, 1e-6);
  EXPECT_NEAR(fit.conjugate_semi_axis, a, 1e-6);
  EXPECT_NEAR(fit.focal_distance, std::hypot(a, b), 1e-6);
  EXPECT_NEAR((fit.centre - centre).norm(), 0.0, 1e-6);
  EXPECT_NEAR(std::abs(fit.transverse_axis.dot(t_axis)), 1.0, 1e-9);
  EXPECT_LT(fit.residual_rms, 1e-8);
  EXPECT_THROW(FitHyperbola(std::vector<Eigen::Vector2d>(3, Eigen::Vector2d::Zero())),
               core::InvalidInput);
}

TEST(FitMirrorProfile, RecoversTheRenderedMirrorWithinOnePercent) {
  const camera::HyperbolicCamera mirror;  // a = 8.1 mm, b = 7.9 mm (thesis §5.5.1)
  const double px_per_mm = 25.0;
  const cv::Mat photo =
      camera::RenderMirrorProfile(mirror, 18.0, px_per_mm, {800, 520}, {400.0, 470.0});
  const MirrorFit fit = FitMirrorProfile(photo, {.px_per_mm = px_per_mm});
  EXPECT_NEAR(fit.a_mm / mirror.a_mm, 1.0, 0.01);
  EXPECT_NEAR(fit.b_mm / mirror.b_mm, 1.0, 0.01);
  EXPECT_NEAR(fit.c_mm / mirror.c_mm(), 1.0, 0.01);
  EXPECT_GT(fit.edge_points_px.size(), 200u);
  EXPECT_THROW(FitMirrorProfile(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), {.px_per_mm = 1.0}),
               core::Error);
}

}  // namespace
}  // namespace omnilrf::calibration

namespace omnilrf::calibration {
namespace {

// The thesis' Eq. 4.7–4.13 with the typos corrected (models/camera/hyperbolic_camera.h): the
// line from (d2, z2) through the focus (0, c), its intersection with z²/b² − d²/a² = 1 (Eq. 4.9,
// the root printed with "−√"), and the pinhole projection onto z = −c/2 scaled by the HPVCL.
double ThesisLowerLineRadius(double a, double b, double horizon_px, double d2, double z2) {
  const double c = std::hypot(a, b);
  const double z1 = c;
  const double dis = (z2 - z1) / d2;                         // Eq. 4.7 (d2, not d1)
  const double dc = a * std::sqrt((c / b) * (c / b) - 1.0);  // Eq. 4.8 corrected: a²/b
  const double k = dis * dis - (b / a) * (b / a);
  const double d = (-dis * z1 - std::sqrt(dis * z1 * dis * z1 - k * (z1 * z1 - b * b))) / k;
  const double z = z1 + dis * d;              // Eq. 4.10
  const double d0 = 0.25 * dc;                // Eq. 4.11
  const double dp = d * c / (2.0 * (c + z));  // Eq. 4.13
  return horizon_px * dp / d0;
}

TEST(LowerLineModel, AgreesWithTheThesisEquationsOnceTheirTyposAreCorrected) {
  const LowerLineModel model;
  const double scale = 1000.0 / model.a_mm;  // Eq. 4.7-4.13 in mirror units: metres → mm-ish
  for (double distance : {1.2, 3.0, 8.0}) {
    for (double height : {0.0, 0.308, 0.9, 1.879}) {
      const double z2 =
          std::hypot(model.a_mm, model.b_mm) + (height - model.viewpoint_height_meters) * scale;
      const double thesis = ThesisLowerLineRadius(model.a_mm, model.b_mm, model.horizon_radius_px,
                                                  distance * scale, z2);
      EXPECT_NEAR(model.RadiusPx(distance, height), thesis, 1e-6) << distance << " " << height;
    }
  }
  // At the viewpoint's height the radius is the HPVCL radius, whatever the distance.
  EXPECT_NEAR(model.RadiusPx(4.0, 1.8), model.horizon_radius_px, 1e-9);
}

}  // namespace
}  // namespace omnilrf::calibration

namespace omnilrf::calibration {
namespace {

TEST(MatchAngles, RecoversAnOffsetAmongClutterLines) {
  core::Rng rng(11);
  std::vector<AngleFeatures> views(3);
  for (AngleFeatures& view : views) {
    for (int i = 0; i < 8; ++i) {
      const double lrf = rng.Uniform(-90.0, 90.0);
      view.lrf_degrees.push_back(lrf);
      view.camera_degrees.push_back(WrapDegrees(lrf - 4.75 + rng.Normal(0.0, 0.15)));
    }
    for (int i = 0; i < 6; ++i) view.camera_degrees.push_back(rng.Uniform(-180.0, 180.0));
  }
  const AngleMatch match = MatchAngles(views);
  EXPECT_NEAR(match.offset.offset_degrees, 4.75, 0.1);
  EXPECT_GE(match.pairs.size(), 20u);
  EXPECT_THROW(MatchAngles(std::vector<AngleFeatures>(1)), core::InvalidInput);
}

TEST(ScanCornerDegrees, FindsTheCornersOfABoxInFrontOfAWall) {
  world::Scene scene = world::MakeWallScene(5.0);
  scene.AddElement(world::Element{.type = world::ElementType::kBox,
                                  .material = "matte",
                                  .center_meters = {2.0, 0.0},
                                  .size_meters = {0.6, 0.6},
                                  .theta_degrees = 45.0});
  sensors::LaserScan scan;
  scan.angle_min = -std::numbers::pi / 2;
  scan.angle_increment = std::numbers::pi / 360.0;
  scan.range_min = 0.05;
  scan.range_max = 20.0;
  std::vector<sensors::SurfaceHit> hits;
  for (int i = 0; i < 361; ++i) {
    const double a = scan.BeamAngle(i);
    scene.TraceRay({0, 0}, {std::cos(a), std::sin(a)}, 0.9, 30.0, &hits);
    scan.ranges.push_back(hits.empty() ? std::numeric_limits<double>::infinity()
                                       : hits.front().distance_meters);
  }
  const std::vector<double> corners = ScanCornerDegrees(scan);
  // The box's silhouette edges (two jumps) and its front corner (an angular point, at 0°).
  const double half_width = std::atan2(0.3 * std::sqrt(2.0), 2.0) * 180.0 / std::numbers::pi;
  int near_edges = 0, front = 0;
  for (double c : corners) {
    near_edges += std::abs(std::abs(c) - half_width) < 1.0 ? 1 : 0;
    front += std::abs(c) < 0.5 ? 1 : 0;
  }
  EXPECT_EQ(near_edges, 2) << corners.size();
  EXPECT_EQ(front, 1);
}

}  // namespace
}  // namespace omnilrf::calibration
