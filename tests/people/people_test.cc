// Laser people detection, the tracker, CLEAR-MOT and the people-scan readers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "experiments/io/line_reader.h"
#include "experiments/io/people_scans.h"
#include "experiments/metrics/clear_mot.h"
#include "experiments/metrics/people_tracking.h"
#include "experiments/pipelines/track_people.h"
#include "models/core/error.h"
#include "models/people/laser_people.h"
#include "models/people/people_tracker.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

struct Disc {
  Eigen::Vector2d centre;
  double radius = 0.06;
};

// A 270° scan at 0.35° of a wall 5 m away with discs in front of it (default: two legs, 0.12 m
// wide, 0.3 m apart, at 2 m ahead).
sensors::LaserScan WallWithDiscs(const std::vector<Disc>& discs) {
  sensors::LaserScan scan;
  scan.angle_min = -0.75 * std::numbers::pi;
  scan.angle_increment = 2.0 * std::numbers::pi / 1024.0;
  scan.range_min = 0.03;
  scan.range_max = 11.0;
  scan.ranges.resize(768);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.BeamAngle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double r = d.x() > 0.05 ? 5.0 / d.x() : NAN;  // the wall x = 5
    if (r > 11.0) r = NAN;
    for (const Disc& disc_ : discs) {
      const Eigen::Vector2d& c = disc_.centre;
      const double b = d.dot(c), disc = b * b - c.squaredNorm() + disc_.radius * disc_.radius;
      if (disc >= 0 && b - std::sqrt(disc) < (std::isnan(r) ? 1e9 : r)) r = b - std::sqrt(disc);
    }
    scan.ranges[i] = r;
  }
  return scan;
}

std::vector<Disc> Legs(const Eigen::Vector2d& at) {
  return {{at - Eigen::Vector2d(0, 0.15)}, {at + Eigen::Vector2d(0, 0.15)}};
}

sensors::LaserScan WallWithLegs(double legs_y = 0.0) { return WallWithDiscs(Legs({2.0, legs_y})); }

TEST(LaserPeople, SegmentsAtBreakPointsAndPairsTwoLegsIntoOnePerson) {
  const sensors::LaserScan scan = WallWithLegs();
  const auto clusters = sensors::SegmentScan(scan);
  EXPECT_GE(clusters.size(), 3u);  // wall pieces and the two legs
  // The legs, and the slice of wall seen between them (as wide as a person at 5 m: clutter the
  // tracker's motion test has to remove).
  std::vector<people::PersonCandidate> near;
  for (const auto& c : people::DetectPeople(scan)) {
    if (c.range_meters < 4.0) near.push_back(c);
  }
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].legs, 2);
  EXPECT_NEAR(near[0].position.x(), 2.0, 0.08);
  EXPECT_NEAR(near[0].position.y(), 0.0, 0.03);
  EXPECT_LT(near[0].bearing_min_radians, near[0].bearing_max_radians);
}

TEST(LaserPeople, AnArmBesideATorsoJoinsItsCandidate) {
  // A 0.4 m torso at 2 m with an arm (0.08 m) swinging 0.3 m beside it, and a second person's
  // torso 0.9 m away: one candidate per person, at the torso, the first box spanning the arm.
  const sensors::LaserScan scan =
      WallWithDiscs({{{2.0, 0.0}, 0.2}, {{1.95, 0.3}, 0.04}, {{2.0, -0.9}, 0.2}});
  std::vector<people::PersonCandidate> near;
  for (const auto& c : people::DetectPeople(scan)) {
    if (c.range_meters < 4.0) near.push_back(c);
  }
  ASSERT_EQ(near.size(), 2u);
  const auto& first = near[0].position.y() > near[1].position.y() ? near[0] : near[1];
  EXPECT_NEAR(first.position.y(), 0.0, 0.05);
  EXPECT_GT(first.bearing_max_radians, std::atan2(0.28, 1.95));  // the box covers the arm
  // Without the rule the arm is a person of its own.
  people::LaserPeopleOptions off;
  off.max_arm_distance_meters = 0.0;
  int near_off = 0;
  for (const auto& c : people::DetectPeople(scan, off)) near_off += c.range_meters < 4.0 ? 1 : 0;
  EXPECT_EQ(near_off, 3);
}

