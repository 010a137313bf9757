#include "models/core/option_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "models/core/error.h"

namespace omnilrf::core {
namespace {

using ::testing::HasSubstr;

TEST(OptionMap, ParsesKeyValueListsAndTypedValues) {
  OptionMap map = OptionMap::Parse(" swarm_size=30, inertia = 0.7 ,ring=true,name=thesis", "pso");
  EXPECT_EQ(map.Get<int>("swarm_size", 10), 30);
  EXPECT_DOUBLE_EQ(map.Get<double>("inertia", 0.0), 0.7);
  EXPECT_TRUE(map.Get<bool>("ring", false));
  EXPECT_EQ(map.Get<std::string>("name", ""), "thesis");
  EXPECT_EQ(map.Get<int>("absent", 7), 7);
  EXPECT_NO_THROW(map.RejectUnknown());
}

TEST(OptionMap, RejectsUnknownKeysAndListsTheKnownOnes) {
  OptionMap map = OptionMap::Parse("swarm_size=30,bogus=1", "solver 'pso'");
  map.Get<int>("swarm_size", 10);
  map.Get<double>("inertia", 0.7);
  try {
    map.RejectUnknown();
    FAIL() << "expected InvalidOptions";
  } catch (const InvalidOptions& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown option 'bogus' for solver 'pso'"));
    EXPECT_THAT(e.what(), HasSubstr("known: inertia, swarm_size"));
  }
}

TEST(OptionMap, RejectsMalformedItemsAndValues) {
  EXPECT_THROW(OptionMap::Parse("a=1,b"), InvalidOptions);
  EXPECT_THROW(OptionMap::Parse("=3"), InvalidOptions);
  EXPECT_THROW(OptionMap::Parse("a=1,a=2"), InvalidOptions);
  OptionMap map = OptionMap::Parse("n=3x,x=nan,y=1e999,flag=maybe,u=-1");
  EXPECT_THROW(map.Get<int>("n", 0), InvalidOptions);
  EXPECT_THROW(map.Get<double>("x", 0.0), InvalidOptions);
  EXPECT_THROW(map.Get<double>("y", 0.0), InvalidOptions);
  EXPECT_THROW(map.Get<bool>("flag", false), InvalidOptions);
  EXPECT_THROW(map.Get<std::uint64_t>("u", 0), InvalidOptions);
}

TEST(OptionMap, EmptyTextHasNoOptions) {
  EXPECT_TRUE(OptionMap::Parse("").empty());
  EXPECT_TRUE(OptionMap::Parse("   ").empty());
}

TEST(DataError, NamesFileAndLine) {
  EXPECT_STREQ(DataError("a.log", 12, "truncated FLASER").what(), "a.log:12: truncated FLASER");
  EXPECT_STREQ(DataError("a.log", 0, "cannot open").what(), "a.log: cannot open");
}

}  // namespace
}  // namespace omnilrf::core
