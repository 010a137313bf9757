// Laser people detection, the tracker, CLEAR-MOT and the people-scan readers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "experiments/io/line_reader.h"
#include "experiments/io/people_scans.h"
#include "experiments/metrics/clear_mot.h"
#include "models/core/error.h"
#include "models/people/laser_people.h"
#include "models/people/people_tracker.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

// A 270° scan at 0.35° of a wall 5 m away with two legs (0.12 m wide, 0.3 m apart) at 2 m ahead.
sensors::LaserScan WallWithLegs(double legs_y = 0.0) {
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
    for (const double cy : {legs_y - 0.15, legs_y + 0.15}) {  // two discs of radius 0.06 at x = 2
      const Eigen::Vector2d c(2.0, cy);
      const double b = d.dot(c), disc = b * b - c.squaredNorm() + 0.06 * 0.06;
      if (disc >= 0 && b - std::sqrt(disc) < (std::isnan(r) ? 1e9 : r)) r = b - std::sqrt(disc);
    }
    scan.ranges[i] = r;
  }
  return scan;
}

TEST(LaserPeople, SegmentsAtBreakPointsAndPairsTwoLegsIntoOnePerson) {
  const sensors::LaserScan scan = WallWithLegs();
  const auto clusters = people::SegmentScan(scan);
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

TEST(LaserPeople, RangeGateDropsFarClusters) {
  people::LaserPeopleOptions options;
  options.max_range_meters = 1.5;
  EXPECT_TRUE(people::DetectPeople(WallWithLegs(), options).empty());
}

TEST(LaserPeople, BreakPointThresholdGrowsWithRange) {
  const people::LaserPeopleOptions options;
  const double da = 2.0 * std::numbers::pi / 1024.0;
  EXPECT_LT(people::BreakPointThreshold(1.0, 1.0, da, options),
            people::BreakPointThreshold(4.0, 5.0, da, options));
  EXPECT_NEAR(people::BreakPointThreshold(0.0, 1.0, da, options), options.c0_meters, 1e-12);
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
