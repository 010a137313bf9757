#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "experiments/tables/experiment.h"
#include "models/core/error.h"

namespace omnilrf::experiments::tables {
namespace {

using ::testing::HasSubstr;

// The factories experiments.def lists, in its order.
const std::vector<std::string>& ListedFactories() {
  static const std::vector<std::string> names = {
#define OMNILRF_EXPERIMENT(factory) #factory,
#include "experiments/tables/experiments.def"
#undef OMNILRF_EXPERIMENT
  };
  return names;
}

// Factory name → the experiments/tables/*.cc files that define `Experiment Name() {`.
std::map<std::string, std::vector<std::string>> DefinedFactories() {
  const std::regex definition(R"(^Experiment (\w+)\(\) \{)");
  std::map<std::string, std::vector<std::string>> defined;
  const std::filesystem::path dir =
      std::filesystem::path(OMNILRF_SOURCE_DIR) / "experiments/tables";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".cc") continue;
    std::ifstream in(entry.path());
    std::string line;
    std::smatch match;
    while (std::getline(in, line)) {
      if (std::regex_search(line, match, definition)) {
        defined[match[1]].push_back(entry.path().filename().string());
      }
    }
  }
  return defined;
}

TEST(Registry, IdsAreUniqueAndTitled) {
  std::set<std::string> ids;
  for (const auto& e : Registry()) {
    EXPECT_TRUE(ids.insert(e.id).second) << e.id;
    EXPECT_FALSE(e.title.empty()) << e.id;
    EXPECT_TRUE(e.run) << e.id;
  }
  EXPECT_TRUE(ids.count("table-5.1"));
  EXPECT_TRUE(ids.count("table-5.2"));
  EXPECT_TRUE(ids.count("table-5.3"));
}

TEST(Registry, HoldsOneExperimentPerLineOfTheList) {
  EXPECT_EQ(Registry().size(), ListedFactories().size());
  const std::set<std::string> unique(ListedFactories().begin(), ListedFactories().end());
  EXPECT_EQ(unique.size(), ListedFactories().size()) << "a factory is listed twice";
}

// A file that defines an experiment and is not listed would build and never run: every factory
// defined in experiments/tables is listed in experiments.def, and every listed one is defined in
// exactly one file.
TEST(Registry, EveryExperimentFileContributesItsFactories) {
  const auto defined = DefinedFactories();
  ASSERT_FALSE(defined.empty()) << "no experiment source found under " << OMNILRF_SOURCE_DIR;
  const std::set<std::string> listed(ListedFactories().begin(), ListedFactories().end());
  for (const auto& [factory, files] : defined) {
    EXPECT_TRUE(listed.count(factory))
        << files.front() << " defines " << factory << "() but experiments.def does not list it";
    EXPECT_EQ(files.size(), 1u) << factory << "() is defined in several files";
  }
  for (const std::string& factory : listed) {
    EXPECT_TRUE(defined.count(factory))
        << "experiments.def lists " << factory << " but no experiments/tables/*.cc defines it";
  }
}

// One experiment per file, shared fixtures in files of their own. The files listed here still
// hold several and are being split (issue 19).
TEST(Registry, EachFileDefinesOneExperiment) {
  const std::set<std::string> not_yet_split = {"omni_experiments.cc", "calibration_experiments.cc"};
  std::map<std::string, std::vector<std::string>> by_file;
  for (const auto& [factory, files] : DefinedFactories()) {
    for (const std::string& file : files) by_file[file].push_back(factory);
  }
  for (const auto& [file, factories] : by_file) {
    if (not_yet_split.count(file)) continue;
    EXPECT_EQ(factories.size(), 1u) << file << " defines " << factories.size() << " experiments";
  }
}

TEST(Registry, SelectsByIdInTheGivenOrderWithoutDuplicates) {
  const auto selected = SelectExperiments("table-5.2,table-5.1,table-5.2");
  ASSERT_EQ(selected.size(), 2u);
  EXPECT_EQ(selected[0]->id, "table-5.2");
  EXPECT_EQ(selected[1]->id, "table-5.1");
  EXPECT_EQ(SelectExperiments("").size(), Registry().size());
}

TEST(Registry, UnknownIdIsAnErrorListingTheKnownOnes) {
  try {
    SelectExperiments("table-5.1,no-such-id");
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown experiment id 'no-such-id'"));
    EXPECT_THAT(e.what(), HasSubstr("table-5.1"));
  }
}

}  // namespace
}  // namespace omnilrf::experiments::tables
