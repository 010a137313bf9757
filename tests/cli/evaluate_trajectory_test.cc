// End-to-end tests of `omnilrf evaluate ape` and `omnilrf evaluate rpe`: the JSON and CSV they
// write, and the one-line error (exit 2, nothing written) on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// A 20-pose arc as TUM (the reference) and, moved by 0.5 m along x, in omnilrf's format.
void WriteArcs(const fs::path& dir) {
  std::ofstream tum(dir / "reference.tum");
  std::ofstream txt(dir / "estimate.txt");
  tum << "# timestamp tx ty tz qx qy qz qw\n";
  for (int k = 0; k < 20; ++k) {
    const double theta = 0.1 * k, x = 2.0 * std::sin(theta), y = 2.0 - 2.0 * std::cos(theta);
    tum << 0.5 * k << " " << x << " " << y << " 0 0 0 " << std::sin(theta / 2) << " "
        << std::cos(theta / 2) << "\n";
    txt << 0.5 * k + 0.003 << " " << x + 0.5 << " " << y << " " << theta << "\n";
  }
}

void ExpectOneLineErrorAndNothingWritten(const CliRun& run, const fs::path& out,
                                         const std::string& fragment) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("omnilrf: error: "));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(fragment));
  EXPECT_TRUE(fs::is_empty(out)) << fs::begin(fs::directory_iterator(out))->path();
}

