// Unit tests of the passes of ReadCarmenLog (experiments/io/carmen_log_passes.h), one pass at a
// time on small records built in memory; the reader as a whole is tested in io_test.cc.
#include "experiments/io/carmen_log_passes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "models/core/error.h"

namespace omnilrf::experiments::io::carmen {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

CarmenLaserRecord Laser(std::vector<double> ranges, const core::Pose2& reported = {},
                        double time = 0.0) {
  CarmenLaserRecord record;
  record.scan.ranges = std::move(ranges);
  record.reported_pose = reported;
  record.odometry_pose = reported;
  record.timestamp_seconds = time;
  return record;
}

CarmenOdometryRecord Odom(const core::Pose2& pose, double time) {
  CarmenOdometryRecord record;
  record.pose = pose;
  record.timestamp_seconds = time;
  return record;
}

// The record parsed from one line, as ParseLines would hand it over.
template <typename Parse>
auto ParseOne(const std::string& line, Parse parse) {
  LineReader reader("test.log", line);
  std::string_view text;
  EXPECT_TRUE(reader.Next(&text));
  std::vector<std::string_view> fields;
  SplitFields(text, &fields);
  return parse(reader, fields);
}

TEST(CarmenParseFlaser, ReadsRangesPosesAndTimesAndSetsTheGeometry) {
  const CarmenLaserRecord r =
      ParseOne("FLASER 3 1 2 inf 4 5 0.5 4.1 5.1 0.6 12.5 host 13.5", ParseFlaser);
  EXPECT_EQ(r.kind, CarmenLaserKind::kFlaser);
  EXPECT_EQ(r.line, 1);
  EXPECT_THAT(r.scan.ranges, ElementsAre(1.0, 2.0, kInf));
  EXPECT_TRUE(r.reported_pose.IsApprox(core::Pose2(4, 5, 0.5)));
  EXPECT_TRUE(r.laser_pose.IsApprox(r.reported_pose));
  EXPECT_TRUE(r.odometry_pose.IsApprox(core::Pose2(4.1, 5.1, 0.6)));
  EXPECT_DOUBLE_EQ(r.timestamp_seconds, 12.5);
  EXPECT_DOUBLE_EQ(r.logger_timestamp_seconds, 13.5);
  EXPECT_DOUBLE_EQ(r.scan.angle_increment, std::numbers::pi / 2.0);
  EXPECT_FALSE(r.declared_max_range_meters.has_value());
}

TEST(CarmenParseRobotLaser1, UsesItsOwnGeometryAndTheFieldOfViewWhenTheResolutionIsZero) {
  // type start fov resolution max accuracy mode n r.. m rem.. laser(3) robot(3) tv rv fs ss ta
  // timestamp host logger
  const CarmenLaserRecord r = ParseOne(
      "ROBOTLASER1 0 -1.5 3.0 0 30 0.01 0 3 1 2 3 1 0.7 0.1 0.2 0.3 1 2 3 0 0 0 0 0 7.5 h 7.6",
      ParseRobotLaser1);
  EXPECT_EQ(r.kind, CarmenLaserKind::kRobotLaser1);
  EXPECT_DOUBLE_EQ(r.scan.angle_min, -1.5);
  EXPECT_DOUBLE_EQ(r.scan.angle_increment, 1.5);
  ASSERT_TRUE(r.declared_max_range_meters.has_value());
  EXPECT_DOUBLE_EQ(*r.declared_max_range_meters, 30.0);
  EXPECT_TRUE(r.laser_pose.IsApprox(core::Pose2(0.1, 0.2, 0.3)));
  EXPECT_TRUE(r.reported_pose.IsApprox(core::Pose2(1, 2, 3)));
  EXPECT_TRUE(r.odometry_pose.IsApprox(r.reported_pose));
  EXPECT_DOUBLE_EQ(r.timestamp_seconds, 7.5);
}

TEST(CarmenParseOdom, NamesTheFieldThatIsNotANumber) {
  const CarmenOdometryRecord r = ParseOne("ODOM 1 2 0.5 0.2 0.1 0.05 3.5 h 3.6", ParseOdom);
  EXPECT_TRUE(r.pose.IsApprox(core::Pose2(1, 2, 0.5)));
  EXPECT_DOUBLE_EQ(r.rotational_velocity_radians_per_second, 0.1);
  EXPECT_DOUBLE_EQ(r.acceleration_meters_per_second2, 0.05);
  try {
    ParseOne("ODOM 1 2 x 0.2 0.1 0.05 3.5 h 3.6", ParseOdom);
    FAIL();
  } catch (const core::DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.log:1: ODOM field 4 (theta) = 'x' is not a number"));
  }
}

TEST(CarmenIsOdometryAnchor, NeedsALaserJustBeforeAZeroOrCorruptClockAndTheSamePose) {
  const CarmenLaserRecord laser = Laser({1.0}, core::Pose2(1, 2, 0.3), 100.0);
  EXPECT_TRUE(IsOdometryAnchor(Odom(core::Pose2(1, 2, 0.3), 0.0), &laser, 5.0));
  EXPECT_TRUE(IsOdometryAnchor(Odom(core::Pose2(1, 2, 0.3), 5.33), &laser, 5.0));
  EXPECT_FALSE(IsOdometryAnchor(Odom(core::Pose2(1, 2, 0.3), 96.0), &laser, 5.0));
  EXPECT_FALSE(IsOdometryAnchor(Odom(core::Pose2(1, 2, 0.31), 0.0), &laser, 5.0));
  EXPECT_FALSE(IsOdometryAnchor(Odom(core::Pose2(1, 2, 0.3), 0.0), nullptr, 5.0));
}

TEST(CarmenParseLines, CountsEveryKindOfLineAndDropsAnchors) {
  LineReader reader("test.log",
                    "# comment\n"
                    "\n"
                    "PARAM robot_front_laser_max 40 h 0\n"
                    "ODOM 0 0 0 0 0 0 1.0 h 1.0\n"
                    "FLASER 2 1 2 1 0 0 1 0 0 2.0 h 2.0\n"
                    "ODOM 1 0 0 0 0 0 0 h 0\n"
                    "NEFF 3\n"
                    "ODOM 1.5 0 0 0 0 0 3.0 h 3.0\n"
                    "FLASER 2 1 2 2 0 0 2 0 0 3.0 h 3.0\n");
  CarmenLog log;
  const LineIndex index = ParseLines(reader, 5.0, &log);
  EXPECT_EQ(log.lines, 9u);
  EXPECT_EQ(log.comment_lines, 1u);
  EXPECT_EQ(log.blank_lines, 1u);
  EXPECT_EQ(log.params.at("robot_front_laser_max"), "40");
  EXPECT_EQ(log.skipped_messages.at("NEFF"), 1u);
  EXPECT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.odometry.size(), 2u);
  EXPECT_EQ(log.odometry_anchor_lines_dropped, 1u);
  ASSERT_EQ(index.anchors.size(), 1u);
  EXPECT_EQ(index.anchors[0].first, 1u);
  EXPECT_TRUE(index.anchors[0].second.IsApprox(core::Pose2(1, 0, 0)));
  EXPECT_THAT(index.odometry_before_scan, ElementsAre(1u, 2u));
  EXPECT_FALSE(index.has_robot_laser);
}

