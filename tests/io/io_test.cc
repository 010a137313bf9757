// Unit tests of the CARMEN log, relations and line readers on small inline files.
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/pairs_csv.h"
#include "experiments/io/relations.h"
#include "experiments/io/trajectory.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

using ::testing::DoubleEq;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

std::filesystem::path TempDir() {
  const char* env = std::getenv("OMNILRF_TEST_TMP");
  std::filesystem::path dir = (env != nullptr && *env != '\0')
                                  ? std::filesystem::path(env)
                                  : std::filesystem::temp_directory_path();
  dir /= "io_test";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::filesystem::path path = TempDir() / name;
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path.string();
}

std::string WriteGzip(const std::string& name, const std::string& text) {
  const std::filesystem::path path = TempDir() / name;
  gzFile file = gzopen(path.string().c_str(), "wb");
  EXPECT_NE(file, nullptr);
  EXPECT_EQ(gzwrite(file, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(file);
  return path.string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A FLASER line with `ranges`, corrected pose (x y theta), odometry and time.
std::string Flaser(const std::vector<std::string>& ranges, const std::string& pose = "1 2 0.5",
                   const std::string& odom = "1.1 2.1 0.6", const std::string& time = "10.5") {
  std::string line = "FLASER " + std::to_string(ranges.size());
  for (const std::string& r : ranges) line += " " + r;
  return line + " " + pose + " " + odom + " " + time + " host " + time + "\n";
}

std::vector<std::string> Repeat(const std::string& value, size_t count) {
  return std::vector<std::string>(count, value);
}

// Expects ReadCarmenLog(path) to throw a DataError whose message is exactly `expected`.
void ExpectCarmenError(const std::string& path, const std::string& expected) {
  try {
    ReadCarmenLog(path);
    ADD_FAILURE() << "no error for " << path << ", expected: " << expected;
  } catch (const core::DataError& error) {
    EXPECT_EQ(std::string(error.what()), expected);
  }
}

const char kTinyLog[] =
    "# message formats defined: PARAM SYNC ODOM FLASER\n"
    "PARAM robot_front_laser_max 40.5 nohost 0\n"
    "\n"
    "ODOM 0 0 0 0 0 0 1.0 host 1.0\n"
    "FLASER 4 1.5 2.5 40.5 3.5 1 2 0.5 1.1 2.1 0.6 1.5 host 1.5\n"
    "NEFF 15\n"
    "SYNC 1 2 3\n"
    "ODOM 0.5 0.25 0.1 0.2 0.01 0 2.0 host 2.0\r\n"
    "FLASER 4 1 2 3 4 1.5 2 0.5 1.6 2.1 0.6 2.5 host 2.5";  // no final newline

void CheckTinyLog(const CarmenLog& log) {
  ASSERT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.odometry.size(), 2u);
  EXPECT_EQ(log.lines, 9u);
  EXPECT_EQ(log.comment_lines, 1u);
  EXPECT_EQ(log.blank_lines, 1u);
  EXPECT_EQ(log.skipped_messages.at("NEFF"), 1u);
  EXPECT_EQ(log.skipped_messages.at("SYNC"), 1u);
  EXPECT_EQ(log.params.at("robot_front_laser_max"), "40.5");
  ASSERT_TRUE(log.declared_max_range_meters.has_value());
  EXPECT_DOUBLE_EQ(*log.declared_max_range_meters, 40.5);
  // 40.5 appears once: too rare to be detected, but PARAM declares it.
  EXPECT_FALSE(log.detected_no_return_code_meters.has_value());
  EXPECT_EQ(log.no_return_source, NoReturnSource::kParam);
  EXPECT_EQ(log.no_return_beams, 1u);

  const CarmenLaserRecord& first = log.scans[0];
  EXPECT_EQ(first.kind, CarmenLaserKind::kFlaser);
  EXPECT_EQ(first.line, 5);
  EXPECT_DOUBLE_EQ(first.timestamp_seconds, 1.5);
  EXPECT_DOUBLE_EQ(first.scan.time, 1.5);
  EXPECT_TRUE(first.reported_pose.IsApprox(core::Pose2(1, 2, 0.5)));
  EXPECT_TRUE(first.odometry_pose.IsApprox(core::Pose2(1.1, 2.1, 0.6)));
  ASSERT_EQ(first.scan.size(), 4u);
  EXPECT_DOUBLE_EQ(first.scan.ranges[0], 1.5);
  EXPECT_EQ(first.scan.ranges[2], kInf);
  EXPECT_LT(first.scan.range_max, 40.5);
  EXPECT_GT(first.scan.range_max, 40.499);
  EXPECT_EQ(first.scan.ValidCount(), 3u);

  EXPECT_TRUE(log.odometry[1].pose.IsApprox(core::Pose2(0.5, 0.25, 0.1)));
  EXPECT_DOUBLE_EQ(log.odometry[1].translational_velocity_meters_per_second, 0.2);
  EXPECT_DOUBLE_EQ(log.odometry[1].timestamp_seconds, 2.0);
  EXPECT_EQ(log.odometry[1].line, 8);
  EXPECT_DOUBLE_EQ(log.scans[1].scan.ranges[3], 4.0);
}

TEST(ReadCarmenLog, ParsesTinyPlainLog) {
  CheckTinyLog(ReadCarmenLog(WriteText("tiny.log", kTinyLog)));
}

TEST(ReadCarmenLog, ParsesTinyGzippedLogTheSame) {
  CheckTinyLog(ReadCarmenLog(WriteGzip("tiny.log.gz", kTinyLog)));
}

TEST(ReadCarmenLog, SummaryNamesCountsAndNoReturnSource) {
  const std::string summary = ReadCarmenLog(WriteText("tiny-summary.log", kTinyLog)).Summary();
  EXPECT_THAT(summary, HasSubstr("2 scans"));
  EXPECT_THAT(summary, HasSubstr("PARAM"));
}

TEST(SetFlaserGeometry, FollowsTheBeamCountRule) {
  sensors::LaserScan scan;
  const double degree = kPi / 180.0;
  struct Case {
    size_t n;
    double increment;
    double last_angle;
  };
  for (const Case& c : {Case{180, degree, 89 * degree}, Case{181, degree, kPi / 2},
                        Case{360, degree / 2, 89.5 * degree}, Case{361, degree / 2, kPi / 2},
                        Case{401, kPi / 400, kPi / 2}, Case{100, kPi / 99, kPi / 2}}) {
    SCOPED_TRACE(c.n);
    SetFlaserGeometry(c.n, &scan);
    scan.ranges.assign(c.n, 1.0);
    EXPECT_DOUBLE_EQ(scan.angle_min, -kPi / 2);
    EXPECT_DOUBLE_EQ(scan.angle_increment, c.increment);
    EXPECT_NEAR(scan.angle_max(), c.last_angle, 1e-12);
  }
  SetFlaserGeometry(1, &scan);
  EXPECT_DOUBLE_EQ(scan.angle_min, 0.0);
}

TEST(ReadCarmenLog, GivesEachScanTheGeometryOfItsBeamCount) {
  const std::string path = WriteText(
      "geometry.log", Flaser(Repeat("1", 180)) + Flaser(Repeat("1", 361)) + Flaser(Repeat("1", 5)));
  // Every range is 1 m, which detection would take for a no-return code: give the limit.
  const CarmenLog log = ReadCarmenLog(path, {.max_range_meters = 10.0});
  ASSERT_EQ(log.scans.size(), 3u);
  EXPECT_DOUBLE_EQ(log.scans[0].scan.angle_increment, kPi / 180);
  EXPECT_DOUBLE_EQ(log.scans[1].scan.angle_increment, kPi / 360);
  EXPECT_NEAR(log.scans[1].scan.angle_max(), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(log.scans[2].scan.angle_increment, kPi / 4);
  // Beam 0 points right (-y in the sensor frame).
  EXPECT_NEAR(log.scans[0].scan.Point(0).y(), -1.0, 1e-12);
}

TEST(ReadCarmenLog, DetectsRepeatedMaximumAsNoReturnCode) {
  std::vector<std::string> a = {"1.25", "81.83", "2.5", "81.83", "80.1"};
  std::vector<std::string> b = {"81.83", "3", "4", "5", "6"};
  const CarmenLog log = ReadCarmenLog(WriteText("code.log", Flaser(a) + Flaser(b)));
  ASSERT_TRUE(log.detected_no_return_code_meters.has_value());
  EXPECT_DOUBLE_EQ(*log.detected_no_return_code_meters, 81.83);
  EXPECT_EQ(log.no_return_source, NoReturnSource::kDetected);
  EXPECT_DOUBLE_EQ(log.no_return_threshold_meters, 81.83);
  EXPECT_EQ(log.no_return_beams, 3u);
  EXPECT_EQ(log.total_beams, 10u);
  const sensors::LaserScan& scan = log.scans[0].scan;
  EXPECT_EQ(scan.ranges[1], kInf);
  EXPECT_DOUBLE_EQ(scan.ranges[4], 80.1);  // below the code: a real reading
  EXPECT_TRUE(scan.IsValid(4));
  EXPECT_LT(scan.range_max, 81.83);
  EXPECT_EQ(log.scans[1].scan.ValidCount(), 4u);
}

TEST(ReadCarmenLog, DoesNotCallARareMaximumACode) {
  const CarmenLog log =
      ReadCarmenLog(WriteText("nocode.log", Flaser({"1", "7.5", "2", "7.5", "3"})));
  EXPECT_FALSE(log.detected_no_return_code_meters.has_value());
  EXPECT_EQ(log.no_return_source, NoReturnSource::kNone);
  EXPECT_EQ(log.scans[0].scan.range_max, kInf);
  EXPECT_EQ(log.scans[0].scan.ValidCount(), 5u);
}

TEST(ReadCarmenLog, MaxRangeOptionOverridesTheDetectedCode) {
  const std::string path =
      WriteText("override.log", Flaser({"50", "50", "50", "12", "30", "29.99"}));
  const CarmenLog log = ReadCarmenLog(path, {.max_range_meters = 30.0});
  EXPECT_EQ(log.no_return_source, NoReturnSource::kOption);
  ASSERT_TRUE(log.detected_no_return_code_meters.has_value());
  EXPECT_DOUBLE_EQ(*log.detected_no_return_code_meters, 50.0);
  EXPECT_EQ(log.no_return_beams, 4u);
  EXPECT_DOUBLE_EQ(log.scans[0].scan.ranges[5], 29.99);
  EXPECT_THROW(ReadCarmenLog(path, {.max_range_meters = -1.0}), core::InvalidOptions);
}

TEST(ReadCarmenLog, TreatsInfRangeAsNoReturnAndZeroAsInvalid) {
  const CarmenLog log = ReadCarmenLog(WriteText("inf.log", Flaser({"inf", "0", "2"})));
  EXPECT_EQ(log.scans[0].scan.ranges[0], kInf);
  EXPECT_EQ(log.no_return_beams, 1u);
  EXPECT_FALSE(log.scans[0].scan.IsValid(1));
  EXPECT_TRUE(log.scans[0].scan.IsValid(2));
}

TEST(ReadCarmenLog, ReadsRobotLaser1WithItsOwnGeometryAndPrefersItOverFlaser) {
  // 3 readings, 2 remissions; start -π/4, fov π/2, resolution π/4, max range 8.
  const std::string robot_laser =
      "ROBOTLASER1 0 -0.785398163397 1.5707963267949 0.785398163397 8 0.01 0 3 1 8 2 2 0.5 0.5 "
      "0.1 0.2 0.3 1 2 0.4 0 0 0.5 0.5 0 7.25 host 7.25\n";
  const std::string text = robot_laser + Flaser({"1", "2", "3"});
  const std::string path = WriteText("robotlaser.log", text);
  const CarmenLog log = ReadCarmenLog(path);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.skipped_messages.at("FLASER"), 1u);
  const CarmenLaserRecord& record = log.scans[0];
  EXPECT_EQ(record.kind, CarmenLaserKind::kRobotLaser1);
  EXPECT_NEAR(record.scan.angle_min, -kPi / 4, 1e-9);
  EXPECT_NEAR(record.scan.angle_increment, kPi / 4, 1e-9);
  EXPECT_TRUE(record.laser_pose.IsApprox(core::Pose2(0.1, 0.2, 0.3)));
  EXPECT_TRUE(record.reported_pose.IsApprox(core::Pose2(1, 2, 0.4)));
  EXPECT_DOUBLE_EQ(record.timestamp_seconds, 7.25);
  // Its maximum_range field (8) is the threshold when no code is detected.
  EXPECT_EQ(log.no_return_source, NoReturnSource::kRobotLaser1Field);
  EXPECT_EQ(record.scan.ranges[1], kInf);

  CarmenReadOptions options;
  options.laser_messages = CarmenLaserMessages::kBoth;
  const CarmenLog both = ReadCarmenLog(path, options);
  EXPECT_EQ(both.scans.size(), 2u);
  options.laser_messages = CarmenLaserMessages::kFlaserOnly;
  const CarmenLog flaser = ReadCarmenLog(path, options);
  ASSERT_EQ(flaser.scans.size(), 1u);
  EXPECT_EQ(flaser.scans[0].kind, CarmenLaserKind::kFlaser);
}

TEST(ReadCarmenLog, CountsBackwardTimestampsWithoutReordering) {
  const std::string path = WriteText("backwards.log", Flaser({"1"}, "0 0 0", "0 0 0", "5") +
                                                          Flaser({"1"}, "0 0 0", "0 0 0", "4") +
                                                          Flaser({"1"}, "0 0 0", "0 0 0", "6"));
  const CarmenLog log = ReadCarmenLog(path);
  EXPECT_EQ(log.scan_time_backwards, 1u);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_THAT(log.warnings[0], HasSubstr("backwards.log:2: scan timestamp goes backwards"));
  EXPECT_DOUBLE_EQ(log.scans[1].timestamp_seconds, 4.0);
}

// The layout of the GMapping-corrected benchmark logs: FLASER odometry fields = corrected pose,
// an anchor ODOM line (time 0, the corrected pose) after each scan, ODOM continuing from it.
TEST(ReadCarmenLog, RechainsAnchoredOdometryAndTakesScanOdometryFromIt) {
  const std::string path = WriteText("anchored.log",
                                     "ODOM 0 0 0 0 0 0 1.0 h 1.0\n"
                                     "ODOM 1 0 0 0 0 0 2.0 h 2.0\n"
                                     "FLASER 3 1 2 3 1.1 0.1 0 1.1 0.1 0 2.0 h 2.0\n"
                                     "ODOM 1.1 0.1 0 0 0 0 0 h 0\n"
                                     "ODOM 2.1 0.1 0 0 0 0 3.0 h 3.0\n"
                                     "FLASER 3 1 2 3 2.2 0.1 0 2.2 0.1 0 3.0 h 3.0\n");
  const CarmenLog log = ReadCarmenLog(path);
  EXPECT_EQ(log.odometry_anchor_lines_dropped, 1u);
  EXPECT_TRUE(log.odometry_rechained);
  EXPECT_TRUE(log.odometry_from_odom_lines);
  ASSERT_EQ(log.odometry.size(), 3u);
  EXPECT_TRUE(log.odometry[2].pose.IsApprox(core::Pose2(2, 0, 0), 1e-12, 1e-12));
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_TRUE(log.scans[0].reported_pose.IsApprox(core::Pose2(1.1, 0.1, 0)));
  EXPECT_TRUE(log.scans[0].odometry_pose.IsApprox(core::Pose2(1, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(log.scans[1].odometry_pose.IsApprox(core::Pose2(2, 0, 0), 1e-12, 1e-12));

  CarmenReadOptions as_written;
  as_written.odometry_source = OdometrySource::kRecordFields;
  const CarmenLog fields = ReadCarmenLog(path, as_written);
  EXPECT_FALSE(fields.odometry_from_odom_lines);
  EXPECT_TRUE(fields.scans[1].odometry_pose.IsApprox(core::Pose2(2.2, 0.1, 0)));
}

// intel: some anchors carry a corrupt clock instead of 0, and the ODOM clock stalls during a
// turn (several lines, one timestamp); the scan's odometry is the ODOM line just before it in
// the file, not the first line of its timestamp.
TEST(ReadCarmenLog, DropsAnchorsWithCorruptClocksAndFollowsFileOrderWhereTheClockStalls) {
  const std::string path = WriteText("stalled.log",
                                     "ODOM 0 0 0 0 0 0 100.0 h 100.0\n"
                                     "FLASER 3 1 2 3 0.1 0 0 0.1 0 0 100.0 h 100.0\n"
                                     "ODOM 0.1 0 0 0 0 0 5.33 h 5.33\n"
                                     "ODOM 0.1 0 0.2 0 0 0 101.0 h 101.0\n"
                                     "ODOM 0.1 0 0.4 0 0 0 101.0 h 101.0\n"
                                     "ODOM 0.1 0 0.6 0 0 0 101.0 h 101.0\n"
                                     "FLASER 3 1 2 3 0.1 0 0.5 0.1 0 0.5 101.0 h 101.0\n");
  const CarmenLog log = ReadCarmenLog(path);
  EXPECT_EQ(log.odometry_anchor_lines_dropped, 1u);
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_TRUE(log.scans[0].odometry_pose.IsApprox(core::Pose2(0, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(log.scans[1].odometry_pose.IsApprox(core::Pose2(0, 0, 0.6), 1e-12, 1e-12));
}

TEST(ReadCarmenLog, RejectsTruncatedFlaserWithFileAndLine) {
  const std::string path = WriteText("truncated.log", "# ok\nFLASER 180 1 2 3 4 5\n");
  ExpectCarmenError(path, path +
                              ":2: FLASER: expected 191 fields (FLASER n r1..rn x y theta odom_x "
                              "odom_y odom_theta timestamp host logger_timestamp), found 7");
}

TEST(ReadCarmenLog, RejectsNonNumericRange) {
  const std::string path = WriteText("nonnumeric.log", Flaser({"1", "abc", "3"}));
  ExpectCarmenError(path, path + ":1: FLASER field 4 (range 2) = 'abc' is not a number");
}

TEST(ReadCarmenLog, RejectsNanRangeAndNonFinitePose) {
  const std::string nan_path = WriteText("nan.log", Flaser({"1", "nan", "3"}));
  ExpectCarmenError(nan_path, nan_path + ":1: FLASER field 4 (range 2) = 'nan' is NaN");
  const std::string inf_path = WriteText("infpose.log", Flaser({"1", "2"}, "inf 0 0"));
  ExpectCarmenError(inf_path, inf_path + ":1: FLASER field 5 (x) = 'inf' is not a finite number");
  const std::string time_path =
      WriteText("nantime.log", "ODOM 0 0 0 0 0 0 1 h 1\nODOM 0 0 0 0 0 0 nan h 1\n");
  ExpectCarmenError(time_path,
                    time_path + ":2: ODOM field 8 (timestamp) = 'nan' is not a finite number");
}

TEST(ReadCarmenLog, RejectsNegativeRange) {
  const std::string path = WriteText("negative.log", Flaser({"1", "-2", "3"}));
  ExpectCarmenError(path, path + ":1: FLASER field 4 (range 2) = '-2' is negative");
}

TEST(ReadCarmenLog, RejectsBadBeamCountsBeforeAllocating) {
  const std::string negative = WriteText("negcount.log", "FLASER -5 1 2 3\n");
  ExpectCarmenError(negative,
                    negative + ":1: FLASER field 2 (n) = '-5' is out of range [1, 100000]");
  const std::string huge = WriteText("hugecount.log", "\nFLASER 1000000000000 1 2 3\n");
  ExpectCarmenError(huge,
                    huge + ":2: FLASER field 2 (n) = '1000000000000' is out of range [1, 100000]");
  const std::string fractional = WriteText("fraccount.log", "FLASER 1.5 1 2 3\n");
  ExpectCarmenError(fractional, fractional + ":1: FLASER field 2 (n) = '1.5' is not an integer");
  const std::string zero = WriteText("zerocount.log", "FLASER 0 0 0 0 0 0 0 1 h 1\n");
  ExpectCarmenError(zero, zero + ":1: FLASER field 2 (n) = '0' is out of range [1, 100000]");
}

TEST(ReadCarmenLog, RejectsOdomWithWrongFieldCount) {
  const std::string path = WriteText("odom.log", "ODOM 0 0 0 0 0 0 1 host\n");
  ExpectCarmenError(path, path +
                              ":1: ODOM: expected 10 fields (ODOM x y theta tv rv accel "
                              "timestamp host logger_timestamp), found 9");
}

TEST(ReadCarmenLog, RejectsMissingFileAndDirectory) {
  const std::string missing = (TempDir() / "does-not-exist.log").string();
  ExpectCarmenError(missing, missing + ": cannot open: No such file or directory");
  const std::string dir = TempDir().string();
  ExpectCarmenError(dir, dir + ": cannot open: is a directory");
}

TEST(ReadCarmenLog, RejectsCorruptGzip) {
  std::string lines;
  for (int i = 0; i < 2000; ++i) lines += Flaser(Repeat("1.25", 180));
  const std::string good = WriteGzip("corrupt-src.log.gz", lines);
  std::string bytes = ReadBytes(good);
  ASSERT_GT(bytes.size(), 2000u);
  // Flip bytes in the middle of the deflate stream.
  for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] ^= 0x5a;
  const std::string corrupt = WriteText("corrupt.log.gz", bytes);
  try {
    ReadCarmenLog(corrupt);
    ADD_FAILURE() << "corrupt gzip was read without error";
  } catch (const core::DataError& error) {
    EXPECT_EQ(error.file(), corrupt);
    EXPECT_GT(error.line(), 0);
    EXPECT_THAT(error.problem(), HasSubstr("gzip"));
  }
  // A gzip file cut short is an error too, not a silently shorter log.
  const std::string truncated =
      WriteText("cut.log.gz", ReadBytes(good).substr(0, bytes.size() / 2));
  try {
    ReadCarmenLog(truncated);
    ADD_FAILURE() << "truncated gzip was read without error";
  } catch (const core::DataError& error) {
    EXPECT_THAT(error.problem(), HasSubstr("gzip"));
  }
}

TEST(LineReader, ReadsArbitrarilyLongLinesAndCountsThem) {
  const std::string long_line(3'000'000, 'x');
  const std::string path = WriteGzip("long.txt.gz", "a\n" + long_line + "\n\nlast");
  LineReader reader(path);
  std::string_view line;
  ASSERT_TRUE(reader.Next(&line));
  EXPECT_EQ(line, "a");
  ASSERT_TRUE(reader.Next(&line));
  EXPECT_EQ(line.size(), long_line.size());
  EXPECT_EQ(reader.line_number(), 2);
  ASSERT_TRUE(reader.Next(&line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(reader.Next(&line));
  EXPECT_EQ(line, "last");
  EXPECT_EQ(reader.line_number(), 4);
  EXPECT_FALSE(reader.Next(&line));
}

TEST(LineReader, RejectsNulByteWithItsLine) {
  const std::string path = WriteText("nul.txt", std::string("ok\nbad\0line\n", 12));
  LineReader reader(path);
  std::string_view line;
  ASSERT_TRUE(reader.Next(&line));
  try {
    reader.Next(&line);
    ADD_FAILURE() << "NUL byte accepted";
  } catch (const core::DataError& error) {
    EXPECT_EQ(std::string(error.what()), path + ":2: NUL byte in a text line");
  }
}

TEST(LineReader, ReadsTextInMemoryLikeAFile) {
  const std::string text = "a\r\n\nlong " + std::string(300'000, 'y') + "\nlast";
  const std::string path = WriteText("memory.txt", text);
  LineReader from_file(path), from_memory("memory.txt", text);
  std::string_view a, b;
  for (;;) {
    const bool more = from_file.Next(&a);
    ASSERT_EQ(from_memory.Next(&b), more);
    if (!more) break;
    EXPECT_EQ(a, b);
    EXPECT_EQ(from_file.line_number(), from_memory.line_number());
  }
  EXPECT_EQ(from_memory.line_number(), 4);
  LineReader nul("in-memory", std::string_view("ok\n\0", 4));
  ASSERT_TRUE(nul.Next(&a));
  try {
    nul.Next(&a);
    ADD_FAILURE() << "NUL byte accepted";
  } catch (const core::DataError& error) {
    EXPECT_EQ(std::string(error.what()), "in-memory:2: NUL byte in a text line");
  }
}

std::vector<std::pair<double, double>> PairsOf(const std::string& text) {
  LineReader reader("pairs.csv", text);
  return ReadPairsCsv(reader);
}

std::string PairsError(const std::string& text) {
  try {
    PairsOf(text);
  } catch (const core::DataError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ReadPairsCsv, SkipsHeaderCommentsAndBlanksAndAcceptsEverySeparator) {
  const auto pairs =
      PairsOf("# rig 1\ndistance_cm,pixel\n\n100,210.5\n150; 250\n200\t281\n2e2 3\n");
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], std::make_pair(100.0, 210.5));
  EXPECT_EQ(pairs[3], std::make_pair(200.0, 3.0));
}

TEST(ReadPairsCsv, NamesLineAndProblem) {
  // A first row with a number in it is data, not a header: "nan" is refused, not skipped.
  EXPECT_EQ(PairsError("1.0,nan\n2,3\n"), "pairs.csv:1: values must be finite, got \"1.0,nan\"");
  EXPECT_EQ(PairsError("a,b\n1,2\nabc,200\n"),
            "pairs.csv:3: expected two numbers, got \"abc,200\"");
  EXPECT_EQ(PairsError("1,2,3\n"), "pairs.csv:1: expected two columns, found 3: \"1,2,3\"");
  EXPECT_EQ(PairsError("1\n"), "pairs.csv:1: expected two columns, found 1: \"1\"");
  EXPECT_EQ(PairsError("x,y\n"), "pairs.csv: no data rows");
  EXPECT_EQ(PairsError(""), "pairs.csv: no data rows");
}

// Fuzzer finding: "%.9f" of a huge coordinate overflowed a fixed line buffer, cutting the line.
TEST(TrajectoryText, HugeValuesRoundTrip) {
  const std::vector<TrajectoryPose> poses = {{1.0, core::Pose2(1e200, -3e150, 0.5)},
                                             {2.0, core::Pose2(0.25, 0.5, -0.5)}};
  LineReader reader("roundtrip.txt", TrajectoryToText(poses));
  const auto back = ReadTrajectory(reader);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].pose.x(), 1e200);
  EXPECT_DOUBLE_EQ(back[0].pose.y(), -3e150);
  EXPECT_DOUBLE_EQ(back[1].pose.y(), 0.5);
}

TEST(ParseDouble, AcceptsWholeNumbersOnly) {
  double value = 0.0;
  EXPECT_TRUE(ParseDouble("6.20016e-05", &value));
  EXPECT_DOUBLE_EQ(value, 6.20016e-05);
  EXPECT_TRUE(ParseDouble("+2.5", &value));
  EXPECT_DOUBLE_EQ(value, 2.5);
  EXPECT_TRUE(ParseDouble(".0001", &value));
  EXPECT_FALSE(ParseDouble("1.5x", &value));
  EXPECT_FALSE(ParseDouble("", &value));
  EXPECT_FALSE(ParseDouble("+-1", &value));
  EXPECT_FALSE(ParseDouble("1e999", &value));
}

TEST(ReadRelations, ParsesRelationsSkippingCommentsAndBlanks) {
  const std::string path =
      WriteText("good.relations",
                "# timestamp1 timestamp2 x y z roll pitch yaw\n"
                "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 "
                "-1.682210\n"
                "\n"
                "90.239599 90.719599 0.422330 -0.000750 0 0 0 0.017260\n");
  const std::vector<Relation> relations = ReadRelations(path);
  ASSERT_EQ(relations.size(), 2u);
  EXPECT_DOUBLE_EQ(relations[0].t1_seconds, 976052905.167303);
  EXPECT_DOUBLE_EQ(relations[0].t2_seconds, 976052911.885496);
  EXPECT_TRUE(relations[0].pose.IsApprox(core::Pose2(-0.056990, -0.128430, -1.682210)));
  EXPECT_EQ(relations[0].line, 2);
  EXPECT_EQ(relations[1].line, 4);
  EXPECT_THAT(relations[1].pose.theta(), DoubleEq(0.017260));
}

TEST(ReadRelations, RejectsSevenColumnsWithFileAndLine) {
  const std::string path = WriteText("bad.relations", "1 2 0.1 0.2 0 0 0 0.3\n3 4 0.1 0.2 0 0 0\n");
  try {
    ReadRelations(path);
    ADD_FAILURE() << "7 columns accepted";
  } catch (const core::DataError& error) {
    EXPECT_EQ(std::string(error.what()),
              path + ":2: expected 8 columns (t1 t2 x y z roll pitch yaw), found 7");
  }
}

TEST(ReadRelations, RejectsNonNumericColumn) {
  const std::string path = WriteText("nonnumeric.relations", "1 2 0.1 zz 0 0 0 0.3\n");
  try {
    ReadRelations(path);
    ADD_FAILURE() << "non-numeric column accepted";
  } catch (const core::DataError& error) {
    EXPECT_EQ(std::string(error.what()), path + ":1: column 4 (y) = 'zz' is not a finite number");
  }
}

}  // namespace
}  // namespace omnilrf::experiments::io
