#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <set>

#include "experiments/io/atomic_file.h"
#include "experiments/tables/experiment.h"
#include "models/core/error.h"
#include "models/core/timer.h"
#include "omnilrf/build_info.h"

namespace omnilrf::experiments::tables {

std::vector<const Experiment*> SelectExperiments(const std::string& ids) {
  const auto& registry = Registry();
  std::vector<const Experiment*> selected;
  if (ids.empty()) {
    for (const auto& e : registry) selected.push_back(&e);
    return selected;
  }
  std::set<std::string> seen;
  size_t start = 0;
  while (start <= ids.size()) {
    size_t comma = ids.find(',', start);
    if (comma == std::string::npos) comma = ids.size();
    std::string id = ids.substr(start, comma - start);
    start = comma + 1;
    if (id.empty() || !seen.insert(id).second) continue;
    auto it = std::find_if(registry.begin(), registry.end(),
                           [&](const Experiment& e) { return e.id == id; });
    if (it == registry.end()) {
      std::string known;
      for (const auto& e : registry) known += (known.empty() ? "" : ", ") + e.id;
      throw core::InvalidInput("unknown experiment id '" + id + "'; known: " + known);
    }
    selected.push_back(&*it);
  }
  return selected;
}

std::string RenderReport(const std::vector<io::ResultTable>& results,
                         const ReproduceOptions& options) {
  std::string md = "# omnilrf — reproduced results\n\n";
  md += "Every number in the left-hand columns was computed by this run of omnilrf " +
        std::string(OMNILRF_VERSION) +
        "; columns headed `thesis:` are the values printed in the thesis, typed in and labelled "
        "as the thesis'. Base seed " +
        std::to_string(options.seed) + (options.quick ? ", quick mode (fewer trials)" : "") +
        ".\n\n";
  md += "| id | title | status |\n| --- | --- | --- |\n";
  for (const auto& r : results) {
    md += "| [" + r.id + "](#" + r.id + ") | " + r.title + " | " + r.status + " |\n";
  }
  md += "\n";
  for (const auto& r : results) {
    md += "<a id=\"" + r.id + "\"></a>\n## " + r.id + " — " + r.title + "\n\n";
    if (r.status != "ok") md += "**Status: " + r.status + "**\n\n";
    if (r.thesis) md += "Thesis values from " + r.thesis_source + ".\n\n";
    md += io::SideBySideMarkdown(r) + "\n";
    for (size_t f = 0; f < r.figures.size(); ++f) {
      const std::string caption = f < r.figure_captions.size() ? r.figure_captions[f] : r.figures[f];
      md += "![" + caption + "](" + r.figures[f] + ")\n\n*" + caption + "*\n\n";
    }
    for (const auto& note : r.notes) md += "- " + note + "\n";
    if (!r.notes.empty()) md += "\n";
  }
  return md;
}

namespace {

nlohmann::json Manifest(const std::vector<io::ResultTable>& results,
                        const ReproduceOptions& options) {
  nlohmann::json experiments = nlohmann::json::array();
  for (const auto& r : results) {
    experiments.push_back(
        {{"id", r.id}, {"status", r.status}, {"wall_time_seconds", r.wall_time_seconds}});
  }
  return {
      {"program", "omnilrf"},
      {"version", OMNILRF_VERSION},
      {"compiler", OMNILRF_COMPILER},
      {"build_type", OMNILRF_BUILD_TYPE},
      {"dependencies",
       {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                      "." + std::to_string(EIGEN_MINOR_VERSION)},
        {"opencv", CV_VERSION},
        {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}},
      {"command_line", options.command_line},
      {"quick", options.quick},
      {"seeds", {options.seed}},
      {"data_dir", options.data_dir},
      {"experiments", experiments},
  };
}

}  // namespace

std::vector<io::ResultTable> Reproduce(const std::vector<const Experiment*>& experiments,
                                       const ReproduceOptions& options) {
  std::vector<io::ResultTable> results;
  for (size_t i = 0; i < experiments.size(); ++i) {
    const Experiment& e = *experiments[i];
    options.on_start(i, experiments.size(), e);
    RunContext context{.out_dir = options.out_dir,
                       .data_dir = options.data_dir,
                       .quick = options.quick,
                       .seed = options.seed,
                       .progress = options.on_progress};
    core::Stopwatch watch;
    io::ResultTable result = e.run(context);
    result.id = e.id;
    if (result.title.empty()) result.title = e.title;
    result.wall_time_seconds = watch.ElapsedSeconds();
    io::WriteResultFiles(result, options.out_dir);
    results.push_back(std::move(result));
  }
  const std::filesystem::path dir(options.out_dir);
  io::WriteFileAtomically((dir / "REPORT.md").string(), RenderReport(results, options));
  io::WriteFileAtomically((dir / "manifest.json").string(), Manifest(results, options).dump(2) + "\n");
  return results;
}

}  // namespace omnilrf::experiments::tables
