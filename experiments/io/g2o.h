// The g2o text format for 2D pose graphs (Kümmerle et al. 2011, "g2o: A general framework for
// graph optimization"; the files of Carlone's and Olson's benchmark datasets): one element a line,
//   VERTEX_SE2 id x y theta
//   EDGE_SE2 from to dx dy dtheta I11 I12 I13 I22 I23 I33   (the upper triangle of the information)
//   FIX id                                                  (accepted; the first vertex is fixed)
// Blank lines and lines starting with '#' are skipped. Any other tag is an error, as are an edge
// naming a vertex not declared above or below, a duplicate vertex id, and an information matrix
// that is not positive definite — each a core::DataError naming the file and the line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct G2oVertex {
  int id = 0;
  core::Pose2 pose;
  int line = 0;  // 1-based line in the file (0: not read from a file)
};

struct G2oEdge {
  int from = 0;
  int to = 0;
  core::Pose2 measurement;  // the pose of `to` in the frame of `from`
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  int line = 0;
};

struct G2oGraph {
  std::vector<G2oVertex> vertices;  // in file order
  std::vector<G2oEdge> edges;
};

// Reads a g2o file (plain or .gz). Throws core::DataError("<path>:<line>: <problem>").
G2oGraph ReadG2o(const std::string& path);
class LineReader;
G2oGraph ReadG2o(LineReader& reader);

// The g2o text of `graph` (numbers written shortest-exact, so a round trip is lossless).
std::string G2oText(const G2oGraph& graph);
// Writes G2oText atomically (no half-written file).
void WriteG2o(const std::string& path, const G2oGraph& graph);

}  // namespace omnilrf::experiments::io
