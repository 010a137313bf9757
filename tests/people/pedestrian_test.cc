// The simulated target-following cases and the image side of the pedestrian pipeline:
// box geometry against rendered pixels, the head/skin test on walkers and pillars, the scenario
// generator's determinism, the tracker through Case II-1, bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "experiments/pipelines/pedestrian_cases.h"
#include "models/camera/image_ops.h"
#include "models/camera/omni_renderer.h"
#include "models/core/error.h"
#include "models/people/image_confirmation.h"
#include "models/world/scene_io.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using pipelines::PedestrianCaseByName;
using pipelines::PedestrianRig;
using pipelines::RunPedestrianPipeline;
using pipelines::SimulatePedestrianCase;

TEST(ImageConfirmer, BoxContainsTheRenderedWalkersPixels) {
  const world::Scene scene = world::LoadScene("corridor-5f");
  const people::ConfirmationRig rig = PedestrianRig();
  const core::Pose2 robot(0.0, -0.5, 0.3);
  // A walker 3 m away at 20° left of the robot's heading.
  const double range = 3.0, bearing = 0.35;
  const Eigen::Vector2d centre =
      robot.TransformPoint(Eigen::Vector2d(range * std::cos(bearing), range * std::sin(bearing)));
  const std::vector<world::Walker> walkers = {
      world::Walker{.waypoints_meters = {centre, centre + Eigen::Vector2d(1e-4, 0.0)}}};
  camera::OmniRenderOptions options{.noise_stddev = 0.0};
  const cv::Mat with =
      camera::RenderOmniImage(scene, walkers, rig.camera, camera::OmniRig{.pose = robot}, options);
  const cv::Mat without =
      camera::RenderOmniImage(scene, {}, rig.camera, camera::OmniRig{.pose = robot}, options);
  people::PersonCandidate candidate;
  const double half = std::asin(0.2 / range);
  candidate.range_meters = range - 0.2;
  candidate.bearing_min_radians = bearing - half;
  candidate.bearing_max_radians = bearing + half;
  candidate.position = Eigen::Vector2d(range * std::cos(bearing), range * std::sin(bearing));
  const people::ImageConfirmer confirmer(rig);
  const people::PanoramaBox box = confirmer.Box(candidate);
  int walker_pixels = 0, inside = 0;
  for (int v = 0; v < with.rows; ++v) {
    for (int u = 0; u < with.cols; ++u) {
      if (with.at<cv::Vec3b>(v, u) == without.at<cv::Vec3b>(v, u)) continue;
      ++walker_pixels;
      inside += box.Contains(Eigen::Vector2d(u, v), rig.camera.centre_px) ? 1 : 0;
    }
  }
  ASSERT_GT(walker_pixels, 300);  // a slim body: two legs, arms, torso, head
  EXPECT_GE(inside, 0.97 * walker_pixels) << inside << " of " << walker_pixels;
  // And the box is not much larger than the walker (a 0.6 m × 2 m frame at most).
  EXPECT_LT(box.azimuth_span_degrees, 2.0 * 180.0 / M_PI * std::atan(0.3 / (range - 0.2)) + 1.0);
}

TEST(OmniRenderer, MaskedRenderTracesOnlyTheMaskWithTheFullImagesValues) {
  const world::Scene scene = world::LoadScene("corridor-5f");
  const camera::HyperbolicCamera mirror;
  const camera::OmniRig rig{.pose = core::Pose2(1.0, -0.5, 0.0)};
  camera::OmniRenderOptions options{.seed = 3};
  const cv::Mat full = camera::RenderOmniImage(scene, {}, mirror, rig, options);
  options.render_mask = cv::Mat::zeros(mirror.height_px, mirror.width_px, CV_8UC1);
  const cv::Rect region(600, 300, 80, 60);
  options.render_mask(region).setTo(255);
  const cv::Mat masked = camera::RenderOmniImage(scene, {}, mirror, rig, options);
  EXPECT_EQ(cv::norm(full(region), masked(region), cv::NORM_INF), 0.0);
  cv::Mat outside = masked.clone();
  outside(region).setTo(cv::Scalar::all(0));
  EXPECT_EQ(cv::countNonZero(outside.reshape(1)), 0);
  options.render_mask = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_THROW(camera::RenderOmniImage(scene, {}, mirror, rig, options), core::InvalidOptions);
}

