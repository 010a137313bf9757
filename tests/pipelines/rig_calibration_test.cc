// The calibration chain on renders: the rig file it makes against the truth it rendered, with a
// default and a moved rig; the rig file → confirmation rig conversion and its missing-member
// errors.
#include "experiments/pipelines/rig_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibration/rig.h"
#include "models/core/error.h"
#include "calibration/rotation_offset.h"
#include "models/world/scene.h"

namespace omnilrf {
namespace {

using pipelines::CalibrateRigOnRenders;
using pipelines::ConfirmationRigFromRig;
using pipelines::RenderedRigTruth;
using pipelines::RigCalibrationOnRenders;

// The done-when bounds of issue 15: centre within 1 px, rotation offset within 0.3°.
constexpr double kCentreBoundPx = 1.0;
constexpr double kOffsetBoundDegrees = 0.3;

void ExpectWithinBounds(const RigCalibrationOnRenders& c) {
  ASSERT_TRUE(c.rig.centre && c.rig.mirror && c.rig.rotation && c.rig.horizon &&
              c.rig.distance_pixel);
  EXPECT_LT(c.CentreErrorPx().norm(), kCentreBoundPx)
      << "centre " << c.rig.centre->centre_px.transpose() << " truth "
      << c.truth.camera.centre_px.transpose();
  EXPECT_LT(std::abs(c.RotationOffsetErrorDegrees()), kOffsetBoundDegrees)
      << "offset " << c.rig.rotation->offset_degrees << " truth "
      << c.truth.rotation_offset_degrees << " from " << c.rig.rotation->pairs << " pairs";
  EXPECT_GE(c.rig.rotation->pairs, 3);
  // The focal length the rig file implies (Eq. 4.11) against the rendered one.
  EXPECT_NEAR(c.Model().Camera().focal_length_px, c.truth.camera.focal_length_px,
              0.01 * c.truth.camera.focal_length_px);
  EXPECT_NEAR(c.rig.mirror->a_mm, c.truth.camera.a_mm, 0.05);
  EXPECT_NEAR(c.rig.mirror->b_mm, c.truth.camera.b_mm, 0.05);
  EXPECT_LT(c.rig.distance_pixel->residual_rms_px, 1.0);
  std::printf("centre error (%.3f, %.3f) px, offset error %.3f deg (%d pairs), f %.2f (truth %.2f)"
              ", quartic RMS %.3f px over %d pairs, %d renders, %.2f s\n",
              c.CentreErrorPx().x(), c.CentreErrorPx().y(), c.RotationOffsetErrorDegrees(),
              c.rig.rotation->pairs, c.Model().Camera().focal_length_px,
              c.truth.camera.focal_length_px, c.rig.distance_pixel->residual_rms_px,
              c.rig.distance_pixel->pairs, c.renders, c.seconds);
}

TEST(CalibrateRigOnRenders, RecoversTheDefaultRigInTheCorridor) {
  ExpectWithinBounds(CalibrateRigOnRenders(RenderedRigTruth{}));
}

TEST(CalibrateRigOnRenders, RecoversAMovedCentreAndANegativeOffset) {
  RenderedRigTruth truth;
  truth.camera.centre_px = {533.4, 390.7};
  truth.rotation_offset_degrees = -7.3;
  ExpectWithinBounds(CalibrateRigOnRenders(truth, {.seed = 7}));
}

}  // namespace
}  // namespace omnilrf
namespace omnilrf {
TEST(Debug, Sweep) {
  for (int views : {3, 4, 5}) {
    for (int seed = 1; seed <= 5; ++seed) {
      pipelines::RenderedRigTruth truth;
      if (seed % 2 == 0) { truth.camera.centre_px = {533.4, 390.7}; truth.rotation_offset_degrees = -7.3; }
      const auto c = pipelines::CalibrateRigOnRenders(truth, {.seed = static_cast<std::uint64_t>(seed), .rotation_views = views});
      std::printf("views %d seed %d offset err %.3f pairs %d centre err %.3f quartic %.3f time %.2f\n", views, seed, c.RotationOffsetErrorDegrees(), c.rig.rotation->pairs, c.CentreErrorPx().norm(), c.rig.distance_pixel->residual_rms_px, c.seconds);
    }
  }
}
TEST(Debug, Pairs) {
  const auto c = pipelines::CalibrateRigOnRenders(pipelines::RenderedRigTruth{});
  const core::Pose2 pose = c.true_rig.pose;
  std::vector<double> truth;
  for (const auto& e : c.scene.elements()) {
    std::vector<Eigen::Vector2d> pts;
    if (e.type == world::ElementType::kWall) pts = e.points_meters;
    if (e.type == world::ElementType::kBox) {
      const double t = e.theta_degrees * M_PI / 180;
      for (int sx : {-1, 1}) for (int sy : {-1, 1}) {
        const Eigen::Vector2d l(sx * e.size_meters.x() / 2, sy * e.size_meters.y() / 2);
        pts.push_back(e.center_meters + Eigen::Vector2d(std::cos(t) * l.x() - std::sin(t) * l.y(), std::sin(t) * l.x() + std::cos(t) * l.y()));
      }
    }
    for (const auto& p : pts) {
      const Eigen::Vector2d d = p - Eigen::Vector2d(pose.x(), pose.y());
      if (d.norm() > 8) continue;
      truth.push_back(calibration::WrapDegrees((std::atan2(d.y(), d.x()) - pose.theta()) * 180 / M_PI));
    }
  }
  for (size_t i = 0; i < c.rotation_match.pairs.size(); ++i) {
    std::printf("pair lrf %.3f cam %.3f diff %.3f\n", c.rotation_match.pairs[i].lrf_degrees,
                c.rotation_match.pairs[i].camera_degrees,
                c.rotation_match.offset.differences_degrees[i]);
  }
  std::printf("voted %.3f\n", c.rotation_match.voted_offset_degrees);
  for (const auto& v : c.rotation_features) { std::printf("view lrf:"); for (double d : v.lrf_degrees) std::printf(" %.2f", d); std::printf("\n cam+4.75:"); for (double d : v.camera_degrees) std::printf(" %.2f", calibration::WrapDegrees(d+4.75)); std::printf("\n"); }
  const auto& f = c.rotation_features[0];
  for (double t : truth) {
    double bl = 1e9, bc = 1e9;
    for (double l : f.lrf_degrees) if (std::abs(calibration::WrapDegrees(l - t)) < std::abs(bl)) bl = calibration::WrapDegrees(l - t);
    for (double l : f.camera_degrees) { const double d = calibration::WrapDegrees(l + 4.75 - t); if (std::abs(d) < std::abs(bc)) bc = d; }
    std::printf("truth %.3f lrf-truth %.3f cam-truth %.3f\n", t, bl, bc);
  }
}
}
