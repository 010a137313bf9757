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
    for (const OptionDoc& doc : info.options) {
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
    for (const OptionDoc& doc : info.options) {
      options += (options.empty() ? "" : ",") + doc.key + "=" + doc.default_value;
    }
    EXPECT_NO_THROW(CreateScanMatcher(info.name, options)) << info.name << ": " << options;
  }
}

}  // namespace
}  // namespace omnilrf::solvers
