// Unit tests of the TUM and KITTI trajectory formats and the choice of format by extension
// (experiments/io/trajectory_formats.h, experiments/io/trajectory.h).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory.h"
#include "experiments/io/trajectory_formats.h"
#include "models/core/error.h"
#include "tests/support/test_support.h"

namespace omnilrf::experiments::io {
namespace {

using ::testing::HasSubstr;

// A wandering trajectory whose angles cover (-π, π) and whose times are on a large clock.
std::vector<TrajectoryPose> Wander() {
  std::vector<TrajectoryPose> poses;
  for (int k = 0; k < 50; ++k) {
    const double t = 976052857.33753 + 0.2137 * k;
    poses.push_back({t, core::Pose2(3.0 * std::sin(0.37 * k) - 1e-7 * k, 1234.5 + 0.01 * k * k,
                                    -3.1 + 0.1251 * k)});
  }
  return poses;
}

void ExpectSame(const std::vector<TrajectoryPose>& expected,
                const std::vector<TrajectoryPose>& actual, bool times) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    if (times) {
      EXPECT_NEAR(actual[k].time_seconds, expected[k].time_seconds, 1e-9) << k;
    }
    EXPECT_TRUE(actual[k].pose.IsApprox(expected[k].pose, 1e-9, 1e-9))
        << k << ": " << actual[k].pose << " vs " << expected[k].pose;
  }
}

std::string Error(const std::function<void()>& read) {
  try {
    read();
  } catch (const core::DataError& error) {
    return error.what();
  }
  return "(no error)";
}

std::string TumError(const std::string& text) {
  return Error([&] {
    LineReader reader("t.tum", text);
    ReadTumTrajectory(reader);
  });
}

std::string KittiError(const std::string& text) {
  return Error([&] {
    LineReader reader("t.kitti", text);
    ReadKittiTrajectory(reader);
  });
}

TEST(TrajectoryFormatForPath, ChoosesByExtensionIgnoringGzip) {
  EXPECT_EQ(TrajectoryFormatForPath("a/b.tum"), TrajectoryFormat::kTum);
  EXPECT_EQ(TrajectoryFormatForPath("b.tum.gz"), TrajectoryFormat::kTum);
  EXPECT_EQ(TrajectoryFormatForPath("b.kitti"), TrajectoryFormat::kKitti);
  EXPECT_EQ(TrajectoryFormatForPath("b.txt"), TrajectoryFormat::kOmnilrf);
  EXPECT_EQ(TrajectoryFormatForPath("tum"), TrajectoryFormat::kOmnilrf);
  EXPECT_EQ(TrajectoryFormatName(TrajectoryFormat::kKitti), "kitti");
}

TEST(TumTrajectory, RoundTripsToOneNanometre) {
  const std::vector<TrajectoryPose> poses = Wander();
  LineReader reader("t.tum", TumTrajectoryToText(poses));
  ExpectSame(poses, ReadTumTrajectory(reader), true);
}