TEST(EvaluateApe, WritesEvoStatisticsAsJsonAndOneCsvRowPerPair) {
  const fs::path dir = omnilrf::testing::ScratchDir("evaluate_ape");
  WriteArcs(dir);
  const std::string inputs = "--reference '" + (dir / "reference.tum").string() + "' --estimate '" +
                             (dir / "estimate.txt").string() + "'";
  const CliRun raw =
      RunOmnilrf("evaluate ape " + inputs + " --json '" + (dir / "raw.json").string() +
                     "' --csv '" + (dir / "raw.csv").string() + "'",
                 dir);
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_THAT(raw.out, HasSubstr("translation_m"));
  const nlohmann::json json = nlohmann::json::parse(Slurp(dir / "raw.json"));
  for (const char* group : {"translation_m", "rotation_deg"}) {
    for (const char* key : {"rmse", "mean", "median", "std", "min", "max"}) {
      EXPECT_TRUE(json.at(group).at(key).is_number()) << group << "." << key;
    }
  }
  EXPECT_EQ(json.at("pairs"), 20);
  EXPECT_EQ(json.at("align"), "none");
  EXPECT_EQ(json.at("metric"), "ape");
  EXPECT_NEAR(json["translation_m"]["rmse"].get<double>(), 0.5, 1e-5);
  EXPECT_NEAR(json["rotation_deg"]["max"].get<double>(), 0.0, 1e-3);
  const std::string csv = Slurp(dir / "raw.csv");
  EXPECT_THAT(csv, StartsWith("reference_time_s,estimate_time_s,translation_error_m,"
                              "rotation_error_deg\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);

  const CliRun aligned = RunOmnilrf(
      "evaluate ape " + inputs + " --align se2 --json '" + (dir / "aligned.json").string() + "'",
      dir);
  ASSERT_EQ(aligned.exit_code, 0) << aligned.err;
  const nlohmann::json fit = nlohmann::json::parse(Slurp(dir / "aligned.json"));
  EXPECT_EQ(fit.at("align"), "se2");
  EXPECT_NEAR(fit["translation_m"]["max"].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(fit["alignment"]["x_m"].get<double>(), -0.5, 1e-4);
}

TEST(EvaluateRpe, ChainsPairsByMetresAndNamesItsSettings) {
  const fs::path dir = omnilrf::testing::ScratchDir("evaluate_rpe");
  WriteArcs(dir);
  const CliRun run =
      RunOmnilrf("evaluate rpe --reference '" + (dir / "reference.tum").string() +
                     "' --estimate '" + (dir / "estimate.txt").string() +
                     "' --delta 1 --delta-unit m --json '" + (dir / "rpe.json").string() + "'",
                 dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(Slurp(dir / "rpe.json"));
  EXPECT_EQ(json.at("metric"), "rpe");
  EXPECT_EQ(json.at("delta_unit"), "m");
  EXPECT_GT(json.at("pairs").get<int>(), 2);
  // A translated copy moves exactly like the reference.
  EXPECT_NEAR(json["translation_m"]["max"].get<double>(), 0.0, 1e-4);
}

TEST(EvaluateApe, BadInputIsOneLineExitTwoAndWritesNothing) {
  const fs::path dir = omnilrf::testing::ScratchDir("evaluate_ape_bad");
  WriteArcs(dir);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(dir / "bad.tum") << "# t x y z qx qy qz qw\n0 1 2 0 0 0 0 1\n0.5 1 two 0 0 0 0 1\n";
  std::ofstream(dir / "late.txt") << "500 0 0 0\n501 0 0 0\n";
  std::ofstream(dir / "one.txt") << "0 0 0 0\n";
  const std::string reference = "--reference '" + (dir / "reference.tum").string() + "'";
  const std::string outputs =
      " --json '" + (out / "e.json").string() + "' --csv '" + (out / "e.csv").string() + "'";
  ExpectOneLineErrorAndNothingWritten(
      RunOmnilrf("evaluate ape " + reference + " --estimate '" + (dir / "bad.tum").string() + "'" +
                     outputs,
                 dir),
      out, (dir / "bad.tum").string() + ":3: column 3 (y) is not a finite number: 'two'");
  ExpectOneLineErrorAndNothingWritten(
      RunOmnilrf("evaluate ape " + reference + " --estimate '" + (dir / "late.txt").string() + "'" +
                     outputs,
                 dir),
      out, (dir / "late.txt").string() + ": no pose within 0.01 s of a reference pose");
  ExpectOneLineErrorAndNothingWritten(
      RunOmnilrf("evaluate ape " + reference + " --align se2 --estimate '" +
                     (dir / "one.txt").string() + "'" + outputs,
                 dir),
      out, "--align se2 needs at least 2");
  ExpectOneLineErrorAndNothingWritten(
      RunOmnilrf("evaluate rpe " + reference + " --delta 1.5 --estimate '" +
                     (dir / "reference.tum").string() + "'" + outputs,
                 dir),
      out, "--delta 1.5: must be a whole number of frames");
}

TEST(Localize, WritesTumThatEvoReadsAndThatEvaluateApeTakesBack) {
  const fs::path dir = omnilrf::testing::ScratchDir("localize_tum");
  const fs::path fixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
  const std::string log = "--log '" + (fixtures / "good.log").string() + "' --solver icp-line";
  ASSERT_EQ(
      RunOmnilrf("localize " + log + " --out '" + (dir / "t.tum").string() + "'", dir).exit_code,
      0);
  ASSERT_EQ(
      RunOmnilrf("localize " + log + " --out '" + (dir / "t.txt").string() + "'", dir).exit_code,
      0);
  // evo's read_tum_trajectory_file: '#' lines skipped, the rest split at single spaces into 8.
  std::istringstream tum(Slurp(dir / "t.tum"));
  int rows = 0;
  for (std::string line; std::getline(tum, line);) {
    if (line.starts_with("#")) continue;
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ' '), 7) << line;
    EXPECT_THAT(line, ::testing::Not(::testing::HasSubstr("  ")));
    EXPECT_NE(line.back(), ' ');
  }
  EXPECT_GT(rows, 0);
  const CliRun ape =
      RunOmnilrf("evaluate ape --reference '" + (dir / "t.txt").string() + "' --estimate '" +
                     (dir / "t.tum").string() + "' --json '" + (dir / "ape.json").string() + "'",
                 dir);
  ASSERT_EQ(ape.exit_code, 0) << ape.err;
  const nlohmann::json json = nlohmann::json::parse(Slurp(dir / "ape.json"));
  EXPECT_EQ(json.at("pairs").get<int>(), rows);
  EXPECT_LT(json["translation_m"]["max"].get<double>(), 1e-8);
}

TEST(EvaluateRelations, WritesOneCsvRowPerRelationAndTheSquaredErrors) {
  const fs::path dir = omnilrf::testing::ScratchDir("evaluate_relations_csv");
  const fs::path fixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
  const CliRun run =
      RunOmnilrf("evaluate relations --trajectory '" + (fixtures / "trajectory.txt").string() +
                     "' --relations '" + (fixtures / "good.relations.txt").string() + "' --json '" +
                     (dir / "r.json").string() + "' --csv '" + (dir / "r.csv").string() + "'",
                 dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(Slurp(dir / "r.json"));
  EXPECT_TRUE(json.at("squared_translation_m2").at("mean").is_number());
  EXPECT_TRUE(json.at("squared_rotation_deg2").at("std").is_number());
  const std::string csv = Slurp(dir / "r.csv");
  EXPECT_THAT(csv, StartsWith("t1_s,t2_s,translation_error_m,rotation_error_deg,"
                              "squared_translation_error_m2,squared_rotation_error_deg2\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + json.at("relations_used").get<int>());
}

}  // namespace
