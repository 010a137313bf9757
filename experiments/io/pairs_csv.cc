#include "experiments/io/pairs_csv.h"

#include <cmath>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

// Splits at commas, semicolons, tabs and blanks (runs count as one separator).
void SplitCells(std::string_view line, std::vector<std::string_view>* cells) {
  cells->clear();
  size_t start = std::string_view::npos;
  for (size_t i = 0; i <= line.size(); ++i) {
    const bool separator =
        i == line.size() || line[i] == ',' || line[i] == ';' || line[i] == '\t' || line[i] == ' ';
    if (!separator && start == std::string_view::npos) start = i;
    if (separator && start != std::string_view::npos) {
      cells->push_back(line.substr(start, i - start));
      start = std::string_view::npos;
    }
  }
}

std::string Quoted(std::string_view line) {
  return "\"" + std::string(line.substr(0, 60)) + (line.size() > 60 ? "...\"" : "\"");
}

}  // namespace

std::vector<std::pair<double, double>> ReadPairsCsv(const std::string& path) {
  LineReader reader(path);
  return ReadPairsCsv(reader);
}

std::vector<std::pair<double, double>> ReadPairsCsv(LineReader& reader) {
  std::vector<std::pair<double, double>> pairs;
  std::vector<std::string_view> cells;
  std::string_view line;
  bool first = true;
  while (reader.Next(&line)) {
    SplitCells(line, &cells);
    if (cells.empty() || cells[0].front() == '#') continue;
    double values[2] = {0.0, 0.0};
    int numbers = 0;
    for (size_t i = 0; i < cells.size() && i < 2; ++i) numbers += ParseDouble(cells[i], &values[i]);
    if (first && numbers == 0) {
      first = false;  // the header
      continue;
    }
    first = false;
    if (cells.size() != 2) {
      reader.Fail("expected two columns, found " + std::to_string(cells.size()) + ": " +
                  Quoted(line));
    }
    if (numbers != 2) reader.Fail("expected two numbers, got " + Quoted(line));
    if (!std::isfinite(values[0]) || !std::isfinite(values[1])) {
      reader.Fail("values must be finite, got " + Quoted(line));
    }
    pairs.emplace_back(values[0], values[1]);
  }
  if (pairs.empty()) throw core::DataError(reader.path(), 0, "no data rows");
  return pairs;
}

}  // namespace omnilrf::experiments::io
