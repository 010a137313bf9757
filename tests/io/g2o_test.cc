// The g2o pose-graph format: a lossless round trip and one file:line error per kind of bad line.
#include "experiments/io/g2o.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

using ::testing::HasSubstr;

G2oGraph Parse(const std::string& text) {
  LineReader reader("graph.g2o", text);
  return ReadG2o(reader);
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const core::DataError& e) {
    return e.what();
  }
  return "no error";
}

constexpr const char* kGood =
    "# a triangle\n"
    "VERTEX_SE2 0 0 0 0\n"
    "VERTEX_SE2 1 1 0 1.5707963267948966\n"
    "FIX 0\n"
    "VERTEX_SE2 2 1 1 3.141592653589793\n"
    "EDGE_SE2 0 1 1 0 1.5707963267948966 500 0 0 500 0 5000\n"
    "EDGE_SE2 1 2 1 0 1.5707963267948966 500 1 0 500 0 5000\n"
    "EDGE_SE2 2 0 1.4142135623730951 0.1 0.7853981633974483 50 0 0 50 0 500\n";

TEST(G2o, ReadsVerticesEdgesAndTheUpperTriangleOfTheInformation) {
  const G2oGraph graph = Parse(kGood);
  ASSERT_EQ(graph.vertices.size(), 3u);
  ASSERT_EQ(graph.edges.size(), 3u);
  EXPECT_EQ(graph.vertices[2].id, 2);
  EXPECT_EQ(graph.vertices[2].line, 5);
  EXPECT_DOUBLE_EQ(graph.edges[1].information(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(graph.edges[1].information(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(graph.edges[0].information(2, 2), 5000.0);
}

TEST(G2o, RoundTripsExactly) {
  const G2oGraph graph = Parse(kGood);
  const G2oGraph again = Parse(G2oText(graph));
  EXPECT_EQ(G2oText(again), G2oText(graph));
  EXPECT_EQ(again.vertices[1].pose.theta(), graph.vertices[1].pose.theta());
}

TEST(G2o, NamesFileAndLineOfEachBadLine) {
  EXPECT_THAT(ErrorOf("VERTEX_SE2 0 0 0 0\nVERTEX_XYZ 1 0 0 0\n"),
              HasSubstr("graph.g2o:2: unknown tag 'VERTEX_XYZ'"));
  EXPECT_THAT(ErrorOf("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n"),
              HasSubstr("graph.g2o:2: EDGE_SE2 0 7 names vertex 7, which no VERTEX_SE2 declares"));
  EXPECT_THAT(
      ErrorOf("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n"),
      HasSubstr("graph.g2o:3: EDGE_SE2 0 1: the information matrix is not positive definite"));
  EXPECT_THAT(ErrorOf("VERTEX_SE2 0 0 0\n"),
              HasSubstr("graph.g2o:1: VERTEX_SE2 expects 5 columns"));
  EXPECT_THAT(ErrorOf("VERTEX_SE2 0 0 nan 0\n"), HasSubstr("graph.g2o:1: VERTEX_SE2 column 4"));
  EXPECT_THAT(ErrorOf("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0\n"),
              HasSubstr("graph.g2o:2: VERTEX_SE2 0 is declared again (first on line 1)"));
}

}  // namespace
}  // namespace omnilrf::experiments::io
