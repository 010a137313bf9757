// Tables 5.1/5.2 and Figs. 5.4/5.8 (thesis §5.2.1): how many of 100 scans returned each beam of
// a stationary LRF — the LMS-100 in the Ming-Da 2F hall with two glass windows, the URG-04LX in
// the glass-free NCSLab.
#include <cmath>
#include <filesystem>

#include "experiments/io/plot.h"
#include "experiments/tables/lrf_common.h"
#include "experiments/tables/registry_entries.h"
#include "models/core/angles.h"
#include "models/core/rng.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr int kScans = 100;  // the thesis' "100 pieces of data"

struct AcceptanceSetup {
  std::string scene;
  std::string sensor;
};

// A table and its figure measure the very same 100 scans (RunStationary seeds by setup).
StationaryRun Measure(const AcceptanceSetup& setup, const RunContext& context) {
  return RunStationary(setup.scene, setup.sensor, kScans, context.seed);
}

nlohmann::json Config(const StationaryRun& run) {
  return {{"scene", run.scene},
          {"sensor", run.sensor},
          {"sensor_height_meters", run.sensor_height_meters},
          {"scans", kScans},
          {"beams", run.acceptance.beams}};
}

io::Table ThesisAcceptance(const std::string& beams_label, std::array<int, 3> counts,
                           std::array<double, 3> shares) {
  io::Table t;
  t.columns = {"measurement number (of 100 data)", beams_label, "share (%)"};
  const char* labels[3] = {"0", "1-99", "100"};
  for (size_t r = 0; r < 3; ++r)
    t.AddRow({std::string(labels[r]), std::int64_t{counts[r]}, shares[r]});
  return t;
}

io::ResultTable AcceptanceResult(const AcceptanceSetup& setup, const RunContext& context) {
  const StationaryRun run = Measure(setup, context);
  io::ResultTable result;
  result.table = AcceptanceTable(run.acceptance);
  result.config = Config(run);
  result.seeds = {context.seed};
  return result;
}

io::ResultTable AcceptancePerAngle(const std::string& id, const AcceptanceSetup& setup,
                                   const RunContext& context, const std::string& title) {
  const StationaryRun run = Measure(setup, context);
  io::ResultTable result;
  result.table.columns = {"beam", "angle (deg)", "returns (of 100 scans)", "share (%)"};
  io::PlotSeries bars{.label = "returns per angle", .style = io::PlotSeries::Style::kBars};
  const auto& scan = run.scans.front();
  for (size_t i = 0; i < run.returns_per_beam.size(); ++i) {
    const double angle = core::RadiansToDegrees(scan.BeamAngle(i));
    const int returns = run.returns_per_beam[i];
    result.table.AddRow({std::int64_t(i), angle, std::int64_t{returns}, 100.0 * returns / kScans});
    bars.x.push_back(angle);
    bars.y.push_back(100.0 * returns / kScans);
  }
  const std::string figure = id + "-acceptance.png";
  io::WritePlotPng((std::filesystem::path(context.out_dir) / figure).string(),
                   io::PlotSpec{.title = title,
                                .x_label = "beam angle (deg, 0 = ahead, counter-clockwise)",
                                .y_label = "acceptance (% of 100 scans)",
                                .series = {bars},
                                .y_min = 0.0,
                                .y_max = 105.0});
  result.figures = {figure};
  result.figure_captions = {title + " — " + run.sensor + " in " + run.scene + ", " +
                            std::to_string(run.acceptance.beams) + " beams, 100 scans"};
  result.config = Config(run);
  result.seeds = {context.seed};
  return result;
}

const AcceptanceSetup kGlassHall{"ming-da-2f", "lms100"};
const AcceptanceSetup kLab{"ncslab", "urg04lx"};

}  // namespace

Experiment Table51() {
  return {"table-5.1", "Acceptance rate of the LMS-100 in the Ming-Da 2F glass hall",
          [](const RunContext& context) {
            io::ResultTable r = AcceptanceResult(kGlassHall, context);
            r.thesis = ThesisAcceptance("angles (of 361)", {12, 4, 345}, {3.3, 1.1, 95.6});
            r.thesis_source = "thesis Table 5.1";
            r.notes = {
                "Simulated: 100 scans of the LMS-100 (361 beams, 180° at 0.5°) at 0.60 m in the "
                "ming-da-2f scene; a beam counts as returned when its range is finite and within "
                "[range_min, range_max].",
                "Lost beams come from the physics of the model, not from a target: glass returns "
                "only near normal incidence or at short range (low diffuse reflectance, a narrow "
                "specular lobe), otherwise the beam passes to whatever lies behind, which is often "
                "beyond the 20 m range; beams near the detection threshold return intermittently "
                "through per-shot signal fluctuation."};
            return r;
          }};
}

Experiment Table52() {
  return {"table-5.2", "Acceptance rate of the URG-04LX in the NCSLab",
          [](const RunContext& context) {
            io::ResultTable r = AcceptanceResult(kLab, context);
            r.thesis = ThesisAcceptance("angles (of 682)", {253, 55, 374}, {37.1, 8.1, 54.8});
            r.thesis_source = "thesis Table 5.2";
            r.notes = {
                "Simulated: 100 scans of the URG-04LX (682 beams at 360°/1024 ≈ 0.352°, 240°) at "
                "0.60 m in the ncslab scene.",
                "Thesis discrepancy: the header of Table 5.2 says \"361 angle\", but its counts "
                "253 + 55 + 374 = 682 are the URG-04LX's real beam count over 240°, and its shares "
                "are fractions of 682; the thesis' resolution 0.36° is the rounded 0.352°.",
                "Never-returned beams point at walls beyond the URG's 4 m range; intermittent ones "
                "are mixed pixels at corners and edges (the URG's unstable readings, thesis Fig. "
                "5.7 c/d) and surfaces close to the range limit."};
            return r;
          }};
}

Experiment Fig54() {
  return {
      "fig-5.4", "Acceptance per beam angle, LMS-100 in the glass hall (Table 5.1)",
      [](const RunContext& context) {
        io::ResultTable r = AcceptancePerAngle(
            "fig-5.4", kGlassHall, context, "Fig. 5.4: LMS-100 acceptance per angle, glass hall");
        r.notes = {"The thesis shows this only as a plot (Fig. 5.4); its summary is Table 5.1."};
        return r;
      }};
}

Experiment Fig58() {
  return {"fig-5.8", "Acceptance per beam angle, URG-04LX in the NCSLab (Table 5.2)",
          [](const RunContext& context) {
            io::ResultTable r = AcceptancePerAngle(
                "fig-5.8", kLab, context, "Fig. 5.8: URG-04LX acceptance per angle, NCSLab");
            r.notes = {
                "The thesis shows this only as a plot (Fig. 5.8, \"the acceptance is about "
                "50 %\"); its summary is Table 5.2."};
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
