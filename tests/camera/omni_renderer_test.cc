#include "models/camera/omni_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/core/error.h"
#include "models/world/scene_io.h"

namespace omnilrf::camera {
namespace {

cv::Vec3b At(const cv::Mat& image, const Eigen::Vector2d& pixel) {
  return image.at<cv::Vec3b>(static_cast<int>(std::lround(pixel.y())),
                             static_cast<int>(std::lround(pixel.x())));
}

TEST(OmniRenderer, SameSeedSameImageOtherSeedOtherNoise) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  const HyperbolicCamera mirror;
  const OmniRig rig;
  const cv::Mat a = RenderOmniImage(scene, {}, mirror, rig, {.seed = 5});
  const cv::Mat b = RenderOmniImage(scene, {}, mirror, rig, {.seed = 5});
  const cv::Mat c = RenderOmniImage(scene, {}, mirror, rig, {.seed = 6});
  ASSERT_EQ(a.size(), cv::Size(1024, 768));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(OmniRenderer, AWalkersHeadIsSkinColouredWhereTheRigProjectsIt) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  const std::vector<world::Walker> walkers = {
      world::Walker{.waypoints_meters = {{3.0, 0.3}, {4.0, 0.3}}}};
  const HyperbolicCamera mirror;
  const OmniRig rig;
  const cv::Mat image =
      RenderOmniImage(scene, walkers, mirror, rig, {.exposure = 1.0, .noise_stddev = 0.0});
  // The head spans 1.45–1.70 m; its front at 1.58 m faces the rig.
  const auto head = rig.ProjectWorldPoint(mirror, {3.0 - 0.09, 0.3 - 0.009, 1.58});
  ASSERT_TRUE(head.has_value());
  const cv::Vec3b skin = At(image, *head);
  EXPECT_GT(skin[2], skin[1]);  // red > green > blue
  EXPECT_GT(skin[1], skin[0]);
  // The shirt (walker 0: red) below it.
  const cv::Vec3b shirt = At(image, *rig.ProjectWorldPoint(mirror, {2.81, 0.28, 1.1}));
  EXPECT_GT(shirt[2], 2 * shirt[1]);
}

TEST(OmniRenderer, DrawsSwingingLegsAndSkinColouredHands) {
  // A walker 2.5 m ahead, seen from its left side (heading +y), mid-stride: its left shoe is a
  // third of a metre ahead of where the feet of a standing walker are, its left hand behind.
  const world::Scene scene = world::LoadScene("corridor-4f");
  const HyperbolicCamera mirror;
  const OmniRig rig;
  const auto render = [&](double amplitude) {
    const std::vector<world::Walker> walkers = {
        world::Walker::Still({.position = {2.5, 0.0},
                              .heading_radians = M_PI / 2.0,
                              .gait_phase_radians = M_PI / 2.0,
                              .gait_amplitude = amplitude})};
    return RenderOmniImage(scene, walkers, mirror, rig, {.exposure = 1.0, .noise_stddev = 0.0});
  };
  const cv::Mat walking = render(1.0), standing = render(0.0);
  const world::WalkerBody body;
  const double foot =
      body.foot_swing_meters * (body.hip_height_meters - 0.04) / body.hip_height_meters;
  const auto pixel = [&](double x, double y, double z) {
    return *rig.ProjectWorldPoint(mirror, {x, y, z});
  };
  const Eigen::Vector2d shoe_ahead = pixel(2.5 - 0.1 - 0.07, foot, 0.04);
  const Eigen::Vector2d shoe_under = pixel(2.5 - 0.1 - 0.07, 0.0, 0.04);
  const auto dark = [](const cv::Vec3b& c) { return c[0] + c[1] + c[2] < 120; };
  EXPECT_TRUE(dark(At(walking, shoe_ahead)));
  EXPECT_FALSE(dark(At(walking, shoe_under)));
  EXPECT_FALSE(dark(At(standing, shoe_ahead)));
  EXPECT_TRUE(dark(At(standing, shoe_under)));
  // The left hand, swung back, in the walker's skin tone (red > green > blue).
  const double hand =
      -body.hand_swing_meters *
      (body.shoulder_height_meters -
       (body.shoulder_height_meters - body.arm_length_meters + 0.5 * body.hand_length_meters)) /
      body.arm_length_meters;
  const cv::Vec3b skin = At(walking, pixel(2.5 - 0.245 - 0.04, hand, 0.82));
  EXPECT_GT(skin[2], skin[1]);
  EXPECT_GT(skin[1], skin[0]);
}

TEST(OmniRenderer, LampsFollowTheLightingSeedNotTheNoiseSeed) {
  // corridor-5f has ceiling lamps: their outputs are drawn from lighting_seed alone, so a
  // sequence (a new noise seed per frame) keeps its bright and dark zones.
  const world::Scene scene = world::LoadScene("corridor-5f");
  const HyperbolicCamera mirror;
  const OmniRig rig{.pose = core::Pose2(8.0, 0.0, 0.0)};
  const auto render = [&](std::uint64_t seed, std::uint64_t lighting) {
    return RenderOmniImage(scene, {}, mirror, rig,
                           {.noise_stddev = 0.0, .seed = seed, .lighting_seed = lighting});
  };
  const cv::Mat a = render(1, 1);
  EXPECT_EQ(cv::norm(a, render(2, 1), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a, render(1, 1), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, render(1, 2), cv::NORM_L1) / static_cast<double>(a.total()), 1.0);
  // A scene without lamps keeps the fixed light.
  const world::Scene no_lamps = world::LoadScene("corridor-4f");
  EXPECT_EQ(cv::norm(RenderOmniImage(no_lamps, {}, mirror, {}, {.lighting_seed = 1}),
                     RenderOmniImage(no_lamps, {}, mirror, {}, {.lighting_seed = 9}), cv::NORM_INF),
            0.0);
}

TEST(OmniRenderer, TheRotationOffsetTurnsTheImageAboutTheCentre) {
  // A wall corner straight ahead of the LRF (azimuth 0) appears at image azimuth −offset.
  const world::Scene scene = world::LoadScene("corridor-4f");
  const HyperbolicCamera mirror;
  const OmniRig rig{.rotation_offset_degrees = 4.75};
  const Eigen::Vector2d p = *rig.ProjectWorldPoint(mirror, {10.0, 0.0, 0.0});
  const double azimuth = std::atan2(p.y() - mirror.centre_px.y(), p.x() - mirror.centre_px.x());
  EXPECT_NEAR(azimuth * 180.0 / 3.14159265358979, -4.75, 1e-9);
}

TEST(OmniRenderer, TheRoundFloorBoardIsGrayInsideAndFloorOutside) {
  world::Scene scene = world::LoadScene("corridor-4f");
  AddRoundFloorBoard(&scene, Eigen::Vector2d::Zero(), 1.0);
  const HyperbolicCamera mirror;
  const OmniRig rig;
  const cv::Mat image = RenderOmniImage(scene, {}, mirror, rig, {.noise_stddev = 0.0});
  const cv::Vec3b board = At(image, *rig.ProjectWorldPoint(mirror, {0.0, 0.9, 0.0}));
  const cv::Vec3b floor = At(image, *rig.ProjectWorldPoint(mirror, {0.0, 1.1, 0.0}));
  EXPECT_LE(std::abs(board[0] - board[2]), 1);
  EXPECT_GT(floor[2] - floor[0], 10);
}

TEST(SceneCrossings, AgreeWithTheLaserRaysAtEveryHeight) {
  // Oracle: the crossings that span a height are exactly TraceRay's hits at that height.
  const world::Scene scene = world::LoadScene("corridor-4f");
  std::vector<world::Scene::Crossing> crossings;
  std::vector<sensors::SurfaceHit> hits;
  for (double angle = 0.05; angle < 6.2; angle += 0.31) {
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    scene.TraceCrossings({0.3, 0.1}, d, 40.0, &crossings);
    for (double height : {0.005, 0.5, 0.9, 2.12, 2.9}) {
      scene.TraceRay({0.3, 0.1}, d, height, 40.0, &hits);
      std::vector<double> expected, got;
      for (const auto& h : hits) expected.push_back(h.distance_meters);
      for (const auto& c : crossings) {
        if (height >= c.bottom_meters && height <= c.top_meters) got.push_back(c.distance_meters);
      }
      EXPECT_EQ(got, expected) << angle << " " << height;
    }
  }
}

TEST(OmniRenderer, BrokenOptionsNameTheField) {
  const world::Scene scene;
  try {
    RenderOmniImage(scene, {}, HyperbolicCamera{}, OmniRig{}, {.supersample = 0});
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("supersample"), std::string::npos);
  }
}

TEST(MirrorProfile, IsBrightInsideTheHyperbolaAndDarkOutside) {
  const HyperbolicCamera mirror;
  const cv::Mat profile = RenderMirrorProfile(mirror, 20.0, 20.0, {600, 500}, {300.0, 450.0});
  // Apex at z = b: row 450 − 20 b.
  const int apex_row = static_cast<int>(std::lround(450.0 - 20.0 * mirror.b_mm));
  EXPECT_GT(profile.at<std::uint8_t>(apex_row - 5, 300), 200);
  EXPECT_LT(profile.at<std::uint8_t>(apex_row + 5, 300), 40);
}

}  // namespace
}  // namespace omnilrf::camera
