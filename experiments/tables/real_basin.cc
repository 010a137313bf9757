#include "experiments/tables/real_basin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "experiments/figures/plot.h"
#include "experiments/io/carmen_log.h"
#include "experiments/metrics/basin.h"
#include "experiments/tables/real_data.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::tables::real_basin {
namespace {

namespace fs = std::filesystem;

constexpr int kQuickPairs = 20;

// Green (1) to red (0) through yellow, in BGR.
cv::Scalar SuccessColour(double rate) {
  const double s = std::clamp(rate, 0.0, 1.0);
  const double red = s < 0.5 ? 255.0 : 255.0 * (1.0 - s) * 2.0;
  const double green = s < 0.5 ? 255.0 * s * 2.0 : 255.0;
  return {60.0, green * 0.85, red * 0.95};
}

void PutText(cv::Mat& image, const std::string& text, cv::Point at, double scale,
             bool centred = false) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  if (centred) at = {at.x - size.width / 2, at.y + size.height / 2};
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

// One 6×6 panel per solver: rows t (m), columns r (deg), each cell coloured by its success rate
// and labelled with it.
cv::Mat RenderHeatMaps(const std::vector<metrics::BasinSolverResult>& results,
                       const metrics::BasinProtocol& protocol, const std::string& title) {
  const int cell = 58;
  const int rows = static_cast<int>(protocol.translations_meters.size());
  const int cols = static_cast<int>(protocol.rotations_degrees.size());
  const int panel_w = cols * cell + 70, panel_h = rows * cell + 90;
  const int per_row = std::min<int>(static_cast<int>(results.size()), 3);
  const int panel_rows = (static_cast<int>(results.size()) + per_row - 1) / std::max(per_row, 1);
  cv::Mat image(50 + panel_rows * panel_h, 20 + std::max(per_row, 1) * panel_w, CV_8UC3,
                cv::Scalar(255, 255, 255));
  PutText(image, title, {20, 32}, 0.7);
  for (size_t k = 0; k < results.size(); ++k) {
    const metrics::BasinSolverResult& result = results[k];
    const int x0 = 20 + static_cast<int>(k % per_row) * panel_w + 50;
    const int y0 = 50 + static_cast<int>(k / per_row) * panel_h + 40;
    char heading[160];
    std::snprintf(heading, sizeof(heading), "%s (grid %.3f)", result.name.c_str(),
                  result.grid_average);
    PutText(image, heading, {x0, y0 - 22}, 0.5);
    for (int ti = 0; ti < rows; ++ti) {
      char label[16];
      std::snprintf(label, sizeof(label), "%.1f", protocol.translations_meters[ti]);
      PutText(image, label, {x0 - 40, y0 + ti * cell + cell / 2 + 5}, 0.42);
      for (int ri = 0; ri < cols; ++ri) {
        const metrics::BasinCell& c = result.cells[static_cast<size_t>(ti * cols + ri)];
        const cv::Rect box(x0 + ri * cell, y0 + ti * cell, cell, cell);
        cv::rectangle(image, box, SuccessColour(c.success_rate), cv::FILLED);
        cv::rectangle(image, box, cv::Scalar(255, 255, 255), 1);
        std::snprintf(label, sizeof(label), "%.2f", c.success_rate);
        PutText(image, label, {box.x + cell / 2, box.y + cell / 2}, 0.45, true);
      }
    }
    for (int ri = 0; ri < cols; ++ri) {
      PutText(image, std::to_string(static_cast<int>(protocol.rotations_degrees[ri])),
              {x0 + ri * cell + cell / 2, y0 + rows * cell + 14}, 0.42, true);
    }
    PutText(image, "initial rotation error r (deg)", {x0 + 40, y0 + rows * cell + 40}, 0.45);
    PutText(image, "t (m)", {x0 - 45, y0 - 4}, 0.42);
  }
  return image;
}

}  // namespace

const std::vector<SolverSpec>& DefaultSolvers() {
  static const std::vector<SolverSpec> solvers = {
      {"correlative", ""}, {"bnb", ""}, {"pso+field-lm", ""}, {"field-lm", ""}, {"icp-line", ""}};
  return solvers;
}

std::vector<metrics::BasinSolverResult> RunSolvers(const std::vector<SolverSpec>& specs,
                                                   const std::vector<metrics::BasinPair>& pairs,
                                                   const metrics::BasinProtocol& protocol,
                                                   const std::function<void(double)>& progress) {
  std::vector<metrics::BasinSolverResult> results;
  for (size_t k = 0; k < specs.size(); ++k) {
    std::unique_ptr<solvers::ScanMatcher> matcher =
        solvers::CreateScanMatcher(specs[k].name, specs[k].options);
    results.push_back(metrics::RunBasin(*matcher, pairs, protocol, [&](size_t done, size_t total) {
      progress((static_cast<double>(k) + static_cast<double>(done) / static_cast<double>(total)) /
               static_cast<double>(specs.size()));
    }));
    if (!specs[k].options.empty()) {
      results.back().name = specs[k].name + "[" + specs[k].options + "]";
    }
  }
  return results;
}

double RateAt(const metrics::BasinSolverResult& result, double t_m, double r_deg) {
  const metrics::BasinCell* c = result.Cell(t_m, r_deg);
  return c ? c->success_rate : std::nan("");
}

