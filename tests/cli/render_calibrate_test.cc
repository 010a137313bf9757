// `omnilrf render` → `omnilrf calibrate centre --feature gray-board` / `calibrate mirror`:
// the rendered truth comes back through the command line; `calibrate horizon` on a synthetic band
// image; a rig file with a wrong type stops every step with its file:line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;

TEST(RenderCli, RenderedTruthIsRecoveredByTheCalibrateCommands) {
  const fs::path dir = omnilrf::testing::ScratchDir("render_cli");
  const std::string omni = (dir / "omni.png").string();
  const std::string photo = (dir / "mirror.png").string();
  const CliRun render =
      RunOmnilrf("render --seed 3 --out '" + omni + "' --mirror-photo '" + photo + "'", dir);
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const auto truth = nlohmann::json::parse(Slurp(dir / "omni.json"));
  EXPECT_EQ(truth["projection_centre_px"][0], 530.0);
  EXPECT_EQ(truth["rig"]["rotation_offset_degrees"], 4.75);

  const CliRun centre = RunOmnilrf("calibrate centre --feature gray-board --image '" + omni +
                                       "' --json '" + (dir / "centre.json").string() + "'",
                                   dir);
  ASSERT_EQ(centre.exit_code, 0) << centre.err;
  const auto c = nlohmann::json::parse(Slurp(dir / "centre.json"));
  EXPECT_NEAR(c["centre"][0].get<double>(), 530.0, 0.1);
  EXPECT_NEAR(c["centre"][1].get<double>(), 394.0, 0.1);

  const std::string rig = (dir / "rig.json").string();
  const CliRun mirror = RunOmnilrf(
      "calibrate mirror --image '" + photo + "' --px-per-mm 25 --rig '" + rig + "'", dir);
  ASSERT_EQ(mirror.exit_code, 0) << mirror.err;
  const auto m = nlohmann::json::parse(Slurp(dir / "rig.json"))["mirror"];
  EXPECT_NEAR(m["a_mm"].get<double>() / truth["mirror"]["a_mm"].get<double>(), 1.0, 0.01);
  EXPECT_NEAR(m["b_mm"].get<double>() / truth["mirror"]["b_mm"].get<double>(), 1.0, 0.01);

  // The wrong picture for each step: one line, exit 2, the rig file untouched.
  const std::string before = Slurp(rig);
  const CliRun wrong =
      RunOmnilrf("calibrate mirror --image '" + omni + "' --px-per-mm 25 --rig '" + rig + "'", dir);
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("not one hyperbola"));
  EXPECT_EQ(Slurp(rig), before);
  const CliRun no_board =
      RunOmnilrf("calibrate centre --feature gray-board --image '" + photo + "'", dir);
  EXPECT_EQ(no_board.exit_code, 2);
}

TEST(RenderCli, RotationOffsetFromASimulatedScanAndARender) {
  const fs::path dir = omnilrf::testing::ScratchDir("render_cli_rotation");
  ASSERT_EQ(RunOmnilrf("simulate --scene ncslab --sensor lms100 --scans 1 --out '" +
                           (dir / "sim").string() + "'",
                       dir)
                .exit_code,
            0);
  const std::string image = (dir / "ncslab.png").string();
  ASSERT_EQ(
      RunOmnilrf("render --scene ncslab --walkers 0 --board-radius 0 --out '" + image + "'", dir)
          .exit_code,
      0);
  const CliRun rotation = RunOmnilrf(
      "calibrate rotation --scan '" + (dir / "sim" / "scans.log").string() + "' --image '" + image +
          "' --centre 530 394 --json '" + (dir / "rotation.json").string() + "'",
      dir);
  ASSERT_EQ(rotation.exit_code, 0) << rotation.err;
  const auto r = nlohmann::json::parse(Slurp(dir / "rotation.json"));
  EXPECT_NEAR(r["offset_degrees"].get<double>(), 4.75, 0.5);  // one view; fig-5.17 pools four
  EXPECT_GE(r["pairs"].get<int>(), 5);
}

