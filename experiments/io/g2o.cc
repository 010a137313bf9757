#include "experiments/io/g2o.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <map>
#include <sstream>
#include <string_view>

#include "experiments/io/atomic_file.h"
#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

double Number(const LineReader& reader, std::string_view tag, std::string_view field,
              size_t column) {
  double value = 0.0;
  if (!ParseDouble(field, &value) || !std::isfinite(value)) {
    reader.Fail(std::string(tag) + " column " + std::to_string(column) + " = '" +
                std::string(field.substr(0, 40)) + "' is not a finite number");
  }
  return value;
}

int Id(const LineReader& reader, std::string_view tag, std::string_view field, size_t column) {
  long long value = 0;
  if (!ParseInt64(field, &value) || value < 0 || value > 2147483647LL) {
    reader.Fail(std::string(tag) + " column " + std::to_string(column) + " = '" +
                std::string(field.substr(0, 40)) + "' is not a vertex id (an integer >= 0)");
  }
  return static_cast<int>(value);
}

void ExpectColumns(const LineReader& reader, std::string_view tag, size_t found, size_t expected,
                   const char* layout) {
  if (found != expected) {
    reader.Fail(std::string(tag) + " expects " + std::to_string(expected) + " columns (" + layout +
                "), found " + std::to_string(found));
  }
}

}  // namespace

G2oGraph ReadG2o(const std::string& path) {
  LineReader reader(path);
  return ReadG2o(reader);
}

G2oGraph ReadG2o(LineReader& reader) {
  G2oGraph graph;
  std::map<int, int> vertex_lines;  // id → line
  std::vector<std::string_view> fields;
  std::string_view line;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    const std::string_view tag = fields[0];
    if (tag == "VERTEX_SE2") {
      ExpectColumns(reader, tag, fields.size(), 5, "VERTEX_SE2 id x y theta");
      G2oVertex vertex{
          .id = Id(reader, tag, fields[1], 2),
          .pose = core::Pose2(Number(reader, tag, fields[2], 3), Number(reader, tag, fields[3], 4),
                              Number(reader, tag, fields[4], 5)),
          .line = reader.line_number()};
      if (const auto it = vertex_lines.find(vertex.id); it != vertex_lines.end()) {
        reader.Fail("VERTEX_SE2 " + std::to_string(vertex.id) +
                    " is declared again (first on line " + std::to_string(it->second) + ")");
      }
      vertex_lines[vertex.id] = vertex.line;
      graph.vertices.push_back(vertex);
    } else if (tag == "EDGE_SE2") {
      ExpectColumns(reader, tag, fields.size(), 12,
                    "EDGE_SE2 from to dx dy dtheta I11 I12 I13 I22 I23 I33");
      G2oEdge edge{.from = Id(reader, tag, fields[1], 2),
                   .to = Id(reader, tag, fields[2], 3),
                   .measurement = core::Pose2(Number(reader, tag, fields[3], 4),
                                              Number(reader, tag, fields[4], 5),
                                              Number(reader, tag, fields[5], 6)),
                   .line = reader.line_number()};
      double u[6];
      for (size_t i = 0; i < 6; ++i) u[i] = Number(reader, tag, fields[6 + i], 7 + i);
      edge.information << u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5];
      const Eigen::LLT<Eigen::Matrix3d> llt(edge.information);
      if (llt.info() != Eigen::Success ||
          !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0.0)) {
        reader.Fail("EDGE_SE2 " + std::to_string(edge.from) + " " + std::to_string(edge.to) +
                    ": the information matrix is not positive definite");
      }
      if (edge.from == edge.to) {
        reader.Fail("EDGE_SE2 " + std::to_string(edge.from) + " " + std::to_string(edge.to) +
                    " joins a vertex to itself");
      }
      graph.edges.push_back(edge);
    } else if (tag == "FIX") {
      ExpectColumns(reader, tag, fields.size(), 2, "FIX id");
      Id(reader, tag, fields[1], 2);
    } else {
      reader.Fail("unknown tag '" + std::string(tag.substr(0, 40)) +
                  "' (known: VERTEX_SE2, EDGE_SE2, FIX)");
    }
  }
  for (const G2oEdge& edge : graph.edges) {
    for (const int id : {edge.from, edge.to}) {
      if (!vertex_lines.contains(id)) {
        throw core::DataError(reader.path(), edge.line,
                              "EDGE_SE2 " + std::to_string(edge.from) + " " +
                                  std::to_string(edge.to) + " names vertex " + std::to_string(id) +
                                  ", which no VERTEX_SE2 declares");
      }
    }
  }
  return graph;
}

std::string G2oText(const G2oGraph& graph) {
  std::ostringstream out;
  for (const G2oVertex& v : graph.vertices) {
    out << "VERTEX_SE2 " << v.id << ' ' << ShortestNumber(v.pose.x()) << ' '
        << ShortestNumber(v.pose.y()) << ' ' << ShortestNumber(v.pose.theta()) << '\n';
  }
  for (const G2oEdge& e : graph.edges) {
    const Eigen::Matrix3d& i = e.information;
    out << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << ShortestNumber(e.measurement.x()) << ' '
        << ShortestNumber(e.measurement.y()) << ' ' << ShortestNumber(e.measurement.theta());
    for (const double value : {i(0, 0), i(0, 1), i(0, 2), i(1, 1), i(1, 2), i(2, 2)}) {
      out << ' ' << ShortestNumber(value);
    }
    out << '\n';
  }
  return out.str();
}

void WriteG2o(const std::string& path, const G2oGraph& graph) {
  WriteFileAtomically(path, G2oText(graph));
}

}  // namespace omnilrf::experiments::io
