// What every registered scan matcher promises, checked on analytic scenes (models/sensors/
// synthetic_scans.h). A new solver is covered here by its one registry line; toy_solver_test.cc
// proves it with a solver defined in one file of this test program.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "models/core/error.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/objective.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

class SolverConformance : public ::testing::TestWithParam<std::string> {
 protected:
  // A property the solver's registry entry declares not applicable is skipped with its reason
  // (shown by ctest and gtest), never silently.
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string property = test.substr(0, test.find('/'));
    for (const NotApplicable& na : DescribeSolver(GetParam()).not_applicable) {
      if (na.property == property) GTEST_SKIP() << GetParam() << ": " << na.reason;
    }
  }
  std::unique_ptr<ScanMatcher> Make() const { return CreateScanMatcher(GetParam()); }
  // A small offset every method (local ones included) must handle.
  sensors::synthetic::ScanPair pair_ = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.4, 0.3, 0.2), core::Pose2(0.25, -0.1, 0.06));
  core::Pose2 guess_ = core::Pose2(0.12, -0.02, 0.0);  // 0.15 m, 3.4° from the truth
};

TEST_P(SolverConformance, HasItsRegisteredName) { EXPECT_EQ(Make()->name(), GetParam()); }

TEST_P(SolverConformance, RecoversAKnownOffsetInARoom) {
  const MatchResult r = Make()->Match(pair_.reference, pair_.source, guess_);
  EXPECT_LT(r.pose.TranslationDistance(pair_.truth), 0.03) << r.BriefReport() << "; " << r.message;
  EXPECT_LT(r.pose.RotationDistance(pair_.truth), 0.01) << r.BriefReport() << "; " << r.message;
  EXPECT_LE(r.cost, r.initial_cost) << r.BriefReport();
  EXPECT_GT(r.wall_time_seconds, 0.0);
}

TEST_P(SolverConformance, RecoversAnOffsetFromANoisyScan) {
  const auto noisy = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(-0.5, 1.0, -0.4), core::Pose2(0.1, 0.2, -0.05),
      sensors::synthetic::ScanSpec{.noise_stddev = 0.01});
  const MatchResult r = Make()->Match(noisy.reference, noisy.source, core::Pose2(0.0, 0.1, -0.02));
  EXPECT_LT(r.pose.TranslationDistance(noisy.truth), 0.05) << r.BriefReport();
  EXPECT_LT(r.pose.RotationDistance(noisy.truth), 0.02) << r.BriefReport();
}

TEST_P(SolverConformance, ReportsTheSharedObjectiveAtItsPoses) {
  const auto matcher = Make();
  const MatchResult r = matcher->Match(pair_.reference, pair_.source, guess_);
  const Objective objective(pair_.reference, pair_.source, matcher->scoring_options());
  EXPECT_DOUBLE_EQ(r.cost, objective.Evaluate(r.pose));
  EXPECT_DOUBLE_EQ(r.initial_cost, objective.Evaluate(guess_));
}

TEST_P(SolverConformance, RespectsItsBudgetAndCountsEvaluations) {
  const auto matcher = Make();
  const MatchResult r = matcher->Match(pair_.reference, pair_.source, guess_);
  const SolverBudget budget = matcher->budget();
  if (budget.max_iterations > 0) {
    EXPECT_LE(r.iterations, budget.max_iterations);
  }
  if (budget.max_evaluations > 0) {
    EXPECT_LE(r.evaluations, budget.max_evaluations);
  }
  // Every search evaluates poses, through the objective or by pairing points (ICP).
  EXPECT_GT(r.evaluations, 0) << r.BriefReport();
  EXPECT_FALSE(std::string(ToString(r.termination)).empty());
}

TEST_P(SolverConformance, SameSeedGivesTheSameResult) {
  auto a = Make(), b = Make();
  a->set_seed(7);
  b->set_seed(7);
  const MatchResult ra = a->Match(pair_.reference, pair_.source, guess_);
  const MatchResult rb = b->Match(pair_.reference, pair_.source, guess_);
  const MatchResult ra2 = a->Match(pair_.reference, pair_.source, guess_);
  EXPECT_EQ(ra.pose.x(), rb.pose.x());
  EXPECT_EQ(ra.pose.y(), rb.pose.y());
  EXPECT_EQ(ra.pose.theta(), rb.pose.theta());
  EXPECT_EQ(ra.evaluations, rb.evaluations);
  EXPECT_EQ(ra.pose.x(), ra2.pose.x());
  EXPECT_EQ(ra.pose.theta(), ra2.pose.theta());
}

