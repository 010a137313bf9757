// `omnilrf render` → `omnilrf calibrate center --feature gray-board` / `calibrate mirror`:
// the rendered truth comes back through the command line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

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

  const CliRun centre = RunOmnilrf("calibrate center --feature gray-board --image '" + omni +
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
      RunOmnilrf("calibrate center --feature gray-board --image '" + photo + "'", dir);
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

}  // namespace
