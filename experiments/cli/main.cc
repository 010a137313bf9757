// omnilrf: the one command-line program. Each subcommand lives in its own *_command.cc.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "experiments/cli/command.h"
#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "omnilrf/build_info.h"
#include "solvers/objective.h"

namespace {

int PrintError(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::fprintf(stderr, "omnilrf: error: %s\n", line.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = omnilrf::experiments::cli;
  CLI::App app{
      "omnilrf — scan matching, mapping, omnidirectional-camera calibration and pedestrian "
      "tracking for indoor robots with a 2D laser range finder.\nRun `omnilrf <command> --help` "
      "for a command's options.",
      "omnilrf"};
  app.set_version_flag("--version", std::string("omnilrf ") + OMNILRF_VERSION + " (" +
                                        OMNILRF_BUILD_TYPE + ", " + OMNILRF_COMPILER + ")");
  for (int i = 0; i < argc; ++i) {
    cli::CommandLine() += (i ? " " : "") + std::string(i ? argv[i] : "omnilrf");
  }
  // A former option name still works; say once what it is called now.
  omnilrf::core::SetOptionNoticeHandler([](const std::string& notice) {
    std::fprintf(stderr, "omnilrf: note: %s\n", notice.c_str());
  });
  app.require_subcommand(1);
  app.fallthrough(false);
  cli::AddReproduceCommand(app);
  cli::AddSimulateCommand(app);
  cli::AddInspectCommand(app);
  cli::AddSolversCommand(app);
  cli::AddMatchCommand(app);
  cli::AddLocalizeCommand(app);
  cli::AddEvaluateCommand(app);
  cli::AddMapCommand(app);
  cli::AddCalibrateCommand(app);
  cli::AddSweepCommand(app);
  cli::AddMergeCommand(app);
  cli::AddTrackCommand(app);
  cli::AddRenderCommand(app);
  cli::AddRunCommand(app);
  cli::AddGraphCommand(app);

  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found |= sub->check_name(argv[1]);
    }
    if (!found)
      return PrintError("unknown command '" + std::string(argv[1]) + "'; known: " + known);
  }
  // A bad OMNILRF_KERNEL spoils the whole run (and a basin would count it as failed matches):
  // say so once, before any work.
  try {
    omnilrf::solvers::ActiveBatchKernel();
  } catch (const std::exception& e) {
    return PrintError(e.what());
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return PrintError(e.what() + std::string(" (see omnilrf --help)"));
  } catch (const std::exception& e) {
    return PrintError(e.what());
  }
  return 0;
}
