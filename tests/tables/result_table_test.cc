#include "experiments/io/result_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

using ::testing::HasSubstr;

ResultTable Example() {
  ResultTable r;
  r.id = "table-x";
  r.title = "An example";
  r.table.columns = {"row", "angles (of 361)", "share (%)"};
  r.table.AddRow({std::string("0"), std::int64_t{12}, 3.3241});
  r.table.AddRow({std::string("a,b \"q\""), std::int64_t{4}, NAN});
  Table thesis;
  thesis.columns = {"row", "share (%)"};
  thesis.AddRow({std::string("0"), 3.3});
  r.thesis = thesis;
  r.thesis_source = "thesis Table X";
  r.seeds = {1};
  return r;
}

TEST(ResultTable, JsonKeepsNumbersAsNumbersAndNaNAsNull) {
  const nlohmann::json j = ResultToJson(Example());
  EXPECT_EQ(j["id"], "table-x");
  EXPECT_TRUE(j["rows"][0][1].is_number_integer());
  EXPECT_TRUE(j["rows"][0][2].is_number_float());
  EXPECT_TRUE(j["rows"][1][2].is_null());
  EXPECT_EQ(j["thesis"]["source"], "thesis Table X");
  for (const char* key : {"id", "title", "columns", "rows", "thesis", "notes", "config", "seeds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(ResultTable, CsvQuotesOnlyWhereNeeded) {
  const std::string csv = TableToCsv(Example().table);
  EXPECT_THAT(csv, HasSubstr("row,angles (of 361),share (%)\n"));
  EXPECT_THAT(csv, HasSubstr("0,12,3.3241\n"));
  EXPECT_THAT(csv, HasSubstr("\"a,b \"\"q\"\"\",4,nan\n"));
}

TEST(ResultTable, SideBySidePutsThesisColumnsBesideOurs) {
  const std::string md = SideBySideMarkdown(Example());
  EXPECT_THAT(
      md, HasSubstr("| row | angles (of 361) | share (%) | │ | thesis: row | thesis: share (%) |"));
  EXPECT_THAT(md, HasSubstr("| 0 | 12 | 3.324 | │ | 0 | 3.3 |"));
}

TEST(ResultTable, RejectsRowsOfTheWrongWidth) {
  Table t;
  t.columns = {"a", "b"};
  EXPECT_THROW(t.AddRow({std::int64_t{1}}), core::InvalidInput);
}

}  // namespace
}  // namespace omnilrf::experiments::io