TEST(Panorama, RegionIsTheSameCropOfTheFullUnwrap) {
  cv::Mat image(768, 1024, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  const camera::PanoramaOptions options;
  const cv::Mat full = camera::UnwrapPanorama(image, options);
  const cv::Rect region(100, 40, 57, 90);
  const cv::Mat part = camera::UnwrapPanoramaRegion(image, options, region);
  EXPECT_EQ(cv::norm(full(region), part, cv::NORM_INF), 0.0);
}

TEST(ImageConfirmer, AcceptsRenderedWalkersAndRejectsPillarsAndThePlant) {
  auto c = PedestrianCaseByName("case-2-2");
  c.frames = 24;  // both walkers in view, the robot passing pillar-1 and the plant behind
  const auto frames = SimulatePedestrianCase(c);
  const auto result = RunPedestrianPipeline(c, frames);
  int people = 0, confirmed_people = 0, others = 0, confirmed_others = 0;
  for (const auto& f : result.frames) {
    for (const auto& cr : f.candidates) {
      if (cr.candidate.range_meters > 8.0) continue;
      if (cr.walker >= 0) {
        ++people;
        confirmed_people += cr.detected ? 1 : 0;
      } else {
        ++others;
        confirmed_others += cr.detected ? 1 : 0;
        // Pillars and the plant never pass; a wall fragment in front of a beige poster or a
        // pale door frame (the corridor's skin-coloured distractors) may.
        if (cr.detected) {
          EXPECT_GE(std::abs(cr.world.y()), 1.95) << "confirmed at " << cr.world.transpose();
        }
      }
    }
  }
  EXPECT_GT(others, 10);
  EXPECT_LE(confirmed_others, 0.05 * others) << confirmed_others << " of " << others;
  ASSERT_GT(people, 30);
  // Measured 60 of 74 with bodies: a walker's arm often forms a laser cluster of its own whose
  // narrow box holds no head, and from behind the head circle is mostly hair.
  EXPECT_GE(confirmed_people, 0.75 * people) << confirmed_people << " of " << people;
}

// The skin test of the confirmer (brightness-normalised Cb/Cr in the default box) on the faces
// the renderer draws for each tone of the Monk scale, under the corridor's lamps: a walker 2.5 m
// ahead facing the robot. Returns the share of face pixels that pass and the mean Cb, Cr.
struct FaceSkin {
  double passing = 0.0, cb = 0.0, cr = 0.0;
};
FaceSkin RenderedFaceSkin(const camera::Bgr& tone, std::uint64_t seed) {
  const world::Scene scene = world::LoadScene("corridor-5f");
  const people::ConfirmationRig rig = PedestrianRig();
  const core::Pose2 robot(6.0, -0.3, 0.0);
  const world::Walker walker = world::Walker::Still(
      {.position = Eigen::Vector2d(8.5, -0.3), .heading_radians = M_PI, .gait_amplitude = 0.0});
  camera::OmniRenderOptions options{.seed = seed};
  options.walker_skin = {tone};
  const std::vector<world::Walker> walkers = {walker};
  const cv::Mat image =
      camera::RenderOmniImage(scene, walkers, rig.camera, camera::OmniRig{.pose = robot}, options);
  const people::SkinOptions skin = people::ImageConfirmationOptions{}.skin;
  FaceSkin out;
  int n = 0;
  for (double z = 1.47; z <= 1.60; z += 0.01) {
    for (double lateral = -0.05; lateral <= 0.05; lateral += 0.01) {
      const auto pixel = camera::OmniRig{.pose = robot}.ProjectWorldPoint(
          rig.camera, Eigen::Vector3d(8.5 - 0.099, -0.3 + lateral, z));
      if (!pixel) continue;
      const cv::Vec3b bgr = image.at<cv::Vec3b>(static_cast<int>(std::lround(pixel->y())),
                                                static_cast<int>(std::lround(pixel->x())));
      const double m = std::max({bgr[0], bgr[1], bgr[2]});
      const auto q = [m](double v) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(v * 255.0 / m, 0.0, 255.0)));
      };
      const people::YCbCr c = people::ToYCbCr(q(bgr[2]), q(bgr[1]), q(bgr[0]));
      out.passing += people::IsSkin(c, skin) ? 1.0 : 0.0;
      out.cb += c.cb;
      out.cr += c.cr;
      ++n;
    }
  }
  out.passing /= n;
  out.cb /= n;
  out.cr /= n;
  return out;
}

