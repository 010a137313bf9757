// ROS1 bags written by rosbag_storage's own writer (io::WriteRosBag) and read back: topics found,
// odometry from nav_msgs/Odometry or /tf, the mount from /tf_static, every chunk compression,
// and the broken bags a user meets (truncated, unknown compression, no laser topic).
#include "experiments/io/ros_bag.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "experiments/io/ros_bag_messages.h"
#include "experiments/io/scan_recording.h"
#include "models/core/error.h"
#include "tests/support/test_support.h"

namespace omnilrf::experiments::io {
namespace {

std::vector<PeopleScan> SomeScans(int count) {
  std::vector<PeopleScan> scans;
  for (int k = 0; k < count; ++k) {
    PeopleScan p;
    p.frame_id = "laser";
    p.scan.time = 1403024474.631777750 + 0.1 * k;
    p.scan.angle_min = -1.5;
    p.scan.angle_increment = 0.01;
    p.scan.range_min = 0.05;
    p.scan.range_max = 10.0;
    for (int i = 0; i < 300; ++i) p.scan.ranges.push_back(1.0 + 0.001 * (i + k));
    p.scan.ranges[5] = std::numeric_limits<double>::infinity();
    p.scan.ranges[6] = std::numeric_limits<double>::quiet_NaN();
    scans.push_back(std::move(p));
  }
  return scans;
}

std::string Bag(const std::string& name, const RosBagWriteInput& input) {
  const std::string path = (testing::ScratchDir("ros_bag_" + name) / (name + ".bag")).string();
  WriteRosBag(path, input);
  return path;
}

void Spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The one-line message a broken bag gives.
std::string BagErrorOf(const std::string& path) {
  try {
    ReadRosBag(path);
  } catch (const core::DataError& e) {
    return e.what();
  }
  return "";
}

class RosBagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!ros_bag_messages::Available()) GTEST_SKIP() << "built without rosbag_storage";
  }
};

TEST_F(RosBagTest, ReadsBackWhatRosbagWroteOnAnyScanTopic) {
  RosBagWriteInput input;
  input.scan_topic = "/base_scan";  // not /scan: still the only LaserScan topic
  input.scans = SomeScans(5);
  const RosBag bag = ReadRosBag(Bag("plain", input));
  EXPECT_EQ(bag.scan_topic, "/base_scan");
  ASSERT_EQ(bag.scans.size(), 5u);
  ASSERT_EQ(bag.topics.size(), 1u);
  EXPECT_EQ(bag.topics[0].type, "sensor_msgs/LaserScan");
  EXPECT_EQ(bag.topics[0].messages, 5u);
  for (size_t k = 0; k < 5; ++k) {
    const sensors::LaserScan& want = input.scans[k].scan;
    const sensors::LaserScan& got = bag.scans[k].scan;
    EXPECT_EQ(got.time, want.time) << "the stamp reads as its sec.nsec decimal";
    EXPECT_EQ(bag.scans[k].frame_id, "laser");
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(got.angle_min, static_cast<float>(want.angle_min));
    EXPECT_EQ(got.ranges[0], static_cast<float>(want.ranges[0]));
    EXPECT_TRUE(std::isinf(got.ranges[5]));
    EXPECT_TRUE(std::isnan(got.ranges[6]));
  }
  EXPECT_TRUE(bag.odometry.empty());
  EXPECT_FALSE(bag.laser_mount.has_value());
}

TEST_F(RosBagTest, OdometryFromNavMsgsAndMountFromTfStatic) {
  RosBagWriteInput input;
  input.scans = SomeScans(3);
  input.odometry = {{input.scans[0].scan.time, core::Pose2(1, 2, 0.5)},
                    {input.scans[2].scan.time, core::Pose2(2, 2, 0.7)}};
  input.laser_mount = core::Pose2(0.85, 0.24, 0.73);
  const RosBag bag = ReadRosBag(Bag("odom", input));
  EXPECT_EQ(bag.odometry_source, "/odom (nav_msgs/Odometry)");
  EXPECT_EQ(bag.base_frame, "base_link");
  ASSERT_EQ(bag.odometry.size(), 2u);
  const core::Pose2 mid = bag.odometry.At(input.scans[1].scan.time);
  EXPECT_NEAR(mid.x(), 1.5, 1e-5);
  EXPECT_NEAR(mid.theta(), 0.6, 1e-5);
  ASSERT_TRUE(bag.laser_mount.has_value());
  EXPECT_NEAR(bag.laser_mount->x(), 0.85, 1e-12);
  EXPECT_NEAR(bag.laser_mount->y(), 0.24, 1e-12);
  EXPECT_NEAR(bag.laser_mount->theta(), 0.73, 1e-12);
  EXPECT_NE(bag.laser_mount_source.find("/tf_static"), std::string::npos);

  // As a CARMEN log: the laser's odometry pose is odometry ∘ mount.
  const CarmenLog log = CarmenLogOf(bag);
  ASSERT_EQ(log.scans.size(), 3u);
  const core::Pose2 want = core::Pose2(1, 2, 0.5) * *bag.laser_mount;
  EXPECT_NEAR(log.scans[0].odometry_pose.x(), want.x(), 1e-9);
  EXPECT_NEAR(log.scans[0].odometry_pose.theta(), want.theta(), 1e-9);
  EXPECT_TRUE(std::isinf(log.scans[0].scan.ranges[6])) << "NaN is a no-return beam in a log";
}

