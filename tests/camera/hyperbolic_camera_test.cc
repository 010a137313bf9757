#include "models/camera/hyperbolic_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/core/error.h"

namespace omnilrf::camera {
namespace {

TEST(HyperbolicCamera, BackProjectInvertsProjectOverTheMirror) {
  const HyperbolicCamera camera;
  camera.Validate();
  for (double r = 1.0; r < camera.rim_radius_px; r += 17.0) {
    for (double phi = 0.0; phi < 2.0 * std::numbers::pi; phi += 0.37) {
      const Eigen::Vector2d pixel =
          camera.centre_px + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const auto ray = camera.BackProject(pixel);
      ASSERT_TRUE(ray.has_value());
      EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
      const auto back = camera.Project(3.7 * *ray);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9) << "r = " << r << " phi = " << phi;
    }
  }
}

TEST(HyperbolicCamera, MirrorPointObeysTheLawOfReflection) {
  // Oracle: the mirror point found from the closed form reflects the incoming ray into the
  // pinhole about the surface normal (the gradient of Z²/b² − R²/a²).
  const HyperbolicCamera camera;
  const double a = camera.a_mm, b = camera.b_mm, c = camera.c_mm();
  for (double elevation_degrees : {-80.0, -45.0, -20.0, 0.0, 10.0}) {
    const double e = elevation_degrees * std::numbers::pi / 180.0;
    const Eigen::Vector3d v(std::cos(e), 0.0, std::sin(e));
    const double lambda = a * a / (b - c * v.z());
    const Eigen::Vector3d m = Eigen::Vector3d(0, 0, c) + lambda * v;  // hyperboloid centre frame
    EXPECT_NEAR(m.z() * m.z() / (b * b) - m.x() * m.x() / (a * a), 1.0, 1e-12);
    const Eigen::Vector3d normal =
        Eigen::Vector3d(-m.x() / (a * a), 0.0, m.z() / (b * b)).normalized();
    const Eigen::Vector3d incoming = -v;  // from the world point towards F
    const Eigen::Vector3d reflected = incoming - 2.0 * incoming.dot(normal) * normal;
    const Eigen::Vector3d to_pinhole = (Eigen::Vector3d(0, 0, -c) - m).normalized();
    EXPECT_NEAR((reflected - to_pinhole).norm(), 0.0, 1e-12) << elevation_degrees;
  }
}

TEST(HyperbolicCamera, PointsAtTheViewpointHeightLieOnTheThesisHorizonCircle) {
  const HyperbolicCamera camera;
  EXPECT_NEAR(camera.HorizonRadiusPx(), 308.0, 0.5);  // thesis Pixel_Radius (§5.2.2 II)
  for (double distance : {0.5, 2.0, 9.0}) {
    const auto pixel = camera.Project(Eigen::Vector3d(0.0, distance, 0.0));
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR((*pixel - camera.centre_px).norm(), camera.HorizonRadiusPx(), 1e-9);
    EXPECT_GT(pixel->y(), camera.centre_px.y());  // +Y is +v
  }
}

TEST(HyperbolicCamera, FartherFloorPointsAppearFartherOut) {
  const HyperbolicCamera camera;
  double previous = 0.0;
  for (double distance = 0.5; distance < 20.0; distance += 0.5) {
    const double r = *camera.RadiusAtElevationPx(std::atan2(-1.8, distance));
    EXPECT_GT(r, previous);
    EXPECT_LT(r, camera.HorizonRadiusPx());
    previous = r;
  }
  // The thesis' Table 5.5 suitcase (60 cm high, camera at 180 cm): 208 px at 2.48 m and 272 px
  // at 10.46 m printed; this mirror gives the same range within 20 px.
  EXPECT_NEAR(*camera.RadiusAtElevationPx(std::atan2(-1.2, 2.48)), 208.0, 20.0);
  EXPECT_NEAR(*camera.RadiusAtElevationPx(std::atan2(-1.2, 10.46)), 272.0, 5.0);
}

TEST(HyperbolicCamera, DirectionsAboveTheAsymptoteHaveNoPixel) {
  const HyperbolicCamera camera;
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.0, 0.0, 1.0)).has_value());
  EXPECT_FALSE(camera.Project(Eigen::Vector3d::Zero()).has_value());
  const double asymptote = camera.focal_length_px * camera.a_mm / camera.b_mm;
  EXPECT_FALSE(camera.BackProject(camera.centre_px + Eigen::Vector2d(asymptote + 1.0, 0.0)));
  EXPECT_TRUE(camera.BackProject(camera.centre_px + Eigen::Vector2d(asymptote - 1.0, 0.0)));
}

TEST(HyperbolicCamera, ValidateNamesTheBrokenField) {
  HyperbolicCamera camera;
  camera.rim_radius_px = 10.0;
  try {
    camera.Validate();
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("rim_radius_px"), std::string::npos);
  }
  camera = {};
  camera.a_mm = -1.0;
  EXPECT_THROW(camera.Validate(), core::InvalidOptions);
}

}  // namespace
}  // namespace omnilrf::camera