TEST(TumTrajectory, WritesPlanarUnitQuaternionsUnderEvosHeader) {
  const std::string text = TumTrajectoryToText({{1.5, core::Pose2(2, 3, std::numbers::pi / 2)}});
  EXPECT_EQ(text.substr(0, text.find('\n')), "# timestamp tx ty tz qx qy qz qw");
  std::vector<std::string_view> fields;
  const std::string line = text.substr(text.find('\n') + 1);
  SplitFields(std::string_view(line).substr(0, line.size() - 1), &fields);
  ASSERT_EQ(fields.size(), 8u);
  EXPECT_EQ(fields[0], "1.5");
  EXPECT_EQ(fields[3], "0");
  EXPECT_EQ(fields[4], "0");
  double qz = 0, qw = 0;
  ASSERT_TRUE(ParseDouble(fields[6], &qz) && ParseDouble(fields[7], &qw));
  EXPECT_NEAR(qz, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(qw, std::sqrt(0.5), 1e-15);
}

// evo's readers (evo/tools/file_interface.py, read_tum_trajectory_file and
// read_kitti_poses_file) split each line that does not start with '#' at single spaces with
// Python's csv module: every row must have exactly 8 (12) fields, so no double, leading or
// trailing spaces, no tabs, no blank lines.
void ExpectEvoReadable(const std::string& text, size_t fields_per_row) {
  std::istringstream in(text);
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("#")) continue;
    ++rows;
    size_t count = 0;
    for (size_t begin = 0;; ++count) {
      const size_t end = line.find(' ', begin);
      const std::string field = line.substr(begin, end - begin);
      double value = 0.0;
      EXPECT_TRUE(ParseDouble(field, &value)) << "'" << field << "' in '" << line << "'";
      if (end == std::string::npos) break;
      begin = end + 1;
    }
    EXPECT_EQ(count + 1, fields_per_row) << line;
  }
  EXPECT_EQ(rows, 50);
  EXPECT_EQ(text.find('\t'), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
}

TEST(TumTrajectory, WritesWhatEvosReadersAccept) {
  ExpectEvoReadable(TumTrajectoryToText(Wander()), 8);
  ExpectEvoReadable(KittiTrajectoryToText(Wander()), 12);
}

TEST(TumTrajectory, ProjectsSmallTiltsAndHeightsAndRefusesLargeTilts) {
  // A yaw of 0.5 rad followed by a 0.5° roll: allowed, z dropped, yaw kept to the tilt's order.
  const double roll = 0.5 * std::numbers::pi / 180.0;
  const double cy = std::cos(0.25), sy = std::sin(0.25), cr = std::cos(roll / 2),
               sr = std::sin(roll / 2);
  // q = q_yaw * q_roll (Hamilton, scalar last).
  const double qx = cy * sr, qy = sy * sr, qz = sy * cr, qw = cy * cr;
  char line[256];
  std::snprintf(line, sizeof(line), "0 1 2 0.9 %.17g %.17g %.17g %.17g\n", qx, qy, qz, qw);
  LineReader reader("t.tum", line);
  const auto poses = ReadTumTrajectory(reader);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_TRUE(poses[0].pose.IsApprox(core::Pose2(1, 2, 0.5), 1e-12, 1e-4));
  // 90° about x.
  EXPECT_EQ(TumError("# header\n0 0 0 0 0.7071067811865476 0 0 0.7071067811865476\n"),
            "t.tum:2: rotation is not about z: its axis is tilted 90° (more than 1°); omnilrf "
            "trajectories are planar (SE(2))");
}

TEST(TumTrajectory, RefusesMalformedLinesWithFileAndLine) {
  EXPECT_EQ(TumError("0 1 2 0 0 0 0\n"),
            "t.tum:1: missing column 8 (qw); a TUM line is 't x y z qx qy qz qw'");
  EXPECT_EQ(TumError("0 1 2 0 0 0 0 1\n0 1 2 0 0 0 0 1 7\n"),
            "t.tum:2: expected 8 columns (t x y z qx qy qz qw) in a TUM line, found 9");
  EXPECT_EQ(TumError("0 one 2 0 0 0 0 1\n"), "t.tum:1: column 2 (x) is not a finite number: 'one'");
  EXPECT_EQ(TumError("nan 1 2 0 0 0 0 1\n"), "t.tum:1: column 1 (t) is not a finite number: 'nan'");
  EXPECT_THAT(TumError("0 1 2 0 0 0 0 0\n"),
              HasSubstr("t.tum:1: quaternion (qx qy qz qw) has norm"));
  EXPECT_EQ(TumError("# only a header\n"), "t.tum: no pose in the TUM file");
}

