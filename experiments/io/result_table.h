// The results format of DESIGN.md: one table per experiment, written as DIR/<id>.json,
// DIR/<id>.csv (plus DIR/<id>-trials.csv for the trials behind it, in long form) and rendered
// into REPORT.md beside the thesis' published values.
// Numbers stay numbers (JSON numbers, unquoted CSV); units live in column names.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace omnilrf::experiments::io {

// One table cell: empty, an integer, a real number or text.
using Cell = std::variant<std::monostate, std::int64_t, double, std::string>;

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;

  // Appends a row; throws core::InvalidInput if its width differs from columns.size().
  void AddRow(std::vector<Cell> row);
};

struct ResultTable {
  std::string id;     // e.g. "table-5.1"
  std::string title;  // one line
  Table table;        // our numbers
  // The thesis' published values (typed in from the thesis and labelled as such); nullopt when
  // the thesis has no table for this experiment.
  std::optional<Table> thesis;
  std::string thesis_source;       // e.g. "thesis Table 5.1 (p. 84)"
  std::vector<std::string> notes;  // method, discrepancies, caveats; one paragraph each
  nlohmann::json config = nlohmann::json::object();  // every parameter that shaped the numbers
  std::vector<std::uint64_t> seeds;
  std::optional<Table> trials;       // per-trial values behind the table, long form
  std::vector<std::string> figures;  // file names (relative to the output directory)
  std::vector<std::string> figure_captions;
  std::string status = "ok";  // "ok", or e.g. "data not found"
  // Columns of `table` that hold wall-clock timings: the only cells (with wall_time_seconds)
  // allowed to differ between two runs with the same seed (the determinism test drops them).
  std::vector<std::string> timing_columns;
  double wall_time_seconds = 0.0;
};

nlohmann::json CellToJson(const Cell& cell);
nlohmann::json TableToJson(const Table& table);
nlohmann::json ResultToJson(const ResultTable& result);
// The inverse of ResultToJson (trials are not stored in the JSON and stay empty). Throws
// core::DataError(source, 0, ...) when `json` lacks a field or has the wrong type.
ResultTable ResultFromJson(const nlohmann::json& json, const std::string& source);

// RFC 4180 CSV: header line, then one line per row; text quoted only where needed.
std::string TableToCsv(const Table& table);
// A GitHub-flavoured Markdown table.
std::string TableToMarkdown(const Table& table);
// Our table and the thesis' in one Markdown table, side by side (thesis columns prefixed
// "thesis: "), rows paired by position; just ours when there is no thesis table.
std::string SideBySideMarkdown(const ResultTable& result);

// Human formatting of a cell (as in Markdown): integers plainly, reals with 4 significant digits.
std::string FormatCell(const Cell& cell);
// `value` with `digits` decimals (printf %.*f), for numbers quoted in notes.
std::string FormatFixed(double value, int digits);

// Writes DIR/<id>.json, DIR/<id>.csv and, if present, DIR/<id>-trials.csv, each atomically.
void WriteResultFiles(const ResultTable& result, const std::string& out_dir);

}  // namespace omnilrf::experiments::io
