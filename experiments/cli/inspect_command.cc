#include <iostream>
#include <memory>

#include "experiments/cli/command.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/relations.h"
#include "experiments/io/ros_bag.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {

void AddInspectCommand(CLI::App& app) {
  struct Args {
    std::string log;
    std::string scan_topic;
    std::string relations;
    double max_range_meters = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "inspect",
      "Read a CARMEN log or ROS1 bag and/or a relations file and print what omnilrf sees in it "
      "(counts, beam geometry, the no-return code; a bag's topics, types, message counts and "
      "the topics omnilrf uses); an error names file and line");
  command->add_option("--log", args->log, "CARMEN log (.log or .log.gz) or ROS1 .bag");
  AddScanTopicOption(command, &args->scan_topic);
  command->add_option("--relations", args->relations, "Kümmerle et al. relations file");
  command
      ->add_option("--max-range", args->max_range_meters,
                   "treat readings at or above this (m) as no return (default: detect the code)")
      ->check(Positive());
  command->callback([args] {
    if (args->log.empty() && args->relations.empty()) {
      throw core::InvalidInput("inspect: give --log and/or --relations");
    }
    if (!args->log.empty() && io::IsRosBagPath(args->log)) {
      std::cout << io::ReadRosBag(args->log, {.scan_topic = args->scan_topic}).Summary() << "\n";
    } else if (!args->log.empty()) {
      io::CarmenReadOptions options;
      if (args->max_range_meters > 0) options.max_range_meters = args->max_range_meters;
      const io::CarmenLog log = io::ReadCarmenLog(args->log, options);
      std::cout << log.Summary() << "\n";
      for (const auto& w : log.warnings) std::cout << "warning: " << w << "\n";
    }
    if (!args->relations.empty()) {
      const auto relations = io::ReadRelations(args->relations);
      std::cout << args->relations << ": " << relations.size() << " relations";
      if (!relations.empty()) {
        std::cout << ", t1 from " << std::fixed << relations.front().t1_seconds << " s to "
                  << relations.back().t1_seconds << " s";
      }
      std::cout << "\n";
    }
  });
}

}  // namespace omnilrf::experiments::cli
