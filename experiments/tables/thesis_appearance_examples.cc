// fig-4.30-4.31: the appearance features of the target tracker (LBP code, Bhattacharyya
// coefficient) recomputed on the thesis' own worked examples.
#include <array>
#include <cstdint>

#include "experiments/tables/registry_entries.h"
#include "models/people/appearance.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunThesisAppearanceExamples(const RunContext&) {
  io::ResultTable r;
  r.table.columns = {"example", "omnilrf (unitless)", "thesis printed (unitless)",
                     "omnilrf - thesis (unitless)"};
  // Fig. 4.30(a), row-major: I1 I2 I3 / I8 I0 I4 / I7 I6 I5.
  const std::array<std::uint8_t, 9> patch = {65, 71, 155, 127, 93, 51, 19, 162, 63};
  const double code = people::LbpCode(patch);
  r.table.AddRow({std::string("Fig. 4.30 LBP code of I0 = 93"), code, 164.0, code - 164.0});
  // Fig. 4.31: probability p/256 on intensities 0-127 and q/256 on 128-255.
  const auto two_level = [](double p, double q) {
    people::Histogram h{};
    for (size_t i = 0; i < h.size(); ++i) h[i] = (i < 128 ? p : q) / 256.0;
    return h;
  };
  struct Example {
    const char* name;
    double a_low, a_high, b_low, b_high, printed;
  };
  for (const Example& e :
       {Example{"Fig. 4.31(a)-(c) BC, same histograms", 0.8, 1.2, 0.8, 1.2, 1.000},
        Example{"Fig. 4.31(d)-(f) BC", 0.8, 1.2, 1.2, 0.8, 0.9798},
        Example{"Fig. 4.31(g)-(i) BC", 0.2, 1.8, 1.8, 0.2, 0.600}}) {
    const double bc = people::BhattacharyyaCoefficient(two_level(e.a_low, e.a_high),
                                                       two_level(e.b_low, e.b_high));
    r.table.AddRow({std::string(e.name), bc, e.printed, bc - e.printed});
  }
  const people::YCbCr white = people::ToYCbCr(255, 255, 255);
  r.table.AddRow({std::string("Eq. 4.16 Y of white (BT.601: 235)"), white.y,
                  16.0 + 65.481 + 128.533 + 24.966, white.y - (16.0 + 65.481 + 128.533 + 24.966)});
  r.thesis_source = "thesis Fig. 4.30, Fig. 4.31, Eq. 4.16 (the 'thesis printed' column)";
  r.notes = {
      "LBP bits: I1..I8 clockwise from the top left give bits 0..7, set when the neighbour is "
      "brighter than I0 (ties also set the bit; the thesis leaves them open).",
      "Eq. 4.20 divides by one pixel count N_total for both histograms; omnilrf normalises each "
      "histogram by its own total, which is the same when the two regions have equal size and "
      "keeps BC in [0, 1] when they do not.",
      "Thesis discrepancy: Eq. 4.16 prints the green weight of Y as 128.533; ITU-R BT.601 has "
      "128.553, with which white maps to Y = 235 (the printed value gives 234.98). omnilrf uses "
      "128.553."};
  return r;
}

}  // namespace

Experiment ThesisAppearanceExamples() {
  return {"fig-4.30-4.31",
          "Target-tracking features on the thesis' worked examples: LBP code, Bhattacharyya "
          "coefficient, YCbCr",
          RunThesisAppearanceExamples};
}

}  // namespace omnilrf::experiments::tables