TEST(KittiTrajectory, RoundTripsToOneNanometreWithFrameIndicesAsTimes) {
  const std::vector<TrajectoryPose> poses = Wander();
  LineReader reader("t.kitti", KittiTrajectoryToText(poses));
  const auto back = ReadKittiTrajectory(reader);
  ExpectSame(poses, back, false);
  for (size_t k = 0; k < back.size(); ++k) EXPECT_EQ(back[k].time_seconds, static_cast<double>(k));
}

TEST(KittiTrajectory, TakesTimesFromATimesFile) {
  const std::vector<TrajectoryPose> poses = Wander();
  std::vector<double> times;
  for (const auto& p : poses) times.push_back(p.time_seconds);
  LineReader reader("t.kitti", KittiTrajectoryToText(poses));
  ExpectSame(poses, ReadKittiTrajectory(reader, times), true);

  const std::vector<double> too_few = {0.0, 1.0};
  EXPECT_EQ(Error([&] {
              LineReader again("t.kitti", KittiTrajectoryToText(poses));
              ReadKittiTrajectory(again, too_few);
            }),
            "t.kitti: 50 poses but 2 times in the times file; a KITTI times file has one line "
            "per pose");
  LineReader times_reader("times.txt", "0.0\n# comment\n\n0.1\n");
  EXPECT_EQ(ReadTimes(times_reader), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(Error([] {
              LineReader bad("times.txt", "0.0 1\n");
              ReadTimes(bad);
            }),
            "times.txt:1: expected 1 columns (time_seconds) in a times line, found 2");
}

TEST(KittiTrajectory, RefusesMalformedLinesWithFileAndLine) {
  EXPECT_EQ(KittiError("1 0 0 0 0 1 0 0 0 0 1\n"),
            "t.kitti:1: missing column 12 (z); a KITTI line is 'r00 r01 r02 x r10 r11 r12 y r20 "
            "r21 r22 z'");
  EXPECT_THAT(KittiError("1 0 0 0 0 1 0 0 0 0 1 0 5\n"),
              HasSubstr("t.kitti:1: expected 12 columns"));
  EXPECT_EQ(KittiError("1 0 0 0 0 1 0 0 0 0 1 inf\n"),
            "t.kitti:1: column 12 (z) is not a finite number: 'inf'");
  EXPECT_THAT(KittiError("2 0 0 0 0 1 0 0 0 0 1 0\n"),
              HasSubstr("t.kitti:1: R (columns 1–3, 5–7, 9–11) is not a rotation: column 1 · "
                        "column 1 = 4"));
  // 90° about x: y → z.
  EXPECT_THAT(KittiError("1 0 0 0 0 0 -1 0 0 1 0 0\n"),
              HasSubstr("t.kitti:1: rotation is not about z: its axis is tilted 90°"));
  EXPECT_EQ(KittiError(""), "t.kitti: no pose in the KITTI file");
}

TEST(WriteTrajectory, ChoosesTheFormatByExtensionAndReadTrajectoryReadsItBack) {
  const std::filesystem::path dir = testing::ScratchDir("trajectory_formats");
  const std::vector<TrajectoryPose> poses = Wander();
  for (const char* name : {"t.tum", "t.kitti", "t.txt"}) {
    const std::string path = (dir / name).string();
    WriteTrajectory(path, poses);
    const std::string text = testing::Slurp(path);
    const TrajectoryFormat format = TrajectoryFormatForPath(path);
    EXPECT_EQ(text, TrajectoryToText(poses, format)) << name;
    ExpectSame(poses, ReadTrajectory(path), format != TrajectoryFormat::kKitti);
  }
  std::ofstream(dir / "times.txt") << "5\n6\n";
  std::ofstream(dir / "two.kitti") << KittiTrajectoryToText({poses[0], poses[1]});
  const auto timed = ReadTrajectory((dir / "two.kitti").string(),
                                    {.kitti_times_path = (dir / "times.txt").string()});
  ASSERT_EQ(timed.size(), 2u);
  EXPECT_EQ(timed[1].time_seconds, 6.0);
}

}  // namespace
}  // namespace omnilrf::experiments::io
