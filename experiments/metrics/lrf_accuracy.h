// Laser accuracy metrics of thesis §5.2.1: acceptance (how many of N scans returned each beam,
// Tables 5.1/5.2, Figs. 5.4/5.8) and the relative error of repeated readings (Eq. 5.1–5.2,
// Figs. 5.6/5.9, Table 5.3).
//
// Discrepancy: Eq. 5.2 as printed, Σ(data − mean)/n · 100 %/mean, is identically zero (the
// deviations from the mean sum to zero). We read it as the mean ABSOLUTE deviation relative to
// the mean, Σ|data − mean|/n · 100 %/mean, which is what the thesis' non-zero figures require.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "models/sensors/laser_scan.h"

namespace omnilrf::experiments::metrics {

// Eq. 5.1: the arithmetic mean. NaN for no samples.
double Mean(std::span<const double> samples);
// Eq. 5.2 (with the absolute value, see above), in percent. NaN for no samples or a zero mean.
double RelativeErrorPercent(std::span<const double> samples);

// For scans of identical geometry: per beam, how many scans returned it (a valid range).
// Throws core::InvalidInput when the scans differ in beam count.
std::vector<int> ReturnCountsPerBeam(std::span<const sensors::LaserScan> scans);

// The rows of Tables 5.1/5.2: beams returned by none, by some (1 … N−1), and by all N scans.
struct AcceptanceSummary {
  int scans = 0;
  int beams = 0;
  std::array<int, 3> beam_counts{};  // never, sometimes, always
  double SharePercent(int row) const {
    return beams ? 100.0 * beam_counts[static_cast<size_t>(row)] / beams : 0.0;
  }
};
AcceptanceSummary SummarizeAcceptance(std::span<const int> counts_per_beam, int scans);

// Per beam, the Eq. 5.2 error of its valid readings over the scans (NaN where a beam returned
// fewer than `min_returns` times).
std::vector<double> RelativeErrorPerBeam(std::span<const sensors::LaserScan> scans,
                                         int min_returns = 2);

}  // namespace omnilrf::experiments::metrics