TEST(CarmenKeepLaserMessages, PrefersRobotLaser1AndCountsWhatItDrops) {
  using enum CarmenLaserMessages;
  EXPECT_TRUE(KeepsLaserMessage(kPreferRobotLaser1, false, CarmenLaserKind::kFlaser));
  EXPECT_FALSE(KeepsLaserMessage(kPreferRobotLaser1, true, CarmenLaserKind::kFlaser));
  EXPECT_TRUE(KeepsLaserMessage(kPreferRobotLaser1, true, CarmenLaserKind::kRobotLaser1));
  EXPECT_FALSE(KeepsLaserMessage(kFlaserOnly, false, CarmenLaserKind::kRobotLaser1));
  EXPECT_FALSE(KeepsLaserMessage(kRobotLaser1Only, false, CarmenLaserKind::kFlaser));
  EXPECT_TRUE(KeepsLaserMessage(kBoth, true, CarmenLaserKind::kFlaser));

  CarmenLog log;
  log.scans = {Laser({1.0}), Laser({2.0}), Laser({3.0})};
  log.scans[1].kind = CarmenLaserKind::kRobotLaser1;
  LineIndex index{.odometry_before_scan = {0, 1, 2}, .has_robot_laser = true};
  KeepLaserMessages(kPreferRobotLaser1, &index, &log);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.scans[0].scan.ranges[0], 2.0);
  EXPECT_THAT(index.odometry_before_scan, ElementsAre(1u));
  EXPECT_EQ(log.skipped_messages.at("FLASER"), 2u);
}