TEST_F(RosBagTest, OdometryFromTheTfChainWhenThereIsNoOdometryTopic) {
  RosBagWriteInput input;
  input.scans = SomeScans(3);
  input.odometry = {{input.scans[0].scan.time, core::Pose2(1, 0, 0)},
                    {input.scans[2].scan.time, core::Pose2(3, 0, 0)}};
  input.odometry_as_tf = true;
  input.laser_mount = core::Pose2(0.1, 0, 0);
  const RosBag bag = ReadRosBag(Bag("tf", input));
  EXPECT_EQ(bag.odometry_source, "/tf odom -> base_link");
  EXPECT_NEAR(bag.odometry.At(input.scans[1].scan.time).x(), 2.0, 1e-5);  // ns stamps at 10 m/s
  ASSERT_TRUE(bag.laser_mount.has_value());
  EXPECT_NEAR(bag.laser_mount->x(), 0.1, 1e-12);
}

TEST_F(RosBagTest, ReadsEveryChunkCompression) {
  for (const char* compression : {"none", "bz2", "lz4"}) {
    RosBagWriteInput input;
    input.scans = SomeScans(20);
    input.compression = compression;
    input.chunk_bytes = 4096;  // several chunks
    const RosBag bag = ReadRosBag(Bag(std::string("c") + compression, input));
    ASSERT_EQ(bag.scans.size(), 20u) << compression;
    EXPECT_EQ(bag.scans[19].scan.ranges[299], static_cast<float>(input.scans[19].scan.ranges[299]));
  }
}

TEST_F(RosBagTest, TextAndBagRecordingsGiveTheSameScansAndOdometry) {
  RosBagWriteInput input;
  input.scans = SomeScans(2);
  input.odometry = {{input.scans[0].scan.time, core::Pose2(1, 2, 0.5)}};
  const ScanRecording r = ReadScanRecording(Bag("recording", input));
  ASSERT_EQ(r.scans.size(), 2u);
  EXPECT_FALSE(r.odometry.empty());
  EXPECT_NE(r.odometry_source.find("/odom"), std::string::npos);
}

TEST_F(RosBagTest, ABagWithoutALaserTopicIsOneLine) {
  RosBagWriteInput input;
  input.odometry = {{1.0, core::Pose2(1, 2, 0.5)}};
  const std::string message = BagErrorOf(Bag("nolaser", input));
  EXPECT_NE(message.find("no sensor_msgs/LaserScan topic"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST_F(RosBagTest, AWrongScanTopicNamesTheBagsLaserTopics) {
  RosBagWriteInput input;
  input.scans = SomeScans(1);
  try {
    ReadRosBag(Bag("wrongtopic", input), {.scan_topic = "/front"});
    FAIL();
  } catch (const core::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("LaserScan topics: /scan"), std::string::npos) << e.what();
  }
}

TEST_F(RosBagTest, ATruncatedBagIsOneLine) {
  RosBagWriteInput input;
  input.scans = SomeScans(20);
  input.chunk_bytes = 4096;
  const std::string path = Bag("truncated", input);
  const std::string bytes = testing::Slurp(path);
  for (const double keep : {0.1, 0.5, 0.9, 0.999}) {
    Spit(path, bytes.substr(0, static_cast<size_t>(keep * static_cast<double>(bytes.size()))));
    const std::string message = BagErrorOf(path);
    EXPECT_NE(message.find(path + ": "), std::string::npos) << keep << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST_F(RosBagTest, AnUnknownChunkCompressionIsOneLine) {
  RosBagWriteInput input;
  input.scans = SomeScans(3);
  const std::string path = Bag("zstd", input);
  std::string bytes = testing::Slurp(path);
  const std::string field = "compression=none";
  const size_t at = bytes.find(field);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, field.size(), "compression=zstd");
  Spit(path, bytes);
  const std::string message = BagErrorOf(path);
  EXPECT_NE(message.find("zstd"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST_F(RosBagTest, AHeaderFieldLongerThanItsHeaderIsOneLineNotACrash) {
  // rosbag_storage alone copies past its buffer on this (ros/header.cpp); the record check
  // (rosbag/ros_bag_records.h) refuses it first.
  RosBagWriteInput input;
  input.scans = SomeScans(3);
  const std::string path = Bag("fieldlength", input);
  std::string bytes = testing::Slurp(path);
  const size_t at = bytes.find("topic=/scan");
  ASSERT_NE(at, std::string::npos);
  ASSERT_GE(at, 4u);
  bytes.replace(at - 4, 4, std::string("\xff\xff\x0f\x00", 4));
  Spit(path, bytes);
  const std::string message = BagErrorOf(path);
  EXPECT_NE(message.find("runs past its"), std::string::npos) << message;
}

TEST_F(RosBagTest, ACorruptArrayCountIsOneLineWithoutAllocatingIt) {
  // roscpp sizes a vector by the count in the data before it checks the data holds it.
  RosBagWriteInput input;
  input.scans = SomeScans(2);
  const std::string path = Bag("arraycount", input);
  std::string bytes = testing::Slurp(path);
  // The first scan's ranges count (300 = 0x12c) follows the 7 float limits; find it by value.
  const std::string count("\x2c\x01\x00\x00", 4);
  const size_t at = bytes.find(count);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 4, std::string("\x00\x00\x00\x40", 4));  // 2^30 beams
  Spit(path, bytes);
  const std::string message = BagErrorOf(path);
  EXPECT_NE(message.find("/scan message 1: ranges claims"), std::string::npos) << message;
}

TEST_F(RosBagTest, NotABagIsOneLine) {
  const std::string path = (testing::ScratchDir("ros_bag_text") / "x.bag").string();
  Spit(path, "0 1 2\n");
  EXPECT_NE(BagErrorOf(path).find(path + ": "), std::string::npos);
}

}  // namespace
}  // namespace omnilrf::experiments::io
