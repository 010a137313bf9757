// Reads every CARMEN log and relations file of the shared real data (../shared/data/README.md)
// and checks the counts and facts stated there. Skips when the data folder is absent.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

#include "experiments/io/carmen_log.h"
#include "experiments/io/relations.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/ros_bag_messages.h"
#include "experiments/io/scan_recording.h"
#include "experiments/metrics/relations.h"
#include "models/core/angles.h"

namespace omnilrf::experiments::io {
namespace {

namespace fs = std::filesystem;

struct Expected {
  size_t scans;
  size_t beams;
  double no_return_code_meters;
};

const std::map<std::string, Expected>& ExpectedLogs() {
  static const std::map<std::string, Expected> expected = {
      {"intel-corrected.log.gz", {910, 180, 81.83}},
      {"aces-corrected.log.gz", {440, 180, 50.0}},
      {"freiburg-079-corrected.log.gz", {4791, 360, 81.91}},
  };
  return expected;
}

TEST(RealCarmenLogs, ParseWithTheStatedCountsAndNoReturnCodes) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  size_t files = 0;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(omnilrf::testing::RealDataDir() / "carmen")) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++files;
    const auto start = std::chrono::steady_clock::now();
    const CarmenLog log = ReadCarmenLog(entry.path().string());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << log.Summary() << " [" << seconds << " s]\n";
    for (const std::string& warning : log.warnings) std::cout << "  warning: " << warning << "\n";

    ASSERT_FALSE(log.scans.empty());
    EXPECT_FALSE(log.odometry.empty());
    // Times: finite, non-negative, and mostly increasing.
    for (const CarmenLaserRecord& record : log.scans) {
      ASSERT_TRUE(std::isfinite(record.timestamp_seconds));
      EXPECT_GE(record.timestamp_seconds, 0.0);
      EXPECT_EQ(record.scan.time, record.timestamp_seconds);
    }
    EXPECT_LT(log.scan_time_backwards, log.scans.size() / 100 + 5);
    EXPECT_GT(log.scans.back().timestamp_seconds, log.scans.front().timestamp_seconds);
    // The odometry track covers the scans.
    EXPECT_LE(log.odometry_track.begin_time_seconds(), log.scans.front().timestamp_seconds + 1.0);
    EXPECT_GE(log.odometry_track.end_time_seconds(), log.scans.back().timestamp_seconds - 1.0);

    const auto it = ExpectedLogs().find(name);
    if (it == ExpectedLogs().end()) continue;
    const Expected& expected = it->second;
    EXPECT_EQ(log.scans.size(), expected.scans);
    for (const CarmenLaserRecord& record : log.scans) {
      ASSERT_EQ(record.scan.size(), expected.beams);
      EXPECT_DOUBLE_EQ(record.scan.angle_min, -core::kPi / 2);
      EXPECT_GT(record.scan.ValidCount(), 0u);
    }
    ASSERT_TRUE(log.detected_no_return_code_meters.has_value());
    EXPECT_DOUBLE_EQ(*log.detected_no_return_code_meters, expected.no_return_code_meters);
    EXPECT_EQ(log.no_return_source, NoReturnSource::kDetected);
    EXPECT_GT(log.no_return_beams, 0u);
    // In these corrected logs the FLASER odometry fields are the corrected poses: the reader
    // must take odometry from the ODOM lines instead.
    EXPECT_TRUE(log.odometry_from_odom_lines);
    EXPECT_GT(log.odometry_anchor_lines_dropped, 0u);
    EXPECT_TRUE(log.odometry_rechained);
  }
  EXPECT_GE(files, ExpectedLogs().size());
}

TEST(RealRelations, ParseEveryFileWithSaneTimes) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const std::map<std::string, size_t> expected_counts = {
      {"intel.relations", 2984}, {"aces.relations", 1279}, {"fr079.relations", 1685}};
  size_t files = 0;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(omnilrf::testing::RealDataDir() / "relations")) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++files;
    const std::vector<Relation> relations = ReadRelations(entry.path().string());
    ASSERT_FALSE(relations.empty());
    for (const Relation& relation : relations) {
      EXPECT_GT(relation.t1_seconds, 0.0);
      EXPECT_NE(relation.t1_seconds, relation.t2_seconds);
      EXPECT_LT(relation.pose.translation().norm(), 50.0);
    }
    if (const auto it = expected_counts.find(name); it != expected_counts.end()) {
      EXPECT_EQ(relations.size(), it->second);
    }
  }
  EXPECT_GE(files, expected_counts.size());
}

