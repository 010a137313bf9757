#include "models/core/option_schema.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace omnilrf::core {
namespace {

using ::testing::HasSubstr;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

struct Example {
  double length_meters = 1.0;
  int count = 3;
  double fraction = 0.5;
  double angle_degrees = 10.0;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v({"length_m", "length"}, length_meters, "m", "a length", GreaterThan(0.0));
    v("count", count, "items", "a count", AtLeast(1));
    v("fraction", fraction, "", "a fraction", InHalfOpenRange(0.0, 1.0));
    v("angle_deg", angle_degrees, "deg", "an angle", InOpenRange(0.0, 90.0));
  }
  void Validate() const { CheckRules(*this, "example"); }
};

TEST(OptionRule, HoldsAndPrintsEachKind) {
  EXPECT_TRUE(AtLeast(2).Holds(2));
  EXPECT_FALSE(GreaterThan(0).Holds(0));
  EXPECT_TRUE(InRange(0, 1).Holds(1));
  EXPECT_FALSE(InHalfOpenRange(0, 1).Holds(0));
  EXPECT_FALSE(InOpenRange(0, 90).Holds(90));
  EXPECT_FALSE(AtLeast(0).Holds(std::nan("")));
  EXPECT_EQ(InOpenRange(0, 90).ToString(), "in (0, 90)");
  EXPECT_EQ(InHalfOpenRange(0, 1).ToString(), "in (0, 1]");
  EXPECT_EQ(OptionRule{}.ToString(), "");
}

TEST(OptionSchema, ReadsTypedKeysAndChecksTheirRules) {
  const Example e = ParseOptions("length_m=2.5,count=4", Example{}, "the example");
  EXPECT_EQ(e.length_meters, 2.5);
  EXPECT_EQ(e.count, 4);
  EXPECT_THAT([] { ParseOptions("count=0", Example{}, "the example"); },
              ThrowsMessage<InvalidOptions>(
                  StrEq("option 'count' = 0 items for the example: must be >= 1 items")));
  EXPECT_THAT([] { ParseOptions("angle_deg=90", Example{}, "the example"); },
              ThrowsMessage<InvalidOptions>(HasSubstr("must be in (0, 90) deg")));
  EXPECT_THAT([] { ParseOptions("colour=red", Example{}, "the example"); },
              ThrowsMessage<InvalidOptions>(HasSubstr("unknown option 'colour'")));
}

TEST(OptionSchema, AFormerNameIsReadWithANoticeAndNamedInItsErrors) {
  std::vector<std::string> notices;
  SetOptionNoticeHandler([&notices](const std::string& n) { notices.push_back(n); });
  EXPECT_EQ(ParseOptions("length=3", Example{}, "the example").length_meters, 3.0);
  EXPECT_THAT([] { ParseOptions("length=-3", Example{}, "the example"); },
              ThrowsMessage<InvalidOptions>(HasSubstr("option 'length' = -3 m")));
  EXPECT_THROW(ParseOptions("length=1,length_m=2", Example{}, "the example"), InvalidOptions);
  SetOptionNoticeHandler(nullptr);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0], "option 'length' is now called 'length_m' (the example)");
}

TEST(OptionSchema, ValidateNamesTheKeyNotTheField) {
  EXPECT_THAT([] { Example{.fraction = 0.0}.Validate(); },
              ThrowsMessage<InvalidOptions>(StrEq("example: fraction = 0; must be in (0, 1]")));
}

TEST(OptionSchema, DocumentsDefaultUnitRuleAndFormerName) {
  const std::vector<OptionDoc> docs = DocumentOptions(Example{}, "stage.");
  ASSERT_EQ(docs.size(), 4u);
  EXPECT_EQ(docs[0].key, "stage.length_m");
  EXPECT_EQ(docs[0].alias, "stage.length");
  EXPECT_EQ(docs[0].rule, "> 0");
  EXPECT_EQ(FormatOptionDocs({docs[1]}, ""), "stage.count=3 items (>= 1): a count\n");
}

}  // namespace
}  // namespace omnilrf::core
