#include "solvers/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "models/core/error.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/pso.h"

namespace omnilrf::solvers {
namespace {

using ::testing::HasSubstr;

TEST(Registry, UnknownNameListsTheKnownOnes) {
  try {
    CreateScanMatcher("simulated-annealing");
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown solver 'simulated-annealing'"));
    EXPECT_THAT(e.what(), HasSubstr("pso"));
    EXPECT_THAT(e.what(), HasSubstr("icp-line"));
  }
}

TEST(Registry, UnknownKeyListsTheKnownKeys) {
  try {
    CreateScanMatcher("pso", "swarm=3");
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_THAT(e.what(), HasSubstr("swarm"));
    EXPECT_THAT(e.what(), HasSubstr("swarm_size"));
  }
}

TEST(Registry, BadValuesAndEnumsAreErrors) {
  EXPECT_THROW(CreateScanMatcher("pso", "swarm_size=1"), core::InvalidOptions);
  EXPECT_THROW(CreateScanMatcher("pso", "swarm_size=3x"), core::InvalidOptions);
  EXPECT_THROW(CreateScanMatcher("pso", "topology=star"), core::InvalidOptions);
  EXPECT_THROW(CreateScanMatcher("nlopt:NOT_AN_ALGORITHM"), core::InvalidOptions);
  EXPECT_THROW(CreateScanMatcher("pso+"), core::InvalidOptions);
}

TEST(Registry, OptionsReachTheSolverAndHybridsPrefixThem) {
  auto pso = CreateScanMatcher("pso", "swarm_size=12,max_iterations=7");
  EXPECT_EQ(pso->budget().max_evaluations, 12 * 8);
  auto hybrid = CreateScanMatcher("pso+icp-line", "pso.swarm_size=10,icp-line.max_iterations=5");
  EXPECT_EQ(hybrid->name(), "pso+icp-line");
  EXPECT_EQ(hybrid->budget().max_iterations, PsoOptions::Global().max_iterations + 5);
  EXPECT_THROW(CreateScanMatcher("pso+icp-line", "swarm_size=10"), core::InvalidOptions);
}

TEST(Registry, AnyNloptAlgorithmIsAvailableByItsName) {
  EXPECT_EQ(CreateScanMatcher("nlopt:LN_SBPLX")->name(), "nlopt:LN_SBPLX");
  EXPECT_EQ(CreateScanMatcher("nlopt:LD_LBFGS")->name(), "nlopt:LD_LBFGS");
}

TEST(Registry, DescribesEveryRegisteredSolverWithDefaultsAndUnits) {
  const std::vector<SolverInfo> infos = DescribeSolvers();
  ASSERT_EQ(infos.size(), RegisteredSolverNames().size());
  for (const SolverInfo& info : infos) {
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_FALSE(info.options.empty()) << info.name;
    for (const core::OptionDoc& doc : info.options) {
      EXPECT_FALSE(doc.key.empty());
      EXPECT_FALSE(doc.default_value.empty()) << info.name << " " << doc.key;
      EXPECT_FALSE(doc.description.empty()) << info.name << " " << doc.key;
    }
    EXPECT_EQ(CreateScanMatcher(info.name)->name(), info.name);
  }
}

TEST(Registry, EveryDocumentedKeyIsAccepted) {
  for (const SolverInfo& info : DescribeSolvers()) {
    std::string options;
    for (const core::OptionDoc& doc : info.options) {
      options += (options.empty() ? "" : ",") + doc.key + "=" + doc.default_value;
    }
    EXPECT_NO_THROW(CreateScanMatcher(info.name, options)) << info.name << ": " << options;
  }
}

// A key whose unit is physical carries it, so `window_xy_m=1` cannot be misread as degrees.
TEST(Registry, KeysWithAPhysicalUnitCarryItAsASuffix) {
  const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"m", "_m"}, {"deg", "_deg"}, {"rad", "_rad"}, {"m/m", "_m_per_m"}, {"s", "_s"}};
  for (const SolverInfo& info : DescribeSolvers()) {
    for (const core::OptionDoc& doc : info.options) {
      for (const auto& [unit, suffix] : suffixes) {
        if (doc.unit != unit) continue;
        EXPECT_TRUE(doc.key.size() > suffix.size() &&
                    doc.key.compare(doc.key.size() - suffix.size(), suffix.size(), suffix) == 0)
            << info.name << ": " << doc.key << " [" << doc.unit << "]";
      }
    }
  }
}