// Several rig poses pooled, as a user calibrates: per pose a simulated LMS-100 scan and a render
// at the same pose (simulate / render --x --y --theta-deg), matched with the LMS-100's break-point
// correction (--lrf). Unequal scan and image counts are one line, exit 2.
TEST(RenderCli, RotationOffsetPooledOverRigPosesWithTheLrfNamed) {
  const fs::path dir = omnilrf::testing::ScratchDir("render_cli_rotation_poses");
  ASSERT_EQ(RunOmnilrf("simulate --scene corridor-5f --sensor lms100 --scans 1 --out '" +
                           (dir / "at").string() + "'",
                       dir)
                .exit_code,
            0);
  const auto at = nlohmann::json::parse(Slurp(dir / "at" / "truth.json"))["poses"][0];
  const double x = at["x_meters"], y = at["y_meters"], theta = at["theta_radians"];
  // Rig poses relative to the sensor pose: (dx, dy) in m, dθ in degrees.
  const double offsets[3][3] = {{0.0, 0.0, 0.0}, {0.4, 0.3, 25.0}, {-0.4, -0.3, -30.0}};
  std::string files;
  for (int k = 0; k < 3; ++k) {
    const double px = x + std::cos(theta) * offsets[k][0] - std::sin(theta) * offsets[k][1];
    const double py = y + std::sin(theta) * offsets[k][0] + std::cos(theta) * offsets[k][1];
    const double heading = theta * 180.0 / M_PI + offsets[k][2];
    const std::string pose = " --x " + std::to_string(px) + " --y " + std::to_string(py) +
                             " --theta-deg " + std::to_string(heading);
    const fs::path sim = dir / ("sim" + std::to_string(k));
    const std::string image = (dir / ("pose" + std::to_string(k) + ".png")).string();
    ASSERT_EQ(RunOmnilrf("simulate --scene corridor-5f --sensor lms100 --scans 1 --out '" +
                             sim.string() + "'" + pose,
                         dir)
                  .exit_code,
              0);
    ASSERT_EQ(RunOmnilrf("render --scene corridor-5f --walkers 0 --board-radius 0 --out '" + image +
                             "'" + pose,
                         dir)
                  .exit_code,
              0);
    files += " --scan '" + (sim / "scans.log").string() + "' --image '" + image + "'";
  }
  const CliRun rotation =
      RunOmnilrf("calibrate rotation" + files + " --lrf lms100 --centre 530 394 --json '" +
                     (dir / "rotation.json").string() + "'",
                 dir);
  ASSERT_EQ(rotation.exit_code, 0) << rotation.err;
  const auto r = nlohmann::json::parse(Slurp(dir / "rotation.json"));
  EXPECT_NEAR(r["offset_degrees"].get<double>(), 4.75, 0.2);
  EXPECT_GE(r["pairs"].get<int>(), 10);
  const CliRun unequal = RunOmnilrf(
      "calibrate rotation --scan '" + (dir / "sim0" / "scans.log").string() + "' --scan '" +
          (dir / "sim1" / "scans.log").string() + "' --image '" + (dir / "pose0.png").string() +
          "' --centre 530 394 --json '" + (dir / "unequal.json").string() + "'",
      dir);
  EXPECT_EQ(unequal.exit_code, 2);
  EXPECT_THAT(unequal.err, HasSubstr("2 scans but 1 images"));
  EXPECT_EQ(std::count(unequal.err.begin(), unequal.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir / "unequal.json"));
}

// A BGR image dark inside `radius` about (400, 350), bright outside.
std::string WriteBandImage(const fs::path& dir, double radius) {
  cv::Mat image(700, 800, CV_8UC3);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double d = std::hypot(u - 400.0, v - 350.0) - radius;
      const auto level = static_cast<unsigned char>(40.0 + 160.0 * std::clamp(d + 0.5, 0.0, 1.0));
      image.at<cv::Vec3b>(v, u) = {level, level, level};
    }
  }
  const std::string path = (dir / "band.png").string();
  cv::imwrite(path, image);
  return path;
}

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CalibrateCli, HorizonMeasuresTheBandEdgeAndMergesIntoTheRig) {
  const fs::path dir = omnilrf::testing::ScratchDir("calibrate_horizon");
  const std::string image = WriteBandImage(dir, 300.4);
  const std::string rig = (dir / "rig.json").string();
  const CliRun run = RunOmnilrf("calibrate horizon --image '" + image +
                                    "' --centre 400 350 --expected-radius 310 --rig '" + rig + "'",
                                dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("HPVCL radius"));
  const auto h = nlohmann::json::parse(Slurp(rig))["horizon"];
  EXPECT_NEAR(h["radius_px"].get<double>(), 300.4, 0.15);
  EXPECT_EQ(h["azimuths"], 720);
  EXPECT_EQ(h["centre_px"], nlohmann::json({400.0, 350.0}));
  // The centre from the rig file when --centre is not given.
  const CliRun again = RunOmnilrf(
      "calibrate horizon --image '" + image + "' --expected-radius 310 --rig '" + rig + "'", dir);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("needs the projection centre"));
}

TEST(CalibrateCli, CenterIsAnAliasOfCentre) {
  const fs::path dir = omnilrf::testing::ScratchDir("calibrate_center_alias");
  const CliRun centre = RunOmnilrf("calibrate centre --help", dir);
  const CliRun center = RunOmnilrf("calibrate center --help", dir);
  EXPECT_EQ(centre.exit_code, 0);
  EXPECT_EQ(center.exit_code, 0);
  EXPECT_THAT(center.out, HasSubstr("Projection centre"));
}

TEST(CalibrateCli, ARigFileWithAWrongTypeStopsEveryStepWithItsLine) {
  const fs::path dir = omnilrf::testing::ScratchDir("calibrate_bad_rig");
  const std::string image = WriteBandImage(dir, 300.0);
  const fs::path rig = dir / "rig.json";
  const fs::path out = dir / "out.json";
  for (const auto& [text, line] :
       {std::pair{"{\n  \"centre\": \"abc\"\n}\n", 2},
        std::pair{"{\n  \"centre\": {\n    \"centre\": \"x\"\n  }\n}\n", 3}}) {
    WriteText(rig, text);
    for (const std::string& step :
         {"horizon --image '" + image + "' --centre 400 350", "centre --image '" + image + "'"}) {
      const CliRun run = RunOmnilrf(
          "calibrate " + step + " --rig '" + rig.string() + "' --json '" + out.string() + "'", dir);
      EXPECT_EQ(run.exit_code, 2) << step;
      EXPECT_THAT(run.err, ::testing::StartsWith("omnilrf: error: " + rig.string() + ":" +
                                                 std::to_string(line) + ": \"centre"))
          << run.err;
      EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
      EXPECT_FALSE(fs::exists(out)) << step;
      EXPECT_EQ(Slurp(rig), text);
    }
  }
}

}  // namespace