TEST(OmniRenderer, MidAndDarkSkinTonesRenderInsideTheSkinBoxPaleOnesBelowItsCr) {
  const people::SkinOptions box = people::ImageConfirmationOptions{}.skin;
  for (const int monk : {6, 7, 8}) {
    const FaceSkin face = RenderedFaceSkin(camera::MonkSkinTone(monk), 7);
    EXPECT_GE(face.passing, 0.6) << "Monk " << monk << ": Cb " << face.cb << " Cr " << face.cr;
  }
  // A measured limit of the detector, reported and not tuned away: the default box's
  // Cr >= 145 (Chai & Ngan's 133 raised to reject the off-white walls) leaves out the pale
  // tones (Monk 1-4) that Chai & Ngan's own range keeps. Should the box change, this says so.
  for (const int monk : {1, 2, 3, 4}) {
    const FaceSkin face = RenderedFaceSkin(camera::MonkSkinTone(monk), 7);
    EXPECT_LT(face.cr, box.cr_min) << "Monk " << monk;
    if (monk > 1) {
      EXPECT_GT(face.cr, 133.0) << "Monk " << monk;
    }
  }
}

TEST(PedestrianCases, SimulationIsDeterministic) {
  auto c = PedestrianCaseByName("case-1");
  c.frames = 3;
  const auto a = SimulatePedestrianCase(c);
  const auto b = SimulatePedestrianCase(c);
  ASSERT_EQ(a.size(), 3u);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].scan.ranges, b[k].scan.ranges);
    EXPECT_EQ(cv::norm(a[k].image, b[k].image, cv::NORM_INF), 0.0);
    EXPECT_EQ(a[k].robot.x(), b[k].robot.x());
  }
}

TEST(TargetTracker, KeepsTheTargetThroughCaseTwoOne) {
  auto c = PedestrianCaseByName("case-2-1");
  // The whole case: hidden behind pillar-3 from ~frame 73, reappears with the other at ~101.
  const auto frames = SimulatePedestrianCase(c);
  const auto result = RunPedestrianPipeline(c, frames);
  EXPECT_EQ(result.tracking.fp, 0);
  EXPECT_GE(result.tracking.tn, 15);  // the hidden frames are reported as hidden
  // Measured about 0.81 with bodies and lamps (0.97 with pillars for walkers): while both are
  // hidden the held estimate drifts to the bay's back, about a metre from where the target
  // steps out, and the target is taken up again only some 25 frames later (~frame 128).
  EXPECT_GE(result.tracking.Accuracy(), 0.75);
  EXPECT_TRUE(result.frames.back().target_correct);
}