TEST(CarmenReadDeclaredMaxRange, TakesAPositiveNumberAndWarnsAboutAnythingElse) {
  CarmenLog good;
  good.params["robot_front_laser_max"] = "81.9";
  ReadDeclaredMaxRange(&good);
  EXPECT_EQ(good.declared_max_range_meters, 81.9);
  EXPECT_TRUE(good.warnings.empty());

  CarmenLog bad;
  bad.params["robot_front_laser_max"] = "-1";
  ReadDeclaredMaxRange(&bad);
  EXPECT_FALSE(bad.declared_max_range_meters.has_value());
  EXPECT_THAT(bad.warnings, ElementsAre("PARAM robot_front_laser_max = '-1' is not a positive "
                                        "number; ignored"));

  CarmenLog none;
  ReadDeclaredMaxRange(&none);
  EXPECT_FALSE(none.declared_max_range_meters.has_value());
  EXPECT_TRUE(none.warnings.empty());
}

TEST(CarmenDetectNoReturnCode, NeedsTheLargestRangeOftenEnough) {
  const std::vector<CarmenLaserRecord> scans = {Laser({1.0, 81.83, kInf}), Laser({81.83, 2.0}),
                                                Laser({81.83})};
  EXPECT_EQ(DetectNoReturnCode(scans, 3), 81.83);
  EXPECT_FALSE(DetectNoReturnCode(scans, 4).has_value());
  EXPECT_FALSE(DetectNoReturnCode({Laser({kInf})}, 1).has_value());
}

TEST(CarmenNoReturnThresholdFor, FollowsTheDocumentedPrecedence) {
  CarmenReadOptions options;
  CarmenLog log;
  CarmenLaserRecord record = Laser({1.0});
  EXPECT_EQ(NoReturnThresholdFor(options, log, record).source, NoReturnSource::kNone);
  EXPECT_EQ(NoReturnThresholdFor(options, log, record).meters, kInf);
  log.declared_max_range_meters = 40.0;
  EXPECT_EQ(NoReturnThresholdFor(options, log, record).source, NoReturnSource::kParam);
  record.declared_max_range_meters = 30.0;
  EXPECT_EQ(NoReturnThresholdFor(options, log, record).source, NoReturnSource::kRobotLaser1Field);
  log.detected_no_return_code_meters = 81.83;
  EXPECT_EQ(NoReturnThresholdFor(options, log, record).source, NoReturnSource::kDetected);
  options.max_range_meters = 20.0;
  const NoReturnThreshold option = NoReturnThresholdFor(options, log, record);
  EXPECT_EQ(option.source, NoReturnSource::kOption);
  EXPECT_EQ(option.meters, 20.0);
}

