// `omnilrf calibrate rig`, `calibrate export` and `calibrate import` through the command line:
// a bad input ends with one line and exit 2 and leaves an existing rig file byte for byte as it
// was; a camera imported from Kalibr exports back to the same file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;

void Write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CalibrateRigCli, BadInputEndsWithOneLineAndLeavesTheRigFileUntouched) {
  const fs::path dir = omnilrf::testing::ScratchDir("calibrate_rig_cli");
  const std::string rig_text = "{\n  \"site\": \"the 6F lab\"\n}\n";  // a key kept as it is
  Write(dir / "rig.json", rig_text);
  Write(dir / "corners.csv", "image,corner,u0_opencv,X_mm,Y_mm,Z_mm\na.jpg,0,1,0,0,0\n");
  const std::string fixtures = std::string(OMNILRF_SOURCE_DIR) + "/tests/bad_inputs/fixtures";
  const CliRun run = RunOmnilrf("calibrate rig --images '" + fixtures + "/no_board' --corners '" +
                                    (dir / "corners.csv").string() + "' --board 6x7 --out '" +
                                    (dir / "rig.json").string() + "'",
                                dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("corners.csv:1: header has no 'v0_opencv' column"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
  EXPECT_EQ(Slurp(dir / "rig.json"), rig_text);
}

TEST(CalibrateRigCli, AKalibrCameraImportedExportsBackToTheSameNumbers) {
  const fs::path dir = omnilrf::testing::ScratchDir("calibrate_import_cli");
  const std::string camchain =
      "cam0:\n  camera_model: ds\n  intrinsics: [-0.2, 0.58, 250.5, 251.25, 630.75, 431.5]\n"
      "  distortion_model: none\n  distortion_coeffs: []\n  resolution: [1280, 960]\n"
      "  rostopic: /cam0/image_raw\n";
  Write(dir / "camchain.yaml", camchain);
  const CliRun in =
      RunOmnilrf("calibrate import --format kalibr --file '" + (dir / "camchain.yaml").string() +
                     "' --out '" + (dir / "rig.json").string() + "'",
                 dir);
  ASSERT_EQ(in.exit_code, 0) << in.err;
  const CliRun out =
      RunOmnilrf("calibrate export --format kalibr --rig '" + (dir / "rig.json").string() +
                     "' --out '" + (dir / "back.yaml").string() + "'",
                 dir);
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_THAT(Slurp(dir / "back.yaml"),
              HasSubstr("camera_model: ds\n  intrinsics: [-0.20000000000000001, "
                        "0.57999999999999996, 250.5, 251.25, 630.75, 431.5]"));
}

}  // namespace