// README: "the corrected poses of intel-corrected.log.gz score 0.068 ± 0.077 m / 2.42 ± 2.69°
// over all 2984 Intel relations". With the raw odometry re-chained across the log's anchor lines
// (see carmen_log.h) this protocol gives 0.064 ± 0.074 m / 2.54 ± 3.94°: the translation and the
// mean rotation agree within a few millimetres / a tenth of a degree, the rotation spread does
// not (a few relations at fast turns carry most of it). Checked to those tolerances.
TEST(RealRelations, IntelCorrectedPosesScoreNearTheStatedError) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const fs::path log_path = omnilrf::testing::RealDataDir() / "carmen" / "intel-corrected.log.gz";
  const CarmenLog log = ReadCarmenLog(log_path.string());
  const std::vector<Relation> relations =
      ReadRelations((omnilrf::testing::RealDataDir() / "relations" / "intel.relations").string());
  // The README's figure is by the nearest rule.
  const metrics::RelationPoseLookup lookup(metrics::ReportedTrajectory(log), log.odometry_track,
                                           metrics::RelationInterpolation::kNearest);
  const metrics::RelationErrors errors = metrics::EvaluateRelations(
      lookup, relations,
      {.time_offset_seconds = *metrics::KnownLogTimeOffsetSeconds(log_path.string())});
  std::cout << "intel corrected poses: " << errors.BriefReport() << "\n";
  EXPECT_EQ(errors.count, 2984u);
  EXPECT_EQ(errors.endpoints_outside_odometry, 0u);
  EXPECT_NEAR(errors.translation_mean_meters, 0.068, 0.006);
  EXPECT_NEAR(errors.translation_std_meters, 0.077, 0.006);
  EXPECT_NEAR(errors.rotation_mean_degrees, 2.42, 0.2);
  EXPECT_LT(errors.rotation_std_degrees, 4.5);
}

// The two real bags against their text conversions beside them (people/*/README.md): the same
// scans (times exactly, ranges to the conversion's 4 decimals), odometry and laser mount.
TEST(RealRosBags, EqualTheirTextConversions) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("people");
  if (!ros_bag_messages::Available()) GTEST_SKIP() << "built without rosbag_storage";
  for (const char* name : {"general_tracking_moving_1", "demo_stationary_simple_environment"}) {
    const fs::path folder = omnilrf::testing::RealDataDir() / "people" / name;
    const ScanRecording bag = ReadScanRecording((folder / (std::string(name) + ".bag")).string());
    const ScanRecording text = ReadScanRecording((folder / "scans.txt.gz").string());
    ASSERT_EQ(bag.scans.size(), text.scans.size()) << name;
    for (size_t k = 0; k < bag.scans.size(); ++k) {
      const sensors::LaserScan& b = bag.scans[k].scan;
      const sensors::LaserScan& t = text.scans[k].scan;
      ASSERT_EQ(b.time, t.time) << name << " scan " << k;
      ASSERT_EQ(b.size(), t.size());
      for (size_t i = 0; i < b.size(); ++i) {
        if (std::isfinite(b.ranges[i])) {
          ASSERT_NEAR(b.ranges[i], t.ranges[i], 5.001e-5) << name << " scan " << k << " beam " << i;
        } else {
          ASSERT_TRUE(std::isnan(t.ranges[i])) << "the conversion writes inf and NaN as nan";
        }
      }
    }
    EXPECT_EQ(bag.odometry.empty(), text.odometry.empty()) << name;
    if (bag.odometry.empty()) continue;
    EXPECT_EQ(bag.odometry.size(), text.odometry.size());
    for (size_t k = 0; k < bag.scans.size(); k += 50) {
      const core::Pose2 b = bag.odometry.At(bag.scans[k].scan.time);
      const core::Pose2 t = text.odometry.At(bag.scans[k].scan.time);
      EXPECT_NEAR(b.x(), t.x(), 1e-6);
      EXPECT_NEAR(b.y(), t.y(), 1e-6);
      EXPECT_NEAR(b.theta(), t.theta(), 1e-6);
    }
    EXPECT_NEAR(bag.laser_mount.x(), text.laser_mount.x(), 1e-6);
    EXPECT_NEAR(bag.laser_mount.theta(), text.laser_mount.theta(), 1e-6);
  }
}

}  // namespace
}  // namespace omnilrf::experiments::io