TEST(CarmenApplyNoReturnThreshold, MarksBeamsAtTheCodeAndFinishesEachScan) {
  CarmenLog log;
  log.scans = {Laser({1.0, 50.0, kInf}, {}, 4.0), Laser({50.0, 50.0, 3.0}, {}, 5.0)};
  CarmenReadOptions options;
  options.min_range_meters = 0.02;
  ApplyNoReturnThreshold(options, &log);
  EXPECT_EQ(log.detected_no_return_code_meters, 50.0);
  EXPECT_EQ(log.no_return_source, NoReturnSource::kDetected);
  EXPECT_EQ(log.no_return_threshold_meters, 50.0);
  EXPECT_EQ(log.no_return_beams, 4u);
  EXPECT_EQ(log.total_beams, 6u);
  EXPECT_THAT(log.scans[0].scan.ranges, ElementsAre(1.0, kInf, kInf));
  EXPECT_EQ(log.scans[0].scan.range_max, std::nextafter(50.0, 0.0));
  EXPECT_EQ(log.scans[0].scan.range_min, 0.02);
  EXPECT_EQ(log.scans[1].scan.time, 5.0);
}

TEST(CarmenApplyNoReturnThreshold, TakesTheLogThresholdFromRobotLaser1FieldsWhenNothingElse) {
  CarmenLog log;
  log.scans = {Laser({1.0, 2.0, 30.0})};
  log.scans[0].declared_max_range_meters = 30.0;
  ApplyNoReturnThreshold(CarmenReadOptions{.min_no_return_repeats = 2}, &log);
  EXPECT_EQ(log.no_return_source, NoReturnSource::kRobotLaser1Field);
  EXPECT_EQ(log.no_return_threshold_meters, 30.0);
  EXPECT_EQ(log.scans[0].scan.ranges[2], kInf);
}

TEST(CarmenRechainOdometry, KeepsTheMotionBetweenLinesAndDropsTheJumpAtEachAnchor) {
  std::vector<CarmenOdometryRecord> odometry = {Odom(core::Pose2(0, 0, 0), 1.0),
                                                Odom(core::Pose2(1, 0, 0), 2.0),
                                                Odom(core::Pose2(5.5, 0, 0), 3.0)};
  EXPECT_FALSE(RechainOdometry({}, &odometry));
  EXPECT_TRUE(odometry[2].pose.IsApprox(core::Pose2(5.5, 0, 0)));
  // The anchor before record 2 says the robot was at 5 when record 2 (5.5) was written.
  EXPECT_TRUE(RechainOdometry({{2, core::Pose2(5, 0, 0)}}, &odometry));
  EXPECT_TRUE(odometry[0].pose.IsApprox(core::Pose2(0, 0, 0)));
  EXPECT_TRUE(odometry[1].pose.IsApprox(core::Pose2(1, 0, 0)));
  EXPECT_TRUE(odometry[2].pose.IsApprox(core::Pose2(1.5, 0, 0), 1e-12, 1e-12));
}

TEST(CarmenChooseOdometrySource, SwitchesToOdomLinesOnlyWhenTheFieldsRepeatTheReportedPose) {
  CarmenLog log;
  log.scans = {Laser({1.0}, core::Pose2(9, 9, 0), 1.0), Laser({1.0}, core::Pose2(8, 8, 0), 2.0)};
  log.odometry = {Odom(core::Pose2(0, 0, 0), 1.0), Odom(core::Pose2(1, 0, 0), 2.0)};
  log.odometry_track = OdometryTrack(log.odometry);
  EXPECT_TRUE(UsesOdomLines(OdometrySource::kAuto, log));
  EXPECT_FALSE(UsesOdomLines(OdometrySource::kRecordFields, log));
  ChooseOdometrySource(OdometrySource::kAuto, {0, 1}, &log);
  EXPECT_TRUE(log.odometry_from_odom_lines);
  EXPECT_TRUE(log.scans[0].odometry_pose.IsApprox(core::Pose2(0, 0, 0)));
  EXPECT_TRUE(log.scans[1].odometry_pose.IsApprox(core::Pose2(1, 0, 0)));

  CarmenLog own_fields;
  own_fields.scans = {Laser({1.0}, core::Pose2(9, 9, 0))};
  own_fields.scans[0].odometry_pose = core::Pose2(7, 7, 0);
  own_fields.odometry_track = OdometryTrack(log.odometry);
  EXPECT_FALSE(UsesOdomLines(OdometrySource::kAuto, own_fields));
  EXPECT_TRUE(UsesOdomLines(OdometrySource::kOdomLines, own_fields));
}

