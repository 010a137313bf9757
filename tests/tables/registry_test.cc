#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "experiments/tables/experiment.h"
#include "models/core/error.h"

namespace omnilrf::experiments::tables {
namespace {

using ::testing::HasSubstr;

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
