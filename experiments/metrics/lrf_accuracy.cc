#include "experiments/metrics/lrf_accuracy.h"

#include <cmath>
#include <limits>
#include <string>

#include "models/core/error.h"

namespace omnilrf::experiments::metrics {

double Mean(std::span<const double> samples) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double s : samples) sum += s;
  return sum / static_cast<double>(samples.size());
}

double RelativeErrorPercent(std::span<const double> samples) {
  const double mean = Mean(samples);
  if (!std::isfinite(mean) || mean == 0.0) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double s : samples) sum += std::abs(s - mean);
  return sum / static_cast<double>(samples.size()) * 100.0 / std::abs(mean);
}

std::vector<int> ReturnCountsPerBeam(std::span<const sensors::LaserScan> scans) {
  if (scans.empty()) return {};
  const size_t beams = scans.front().size();
  std::vector<int> counts(beams, 0);
  for (const auto& scan : scans) {
    if (scan.size() != beams) {
      throw core::InvalidInput("scans differ in beam count: " + std::to_string(beams) + " vs " +
                               std::to_string(scan.size()));
    }
    for (size_t i = 0; i < beams; ++i) counts[i] += scan.IsValid(i) ? 1 : 0;
  }
  return counts;
}

AcceptanceSummary SummarizeAcceptance(std::span<const int> counts_per_beam, int scans) {
  AcceptanceSummary summary;
  summary.scans = scans;
  summary.beams = static_cast<int>(counts_per_beam.size());
  for (int c : counts_per_beam) {
    const int row = c <= 0 ? 0 : (c >= scans ? 2 : 1);
    ++summary.beam_counts[static_cast<size_t>(row)];
  }
  return summary;
}

std::vector<double> RelativeErrorPerBeam(std::span<const sensors::LaserScan> scans,
                                         int min_returns) {
  if (scans.empty()) return {};
  const size_t beams = scans.front().size();
  std::vector<double> errors(beams, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> readings;
  for (size_t i = 0; i < beams; ++i) {
    readings.clear();
    for (const auto& scan : scans) {
      if (scan.size() != beams) throw core::InvalidInput("scans differ in beam count");
      if (scan.IsValid(i)) readings.push_back(scan.ranges[i]);
    }
    if (static_cast<int>(readings.size()) >= min_returns)
      errors[i] = RelativeErrorPercent(readings);
  }
  return errors;
}

}  // namespace omnilrf::experiments::metrics