TEST(LaserPeople, ALegSizedClusterWellInFrontOfATorsoIsNotItsArm) {
  // A 0.4 m torso at 2 m and, 0.4 m from its cluster's centroid but 0.3 m nearer the laser, a
  // sliver of another person (what shows of someone mostly hidden): two candidates, not one
  // person with an arm. With the depth rule off (any depth) the sliver joins the torso.
  const sensors::LaserScan scan = WallWithDiscs({{{2.0, 0.0}, 0.2}, {{1.5, 0.25}, 0.04}});
  const auto near_count = [&](const people::LaserPeopleOptions& options) {
    int n = 0;
    for (const auto& c : people::DetectPeople(scan, options)) n += c.range_meters < 4.0 ? 1 : 0;
    return n;
  };
  EXPECT_EQ(near_count({}), 2);
  people::LaserPeopleOptions any_depth;
  any_depth.max_arm_depth_meters = 10.0;
  EXPECT_EQ(near_count(any_depth), 1);
}

TEST(LaserPeople, LegHeightRulesKeepLegsInFreeSpaceAndDropWallPieces) {
  // Legs in free space, legs 0.2 m in front of the wall, and a post as wide as a torso.
  std::vector<Disc> discs = Legs({2.0, 0.0});
  for (const Disc& d : Legs({4.74, 1.5})) discs.push_back(d);
  discs.push_back({{3.0, -1.5}, 0.2});
  const sensors::LaserScan scan = WallWithDiscs(discs);
  const auto chest = people::DetectPeople(scan);
  const auto legs = people::DetectPeople(scan, people::LegHeightOptions());
  const auto count_near = [](const std::vector<people::PersonCandidate>& c, double x, double y) {
    return std::count_if(c.begin(), c.end(), [&](const people::PersonCandidate& p) {
      return (p.position - Eigen::Vector2d(x, y)).norm() < 0.3;
    });
  };
  EXPECT_EQ(count_near(chest, 2.0, 0.0), 1);
  EXPECT_GE(count_near(chest, 4.74, 1.5), 1);
  EXPECT_EQ(count_near(chest, 2.8, -1.5), 1);  // the post's front, a torso at chest height
  EXPECT_EQ(count_near(legs, 2.0, 0.0), 1);
  EXPECT_EQ(count_near(legs, 4.74, 1.5), 0);  // against the wall: no free space around it
  EXPECT_EQ(count_near(legs, 2.8, -1.5), 0);  // wider than a leg
  for (const auto& p : legs) EXPECT_LT(p.range_meters, 4.0) << p.position.transpose();
  people::LaserPeopleOptions bad = people::LegHeightOptions();
  bad.clearance_meters = -1.0;
  EXPECT_THROW(people::DetectPeople(scan, bad), core::InvalidOptions);
}

TEST(PeopleTracking, KeepsAPersonWhoStandsStillAndDropsAPost) {
  // The robot stands; a person stands at (2, 0.8) with both legs visible; a post as thin as a
  // leg stands at (2, -0.8). Both are as still as furniture: the leg pair is what tells them apart.
  std::vector<Disc> discs = Legs({2.0, 0.8});
  discs.push_back({{2.0, -0.8}, 0.05});
  std::vector<experiments::io::PeopleScan> scans(30);
  for (size_t k = 0; k < scans.size(); ++k) {
    scans[k].scan = WallWithDiscs(discs);
    scans[k].scan.time = 0.133 * static_cast<double>(k);
    scans[k].frame_id = "laser";
  }
  pipelines::PeopleTrackingOptions options;
  options.ego_motion = false;
  const auto frames = pipelines::TrackPeople(scans, options);
  const auto& last = frames.back().tracks;
  ASSERT_EQ(last.size(), 1u);
  EXPECT_NEAR(last[0].position.x(), 2.0, 0.1);
  EXPECT_NEAR(last[0].position.y(), 0.8, 0.1);
  // With the person's returns mapped like any others (no remedy), the map turns them static too.
  options.keep_people_out_of_map = false;
  options.leg_pairs_bypass_static_cue = false;
  EXPECT_TRUE(pipelines::TrackPeople(scans, options).back().tracks.empty());

  // Scoring: labels ahead (bearings within ±25°) define the annotated field of view; a track
  // behind the robot is outside it, a don't-care, but counts in the whole-scan score.
  std::vector<experiments::io::PersonLabel> labels;
  for (size_t k = 0; k < scans.size(); ++k) {
    labels.push_back({scans[k].scan.time, 7, 2.0, 0.8, static_cast<int>(k + 1)});
  }
  auto scored = frames;
  for (auto& f : scored) f.tracks.push_back({99, {-2.0, 0.5}});
  const auto score = experiments::metrics::ScorePeople(scans, pipelines::TracksPerScan(scored),
                                                       labels, "people.txt");
  EXPECT_NEAR(score.annotated_bearing_max_radians,
              std::atan2(0.8, 2.0) + 5.0 * std::numbers::pi / 180.0, 1e-9);
  EXPECT_EQ(score.mot.false_positives, 0);
  EXPECT_EQ(score.mot_whole_scan.false_positives, static_cast<int>(scans.size()));
  EXPECT_EQ(score.mot.matches + score.mot.misses, static_cast<int>(scans.size()));
}

