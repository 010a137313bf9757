// table-5.6: the LRF ↔ camera rotation offset recomputed from the thesis' four angle pairs
// (§5.2.2 III, Table 5.6) as a circular mean.
#include <string>
#include <vector>

#include "calibration/rotation_offset.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

using io::FormatFixed;

// Thesis Table 5.6: feature azimuths and the printed differences (mean printed as 4.75°).
constexpr double kTable56Lrf[4] = {158.0, 117.5, 25.5, 14.5};
constexpr double kTable56Camera[4] = {156.5, 113.0, 19.0, 9.0};
constexpr double kTable56PrintedDifference[4] = {2.5, 4.5, 6.5, 5.5};
constexpr double kTable56PrintedMean = 4.75;

io::ResultTable RunTable56(const RunContext&) {
  std::vector<calibration::AnglePair> pairs;
  for (int i = 0; i < 4; ++i) pairs.push_back({kTable56Lrf[i], kTable56Camera[i]});
  const calibration::RotationOffset offset = calibration::FitRotationOffset(pairs);
  io::ResultTable r;
  r.table.columns = {"feature",
                     "LRF angle (deg)",
                     "camera angle (deg)",
                     "difference from the pair (deg)",
                     "thesis printed difference (deg)",
                     "printed - computed (deg)"};
  for (int i = 0; i < 4; ++i) {
    r.table.AddRow({std::string("feature ") + std::to_string(i + 1), kTable56Lrf[i],
                    kTable56Camera[i], offset.differences_degrees[i], kTable56PrintedDifference[i],
                    kTable56PrintedDifference[i] - offset.differences_degrees[i]});
  }
  double printed_mean = 0.0;
  for (double d : kTable56PrintedDifference) printed_mean += d / 4.0;
  r.table.AddRow({std::string("mean (arithmetic)"), io::Cell{}, io::Cell{},
                  offset.arithmetic_mean_degrees, kTable56PrintedMean,
                  kTable56PrintedMean - offset.arithmetic_mean_degrees});
  r.table.AddRow({std::string("offset (circular mean)"), io::Cell{}, io::Cell{},
                  offset.offset_degrees, kTable56PrintedMean,
                  kTable56PrintedMean - offset.offset_degrees});
  r.table.AddRow({std::string("standard error of the offset"), io::Cell{}, io::Cell{},
                  offset.standard_error_degrees, io::Cell{}, io::Cell{}});
  r.thesis = io::Table{};
  r.thesis->columns = {"item", "angle 1 (deg)", "angle 2 (deg)", "angle 3 (deg)", "angle 4 (deg)"};
  r.thesis->AddRow({std::string("LRF"), 158.0, 117.5, 25.5, 14.5});
  r.thesis->AddRow({std::string("omnidirectional camera"), 156.5, 113.0, 19.0, 9.0});
  r.thesis->AddRow({std::string("difference (printed mean 4.75)"), 2.5, 4.5, 6.5, 5.5});
  r.thesis_source = "thesis Table 5.6";
  r.notes = {
      "The offset is computed from the thesis' angle pairs (LRF minus camera), not copied from its "
      "difference column: differences 1.5, 4.5, 6.5, 5.5 deg, arithmetic mean 4.5 deg, circular "
      "mean " +
          FormatFixed(offset.offset_degrees, 4) + " deg ± " +
          FormatFixed(offset.standard_error_degrees, 2) + " deg (standard error, circular std " +
          FormatFixed(offset.stddev_degrees, 2) + " deg, n = 4).",
      "Thesis discrepancy: the first printed difference is 2.5 deg, but its pair gives "
      "158.0 - 156.5 = 1.5 deg. The printed mean 4.75 deg is exactly the mean of the printed "
      "column (2.5 + 4.5 + 6.5 + 5.5) / 4 = " +
          FormatFixed(printed_mean, 2) +
          " deg; from the pairs the mean is 4.5 deg. Either the difference or one angle of the "
          "first pair is mistyped; the 0.25 deg gap is a quarter of the standard error, so the "
          "offset is 4.5 ± 0.9 deg either way.",
      "The simulated rig keeps the thesis' 4.75 deg as its true offset (DESIGN.md); this table "
      "only concerns the thesis' own numbers."};
  r.config = {{"pairs", 4}, {"difference", "LRF - camera"}};
  return r;
}

}  // namespace

Experiment Table56() {
  return {"table-5.6", "LRF to camera rotation offset from the thesis' four angle pairs",
          RunTable56};
}

}  // namespace omnilrf::experiments::tables
