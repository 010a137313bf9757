// `omnilrf graph optimize`: any SE(2) pose graph in g2o format → the optimised graph.
#include <iostream>
#include <memory>
#include <string>

#include "experiments/cli/command.h"
#include "experiments/io/g2o.h"
#include "models/core/option_schema.h"
#include "solvers/pose_graph.h"

namespace omnilrf::experiments::cli {

void AddGraphCommand(CLI::App& app) {
  CLI::App* graph = app.add_subcommand("graph", "2D pose graphs (g2o VERTEX_SE2 / EDGE_SE2)");
  graph->require_subcommand(1);
  struct Args {
    std::string in;
    std::string out;
    std::string options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* optimize = graph->add_subcommand(
      "optimize",
      "Optimise an SE(2) pose graph (g2o text) with Ceres, the first vertex fixed; edges between "
      "vertices whose ids differ by more than 1 are taken as loop closures (robust Cauchy loss)");
  optimize->add_option("in", args->in, "g2o file (VERTEX_SE2, EDGE_SE2, FIX; plain or .gz)")
      ->required();
  optimize->add_option("--out", args->out, "optimised g2o file to write")->required();
  optimize->add_option("--options", args->options, "key=value,... (listed below)");
  optimize->footer("Options (key=default unit (rule): what it does):\n" +
                   core::FormatOptionDocs(core::DocumentOptions(solvers::PoseGraphOptions{})));
  optimize->callback([args] {
    const solvers::PoseGraphOptions options =
        core::ParseOptions(args->options, solvers::PoseGraphOptions{}, "the pose graph");
    io::G2oGraph file = io::ReadG2o(args->in);
    solvers::PoseGraph pose_graph;
    for (const io::G2oVertex& v : file.vertices) pose_graph.SetNode(v.id, v.pose);
    for (const io::G2oEdge& e : file.edges) {
      pose_graph.AddEdge({.from = e.from,
                          .to = e.to,
                          .measurement = e.measurement,
                          .information = e.information,
                          .loop_closure = e.to - e.from > 1 || e.from - e.to > 1});
    }
    const solvers::PoseGraphSummary summary = pose_graph.Optimize(options);
    for (io::G2oVertex& v : file.vertices) v.pose = pose_graph.nodes().at(v.id);
    io::WriteG2o(args->out, file);
    std::cout << args->out << ": " << file.vertices.size() << " vertices, " << file.edges.size()
              << " edges; " << summary.BriefReport() << "\n";
  });
}

}  // namespace omnilrf::experiments::cli