TEST(Registry, ABrokenRuleNamesTheKeyAsTypedItsUnitAndTheRule) {
  EXPECT_THAT([] { CreateScanMatcher("pso", "window_xy_m=-1"); },
              ::testing::ThrowsMessage<core::InvalidOptions>(::testing::StrEq(
                  "option 'window_xy_m' = -1 m for solver 'pso': must be >= 0 m")));
  EXPECT_THAT([] { CreateScanMatcher("pso+icp-line", "icp-line.trim_fraction=0"); },
              ::testing::ThrowsMessage<core::InvalidOptions>(::testing::HasSubstr(
                  "option 'icp-line.trim_fraction' = 0 for solver 'pso+icp-line': must be in "
                  "(0, 1]")));
  // By its former name, the message names what the user typed.
  EXPECT_THAT([] { CreateScanMatcher("correlative", "window_theta=200"); },
              ::testing::ThrowsMessage<core::InvalidOptions>(
                  ::testing::HasSubstr("option 'window_theta' = 200 deg")));
}

TEST(Registry, FormerKeyNamesStillWorkWithOneNotice) {
  std::vector<std::string> notices;
  core::SetOptionNoticeHandler([&notices](const std::string& n) { notices.push_back(n); });
  const auto a = CreateScanMatcher("nlopt:GN_DIRECT_L", "window_xy=0.4");
  const auto b = CreateScanMatcher("nlopt:GN_DIRECT_L", "window_xy=0.4");
  core::SetOptionNoticeHandler(nullptr);
  ASSERT_EQ(notices.size(), 1u);  // once per process, however often it is read
  EXPECT_EQ(notices[0],
            "option 'window_xy' is now called 'window_xy_m' (solver 'nlopt:GN_DIRECT_L')");
  EXPECT_EQ(a->default_window()->xy_meters, 0.4);
  EXPECT_THROW(CreateScanMatcher("pso", "window_xy=0.4,window_xy_m=0.5"), core::InvalidOptions);
}

TEST(Registry, TheProblemOwnsTheWindowAGlobalSearchExplores) {
  auto pso = CreateScanMatcher("pso+icp-line");
  EXPECT_EQ(pso->default_window()->xy_meters, PsoOptions::Global().window.xy_meters);
  EXPECT_FALSE(CreateScanMatcher("icp-line")->default_window().has_value());
  // A window set by the caller replaces the solver's: the swarm stays inside it, although the
  // truth (the identity) lies outside.
  auto narrow = CreateScanMatcher("pso");
  narrow->set_search_window(SearchWindow{.xy_meters = 0.01, .theta_degrees = 0.5});
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.4, 0.3, 0.2), core::Pose2(0.25, -0.1, 0.06));
  const core::Pose2 guess(0.12, -0.02, 0.0);
  const MatchResult r = narrow->Match(pair.reference, pair.source, guess);
  EXPECT_LE(std::abs(r.pose.x() - guess.x()), 0.01 + 1e-12);
  EXPECT_LE(std::abs(r.pose.y() - guess.y()), 0.01 + 1e-12);
  EXPECT_LE(std::abs(r.pose.theta() - guess.theta()), 0.5 * M_PI / 180 + 1e-12);
  const MatchResult wide = CreateScanMatcher("pso")->Match(pair.reference, pair.source, guess);
  EXPECT_LT(wide.pose.TranslationDistance(pair.truth), 0.03);
}

}  // namespace
}  // namespace omnilrf::solvers