TEST(LaserPeople, RangeGateDropsFarClusters) {
  people::LaserPeopleOptions options;
  options.max_range_meters = 1.5;
  EXPECT_TRUE(people::DetectPeople(WallWithLegs(), options).empty());
}

TEST(PeopleTracker, ConfirmsAWalkerButNotAChairLeg) {
  people::PeopleTracker tracker;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    tracker.Step(t, {Eigen::Vector2d(1.0 * t, 0.0), Eigen::Vector2d(3.0, 3.0)});
  }
  const auto reported = tracker.Reported();
  ASSERT_EQ(reported.size(), 1u);
  EXPECT_NEAR(reported[0].position.x(), 1.9, 0.1);
  EXPECT_NEAR(reported[0].velocity.x(), 1.0, 0.2);
  EXPECT_THROW(tracker.Step(0.0, {}), core::InvalidInput);
}

TEST(ClearMot, CountsMissesFalsePositivesAndIdentitySwitches) {
  using experiments::metrics::ClearMot;
  ClearMot mot(0.75);
  mot.AddFrame({{1, {0, 0}}}, {{10, {0.1, 0}}});                // match 0.1
  mot.AddFrame({{1, {0, 0}}}, {{11, {0.2, 0}}});                // match, switch 10 → 11
  mot.AddFrame({{1, {0, 0}}}, {{11, {0.3, 0}}, {12, {5, 5}}});  // match, one false positive
  mot.AddFrame({{1, {0, 0}}, {2, {3, 0}}}, {{11, {2.0, 0}}});   // both missed, one FP
  const auto& r = mot.result();
  EXPECT_EQ(r.truth_objects, 5);
  EXPECT_EQ(r.matches, 3);
  EXPECT_EQ(r.id_switches, 1);
  EXPECT_EQ(r.false_positives, 2);
  EXPECT_EQ(r.misses, 2);
  EXPECT_NEAR(r.motp_m(), 0.2, 1e-12);
  EXPECT_NEAR(r.mota(), 1.0 - 5.0 / 5.0, 1e-12);
}

std::string ScansError(const std::string& text) {
  experiments::io::LineReader reader("scans.txt", text);
  try {
    experiments::io::ReadPeopleScans(reader);
  } catch (const core::DataError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PeopleScans, ReadsNanAsNoReturnAndNamesLineAndProblem) {
  experiments::io::LineReader reader("scans.txt",
                                     "1.0 laser -1.0 0.5 0.03 11 3 1.0 nan 2.0\n"
                                     "1.2 laser -1.0 0.5 0.03 11 3 1.0 1.5 0.0\n");
  const auto scans = experiments::io::ReadPeopleScans(reader);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[0].scan.ValidCount(), 2u);
  EXPECT_EQ(scans[1].scan.ValidCount(), 2u);  // 0.0 < range_min
  EXPECT_EQ(scans[0].frame_id, "laser");
  EXPECT_THAT(ScansError("1.0 laser -1 0.5 0.03 11 3 1.0 2.0\n"),
              HasSubstr("scans.txt:1: n = 3 but the line holds 2 ranges"));
  EXPECT_THAT(ScansError("1 l -1 0.5 0.03 11 2 1 1\n2 l -1 0.5 0.03 11 3 1 1 1\n"),
              HasSubstr("scans.txt:2: beam geometry (n = 3) differs from the first scan's"));
  EXPECT_THAT(ScansError("1 l -1 0.5 0.03 11 1 x\n"), HasSubstr("range 1 = 'x'"));
  EXPECT_THAT(ScansError("2 l -1 0.5 0.03 11 1 1\n1 l -1 0.5 0.03 11 1 1\n"),
              HasSubstr("scans.txt:2: t_sec goes backwards"));
  EXPECT_THAT(ScansError("1 l -1 0.5 0.03 11 1000000000 1\n"), HasSubstr("is not a beam count"));
  EXPECT_THAT(ScansError(""), HasSubstr("scans.txt: no scan in the file"));
}

}  // namespace
}  // namespace omnilrf
