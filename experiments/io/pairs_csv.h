// Two-column numeric tables (CSV, semicolon-, tab- or blank-separated): the distance/pixel pairs
// of `calibrate distance-pixel` and the angle pairs of `calibrate rotation`.
// '#' comments and blank lines are skipped; the first other line is a header when none of its
// fields is a number ("nan" counts as a number, so a first row "1.0,nan" is an error, not a
// header). Every other line must hold exactly two finite numbers.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace omnilrf::experiments::io {

class LineReader;

// Throws core::DataError(path, line, problem); "no data rows" when nothing but a header is there.
std::vector<std::pair<double, double>> ReadPairsCsv(const std::string& path);
std::vector<std::pair<double, double>> ReadPairsCsv(LineReader& reader);

}  // namespace omnilrf::experiments::io