TEST(CarmenChooseOdometrySource, FollowsFileOrderInARechainedLog) {
  CarmenLog log;
  log.scans = {Laser({1.0}, {}, 2.0)};
  log.odometry = {Odom(core::Pose2(0, 0, 0), 2.0), Odom(core::Pose2(0, 0, 0.5), 2.0)};
  log.odometry_track = OdometryTrack(log.odometry);
  log.odometry_rechained = true;
  ChooseOdometrySource(OdometrySource::kOdomLines, {2}, &log);
  EXPECT_TRUE(log.scans[0].odometry_pose.IsApprox(core::Pose2(0, 0, 0.5)));
}

TEST(CarmenChooseOdometrySource, RefusesOdomLinesWhenThereAreNone) {
  CarmenLog log;
  log.path = "x.log";
  log.scans = {Laser({1.0})};
  try {
    ChooseOdometrySource(OdometrySource::kOdomLines, {0}, &log);
    FAIL();
  } catch (const core::DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr("odometry from ODOM lines requested, but the log has none"));
  }
}

TEST(CarmenAddOdometryWarnings, NotesAnchorsCorruptClocksAndTheAutomaticSwitch) {
  CarmenLog log;
  AddOdometryWarnings(OdometrySource::kAuto, &log);
  EXPECT_TRUE(log.warnings.empty());
  log.odometry_anchor_lines_dropped = 2;
  log.odometry_bad_time_dropped = 1;
  log.odometry_from_odom_lines = true;
  AddOdometryWarnings(OdometrySource::kAuto, &log);
  ASSERT_EQ(log.warnings.size(), 3u);
  EXPECT_THAT(log.warnings[0], HasSubstr("2 ODOM anchor lines"));
  EXPECT_THAT(log.warnings[1], HasSubstr("1 ODOM records with a corrupt timestamp"));
  EXPECT_THAT(log.warnings[2], HasSubstr("odometry taken from the ODOM lines"));
  CarmenLog asked;
  asked.odometry_from_odom_lines = true;
  AddOdometryWarnings(OdometrySource::kOdomLines, &asked);
  EXPECT_TRUE(asked.warnings.empty());
}

TEST(CarmenCheckTimeOrder, NamesTheFirstThreeBackwardScansAndCountsTheRest) {
  CarmenLog log;
  log.path = "t.log";
  for (const double t : {5.0, 4.0, 3.0, 2.0, 1.0}) {
    log.scans.push_back(Laser({1.0}, {}, t));
    log.scans.back().line = static_cast<int>(log.scans.size());
  }
  log.odometry = {Odom({}, 2.0), Odom({}, 1.0)};
  CheckTimeOrder(&log);
  EXPECT_EQ(log.scan_time_backwards, 4u);
  EXPECT_EQ(log.odometry_time_backwards, 1u);
  EXPECT_THAT(log.warnings, ElementsAre("t.log:2: scan timestamp goes backwards by 1 s",
                                        "t.log:3: scan timestamp goes backwards by 1 s",
                                        "t.log:4: scan timestamp goes backwards by 1 s",
                                        "4 scan timestamps go backwards in all",
                                        "1 ODOM timestamps go backwards"));
}

}  // namespace
}  // namespace omnilrf::experiments::io::carmen