TEST(PedestrianPipeline, ATrackConfirmedOnceKeepsAHeadWithoutSkinButNotStructure) {
  const auto c = PedestrianCaseByName("case-1");
  pipelines::PedestrianPipeline pipeline(c, PedestrianRig());
  const core::Pose2 pose(1.0, 0.5, 0.3);
  // One candidate walking 0.1 m per frame; `reason` is what this frame's image test said.
  const auto frame_with = [&](int k, people::ConfirmationReason reason, bool structure) {
    pipelines::FrameResult fr;
    pipelines::CandidateResult cr;
    cr.candidate.position = Eigen::Vector2d(2.0 + 0.1 * k, 0.0);
    cr.candidate.range_meters = cr.candidate.position.norm();
    cr.confirmation.reason = reason;
    cr.confirmation.confirmed = reason == people::ConfirmationReason::kConfirmed;
    cr.detected = cr.confirmation.confirmed;
    cr.static_structure = structure;
    fr.candidates.push_back(cr);
    pipelines::PedestrianFrame frame;
    frame.time_seconds = 0.15 * k;
    pipeline.ConfirmByTracks(frame, pose, &fr);
    return fr.candidates[0];
  };
  using R = people::ConfirmationReason;
  EXPECT_FALSE(frame_with(0, R::kNoSkin, false).detected);  // never confirmed: the thesis' rule
  EXPECT_TRUE(frame_with(1, R::kConfirmed, false).detected);
  const auto behind = frame_with(2, R::kNoSkin, false);  // walking away: hair, no face
  EXPECT_TRUE(behind.detected);
  EXPECT_TRUE(behind.track_confirmed);
  EXPECT_FALSE(frame_with(3, R::kNoHead, false).detected);  // no head: not carried on
  EXPECT_FALSE(frame_with(4, R::kNoSkin, true).detected);   // on the static map
  EXPECT_TRUE(frame_with(5, R::kNoSkin, false).detected);   // still the same track
  // A confirmed track that stands still (a track slid onto a pillar) keeps it only 2 s.
  pipelines::PedestrianPipeline still(c, PedestrianRig());
  for (int k = 0; k < 30; ++k) {
    pipelines::FrameResult fr;
    pipelines::CandidateResult cr;
    cr.candidate.position = Eigen::Vector2d(3.0, 1.0);
    cr.confirmation.reason = k == 0 ? R::kConfirmed : R::kNoSkin;
    cr.detected = k == 0;
    fr.candidates.push_back(cr);
    pipelines::PedestrianFrame frame;
    frame.time_seconds = 0.15 * k;
    still.ConfirmByTracks(frame, pose, &fr);
    EXPECT_EQ(fr.candidates[0].detected, frame.time_seconds <= 2.0 + 1e-9) << "frame " << k;
  }
  // Off: the per-frame rule.
  pipelines::PedestrianPipelineOptions off;
  off.track_confirmation = false;
  pipelines::PedestrianPipeline thesis(c, PedestrianRig(), off);
  for (int k = 0; k < 3; ++k) {
    pipelines::FrameResult fr;
    pipelines::CandidateResult cr;
    cr.candidate.position = Eigen::Vector2d(2.0 + 0.1 * k, 0.0);
    cr.confirmation.reason = k == 0 ? R::kConfirmed : R::kNoSkin;
    cr.detected = k == 0;
    fr.candidates.push_back(cr);
    pipelines::PedestrianFrame frame;
    frame.time_seconds = 0.15 * k;
    thesis.ConfirmByTracks(frame, pose, &fr);
    EXPECT_EQ(fr.candidates[0].detected, k == 0);
  }
}

TEST(PedestrianBadInput, WrongImageSizeIsAClearError) {
  const people::ImageConfirmer confirmer(PedestrianRig());
  people::PersonCandidate candidate{.position = {2.0, 0.0},
                                    .range_meters = 2.0,
                                    .bearing_min_radians = -0.1,
                                    .bearing_max_radians = 0.1};
  const cv::Mat small(480, 640, CV_8UC3, cv::Scalar::all(0));
  try {
    confirmer.Confirm(small, candidate);
    FAIL() << "no error";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1024x768"), std::string::npos) << e.what();
  }
  const cv::Mat gray(768, 1024, CV_8UC1, cv::Scalar::all(0));
  EXPECT_THROW(confirmer.Confirm(gray, candidate), core::InvalidInput);
}

TEST(PedestrianBadInput, UnknownScenarioListsTheKnownOnes) {
  OMNILRF_REQUIRE_PROGRAM();
  try {
    PedestrianCaseByName("case-3");
    FAIL() << "no error";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("case-2-1"), std::string::npos) << e.what();
  }
  const auto scratch = testing::ScratchDir("pedestrian_bad_scenario");
  const auto run = testing::RunOmnilrf(
      "track --scenario case-3 --out '" + (scratch / "out").string() + "'", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("known: case-1"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

}  // namespace
}  // namespace omnilrf