TEST_P(SolverConformance, MatchesAPreparedReferenceAsItsPoints) {
  auto matcher = Make();
  const PreparedReference prepared(pair_.reference, matcher->scoring_options());
  matcher->set_seed(11);
  const MatchResult plain = matcher->Match(pair_.reference, pair_.source, guess_);
  for (int round = 0; round < 2; ++round) {  // the second round reuses the prepared fields
    matcher->set_seed(11);
    const MatchResult r = matcher->Match(prepared, pair_.source, guess_);
    EXPECT_EQ(r.pose.x(), plain.pose.x()) << round;
    EXPECT_EQ(r.pose.y(), plain.pose.y()) << round;
    EXPECT_EQ(r.pose.theta(), plain.pose.theta()) << round;
    EXPECT_EQ(r.cost, plain.cost) << round;
    EXPECT_EQ(r.evaluations, plain.evaluations) << round;
  }
  ObjectiveOptions other = matcher->scoring_options();
  other.truncation_meters *= 2.0;
  const PreparedReference mismatched(pair_.reference, other);
  EXPECT_THROW(matcher->Match(mismatched, pair_.source, guess_), core::InvalidInput);
}

TEST_P(SolverConformance, RejectsEmptyNanAndSinglePointInput) {
  auto matcher = Make();
  const std::vector<Eigen::Vector2d> empty;
  const std::vector<Eigen::Vector2d> nans(50, Eigen::Vector2d(NAN, NAN));
  const std::vector<Eigen::Vector2d> single = {{1.0, 2.0}};
  for (const auto* bad : {&empty, &nans, &single}) {
    EXPECT_THROW(matcher->Match(*bad, pair_.source, guess_), core::InvalidInput);
    EXPECT_THROW(matcher->Match(pair_.reference, *bad, guess_), core::InvalidInput);
  }
  EXPECT_THROW(matcher->Match(pair_.reference, pair_.source, core::Pose2(NAN, 0, 0)),
               core::InvalidInput);
  sensors::LaserScan no_returns;
  no_returns.angle_increment = 0.01;
  no_returns.range_max = 10;
  no_returns.ranges.assign(100, std::numeric_limits<double>::infinity());
  EXPECT_THROW(matcher->Match(no_returns, no_returns, guess_), core::InvalidInput);
}

TEST_P(SolverConformance, FlagsAFeaturelessCorridorAsDegenerate) {
  const auto corridor = sensors::synthetic::MakePair(
      sensors::synthetic::Corridor(), core::Pose2(0, 0, 0), core::Pose2(0.3, 0.0, 0.0));
  const MatchResult r = Make()->Match(corridor.reference, corridor.source, core::Pose2());
  ASSERT_TRUE(r.degeneracy.has_value());
  EXPECT_TRUE(r.degeneracy->degenerate) << "condition " << r.degeneracy->condition;
  // Across the corridor and in heading it is still constrained.
  EXPECT_LT(std::abs(r.pose.y()), 0.03) << r.BriefReport();
  EXPECT_LT(std::abs(r.pose.theta()), 0.01) << r.BriefReport();
}

TEST_P(SolverConformance, DoesNotFlagARoomAsDegenerate) {
  const MatchResult r = Make()->Match(pair_.reference, pair_.source, guess_);
  ASSERT_TRUE(r.degeneracy.has_value());
  EXPECT_FALSE(r.degeneracy->degenerate) << "condition " << r.degeneracy->condition;
}

// A declared exception names a property of this suite and says why.
TEST(SolverConformanceExceptions, NameAPropertyOfTheSuiteAndAReason) {
  std::set<std::string> properties;
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  for (int i = 0; i < unit.total_test_suite_count(); ++i) {
    const ::testing::TestSuite& suite = *unit.GetTestSuite(i);
    if (std::string(suite.name()) != "EveryRegisteredSolver/SolverConformance") continue;
    for (int j = 0; j < suite.total_test_count(); ++j) {
      const std::string test = suite.GetTestInfo(j)->name();
      properties.insert(test.substr(0, test.find('/')));
    }
  }
  ASSERT_FALSE(properties.empty());
  for (const SolverInfo& info : DescribeSolvers()) {
    for (const NotApplicable& na : info.not_applicable) {
      EXPECT_TRUE(properties.count(na.property)) << info.name << ": " << na.property;
      EXPECT_FALSE(na.reason.empty()) << info.name << ": " << na.property;
    }
  }
}

std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (char c : info.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredSolver, SolverConformance,
                         ::testing::ValuesIn(RegisteredSolverNames()), TestName);

}  // namespace
}  // namespace omnilrf::solvers