io::ResultTable RunBasinExperiment(const BasinLog& log, const RunContext& context) {
  const fs::path path = fs::path(context.data_dir) / log.file;
  if (!RealDataPresent(context, log.file)) return RealDataNotFound(context, log.file);

  const io::CarmenLog carmen = io::ReadCarmenLog(path.string());
  const std::vector<metrics::PosedScan> scans = metrics::PosedScansOf(carmen);
  metrics::BasinProtocol protocol;
  protocol.stride = log.stride;
  protocol.seed = context.seed;
  protocol.max_pairs = context.quick ? kQuickPairs : 0;
  const std::vector<metrics::BasinPair> pairs = metrics::MakeBasinPairs(scans, protocol);

  std::vector<metrics::BasinSolverResult> results;
  // --full: the field's own matchers too (solvers/peers, with their libraries' defaults, and
  // the two configurations the issues quote measurements of), in the same run, on the same pairs
  // and guesses.
  std::vector<SolverSpec> specs = DefaultSolvers();
  if (context.full) {
    for (const std::string& peer : solvers::PeerSolverNames()) {
      specs.push_back({peer, ""});
      if (peer == "mrpt:icp-classic") {
        specs.push_back({peer, "corresponding_points_decimation=1,max_iterations=100"});
      } else if (peer == "pcl:icp") {
        specs.push_back({peer, "max_correspondence_distance_m=0.5,maximum_iterations=50"});
      }
    }
  }
  results = RunSolvers(specs, pairs, protocol, context.progress);

  io::ResultTable r;
  r.table.columns = {"solver",
                     "grid average (success rate, 36 cells)",
                     "success at (1.0 m, 30 deg)",
                     "success at (0.3 m, 10 deg)",
                     "median time per pair (ms)",
                     "pairs",
                     "matches that threw",
                     "success started at the truth (0 m, 0 deg): the ceiling"};
  r.timing_columns = {"median time per pair (ms)"};
  io::Table trials;
  trials.columns = {"solver",
                    "t (m)",
                    "r (deg)",
                    "trials",
                    "success rate",
                    "mean error of successes (m)",
                    "mean error of successes (deg)"};
  nlohmann::json solver_config = nlohmann::json::array();
  for (size_t k = 0; k < results.size(); ++k) {
    const metrics::BasinSolverResult& s = results[k];
    r.table.AddRow({s.name, s.grid_average, RateAt(s, 1.0, 30.0), RateAt(s, 0.3, 10.0),
                    s.median_ms_per_pair, std::int64_t{s.pairs}, std::int64_t{s.errors},
                    RateAt(s, 0.0, 0.0)});
    for (const metrics::BasinCell& c : s.cells) {
      trials.AddRow({s.name, c.t_m, c.r_deg, std::int64_t{c.trials}, c.success_rate, c.mean_error_m,
                     c.mean_error_deg});
    }
    solver_config.push_back({{"name", specs[k].name}, {"options", specs[k].options}});
  }
  r.trials = std::move(trials);

  const std::string figure = log.id + "-success-grid.png";
  const std::string title = "Convergence basin on " + log.name + ": success rate per cell (" +
                            std::to_string(pairs.size()) + " pairs)";
  figures::WritePng((fs::path(context.out_dir) / figure).string(),
                    RenderHeatMaps(results, protocol, title));
  r.figures = {figure};
  r.figure_captions = {title +
                       "; rows: initial translation error t, columns: initial rotation "
                       "error r; success = within 0.10 m and 2 deg of the truth"};

  r.notes = {
      "Protocol of ../shared/data/README.md (experiments/metrics/basin.h): pairs (i, i+1) for i = "
      "0, " +
          std::to_string(log.stride) + ", " + std::to_string(2 * log.stride) + ", ... of " +
          log.file + " (" + std::to_string(log.full_pairs) +
          " pairs on the whole log), truth = corrected poses T_i^-1 T_{i+1}, initial guesses = "
          "truth + (t cos phi, t sin phi, +-r) for t in {0, 0.1, 0.2, 0.3, 0.5, 1.0} m and r in "
          "{0, 5, 10, 20, 30, 45} deg, the same guesses for every solver; success = translation "
          "error <= 0.10 m and rotation error <= 2 deg.",
      "Time per pair: median wall time of one ScanMatcher::Match on one thread, including the "
      "preparation of the reference (distance field, kd-tree).",
      "Solvers: a short default list to keep `omnilrf reproduce` quick, and with --full the peer "
      "adapters of this build (PCL, MRPT, Open3D with their libraries' defaults; "
      "solvers/peers); `omnilrf match basin --log FILE --stride K` runs every registered solver, "
      "and --solver 'NAME[key=value,...]' any other configuration.",
      "Published reference (measured by others with this protocol on this machine kind, as quoted "
      "in issues 3 and 17 — not measured by omnilrf): CSM PLICP 0.70 and 0.47 at (1.0 m, 30 deg) "
      "at 1.7 ms (0.36 ms from a true start); small_gicp GICP 0.66. MRPT, PCL and Open3D are "
      "measured here by their adapters (--full rows mrpt:*, pcl:*, open3d:*, each library's "
      "defaults; MRPT with corresponding_points_decimation=1,max_iterations=100 is the "
      "configuration issue 3 quoted). Started at the truth not every pair stays within the "
      "success bound (ambiguous pairs, truth good to 1-3 cm): the last column, the ceiling of "
      "every cell."};
  if (context.quick) {
    r.notes.push_back("Quick run: only the first " + std::to_string(kQuickPairs) +
                      " pairs — not the reported figures.");
  }
  r.config = {{"log", log.file},
              {"stride", log.stride},
              {"pairs", pairs.size()},
              {"max_pairs", protocol.max_pairs},
              {"scans", scans.size()},
              {"translations_m", protocol.translations_meters},
              {"rotations_deg", protocol.rotations_degrees},
              {"success_translation_m", protocol.success_translation_meters},
              {"success_rotation_deg", protocol.success_rotation_degrees},
              {"solvers", solver_config}};
  r.seeds = {context.seed};
  return r;
}

}  // namespace omnilrf::experiments::tables::real_basin
