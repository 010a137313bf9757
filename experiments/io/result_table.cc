#include "experiments/io/result_table.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "experiments/io/atomic_file.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvCell(const Cell& cell) {
  if (std::holds_alternative<std::monostate>(cell)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&cell)) {
    if (!std::isfinite(*d)) return std::isnan(*d) ? "nan" : (*d > 0 ? "inf" : "-inf");
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.10g", *d);
    return buffer;
  }
  return CsvField(std::get<std::string>(cell));
}

std::string MarkdownEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

}  // namespace

void Table::AddRow(std::vector<Cell> row) {
  if (row.size() != columns.size()) {
    throw core::InvalidInput("table row has " + std::to_string(row.size()) + " cells but " +
                             std::to_string(columns.size()) + " columns");
  }
  rows.push_back(std::move(row));
}

nlohmann::json CellToJson(const Cell& cell) {
  if (std::holds_alternative<std::monostate>(cell)) return nullptr;
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return *i;
  if (const auto* d = std::get_if<double>(&cell)) {
    if (!std::isfinite(*d)) return nullptr;  // JSON has no NaN/inf
    return *d;
  }
  return std::get<std::string>(cell);
}

nlohmann::json TableToJson(const Table& table) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : table.rows) {
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& cell : row) cells.push_back(CellToJson(cell));
    rows.push_back(std::move(cells));
  }
  return {{"columns", table.columns}, {"rows", std::move(rows)}};
}

nlohmann::json ResultToJson(const ResultTable& result) {
  nlohmann::json out;
  out["id"] = result.id;
  out["title"] = result.title;
  const nlohmann::json ours = TableToJson(result.table);
  out["columns"] = ours["columns"];
  out["rows"] = ours["rows"];
  if (result.thesis) {
    out["thesis"] = TableToJson(*result.thesis);
    out["thesis"]["source"] = result.thesis_source;
  } else {
    out["thesis"] = nullptr;
  }
  out["notes"] = result.notes;
  out["config"] = result.config;
  out["seeds"] = result.seeds;
  out["figures"] = result.figures;
  out["figure_captions"] = result.figure_captions;
  out["status"] = result.status;
  out["timing_columns"] = result.timing_columns;
  out["wall_time_seconds"] = result.wall_time_seconds;
  return out;
}

namespace {

Cell CellFromJson(const nlohmann::json& j) {
  if (j.is_null()) return Cell{};
  if (j.is_number_integer()) return Cell{j.get<std::int64_t>()};
  if (j.is_number()) return Cell{j.get<double>()};
  if (j.is_string()) return Cell{j.get<std::string>()};
  throw std::invalid_argument("a cell is neither null, a number nor a string");
}

Table TableFromJson(const nlohmann::json& j) {
  Table table;
  table.columns = j.at("columns").get<std::vector<std::string>>();
  for (const auto& row : j.at("rows")) {
    std::vector<Cell> cells;
    for (const auto& cell : row) cells.push_back(CellFromJson(cell));
    table.AddRow(std::move(cells));
  }
  return table;
}

}  // namespace

ResultTable ResultFromJson(const nlohmann::json& json, const std::string& source) {
  try {
    ResultTable r;
    r.id = json.at("id").get<std::string>();
    r.title = json.at("title").get<std::string>();
    r.table = TableFromJson(json);
    if (json.contains("thesis") && !json["thesis"].is_null()) {
      r.thesis = TableFromJson(json["thesis"]);
      r.thesis_source = json["thesis"].value("source", "");
    }
    r.notes = json.value("notes", std::vector<std::string>{});
    r.config = json.value("config", nlohmann::json::object());
    r.seeds = json.value("seeds", std::vector<std::uint64_t>{});
    r.figures = json.value("figures", std::vector<std::string>{});
    r.figure_captions = json.value("figure_captions", std::vector<std::string>{});
    r.status = json.value("status", "ok");
    r.timing_columns = json.value("timing_columns", std::vector<std::string>{});
    r.wall_time_seconds = json.value("wall_time_seconds", 0.0);
    return r;
  } catch (const core::Error& e) {
    throw core::DataError(source, 0, std::string("not a result table: ") + e.what());
  } catch (const std::exception& e) {
    throw core::DataError(source, 0, std::string("not a result table: ") + e.what());
  }
}

std::string TableToCsv(const Table& table) {
  std::string out;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    out += (c ? "," : "") + CsvField(table.columns[c]);
  }
  out += '\n';
  for (const auto& row : table.rows) {
    for (size_t c = 0; c < row.size(); ++c) out += (c ? "," : "") + CsvCell(row[c]);
    out += '\n';
  }
  return out;
}

std::string FormatFixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string FormatCell(const Cell& cell) {
  if (std::holds_alternative<std::monostate>(cell)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&cell)) {
    if (!std::isfinite(*d)) return std::isnan(*d) ? "—" : (*d > 0 ? "∞" : "−∞");
    char buffer[32];
    if (std::abs(*d) >= 1e4) {
      std::snprintf(buffer, sizeof(buffer), "%.0f", *d);
    } else {
      std::snprintf(buffer, sizeof(buffer), "%.4g", *d);
    }
    return buffer;
  }
  return std::get<std::string>(cell);
}

std::string TableToMarkdown(const Table& table) {
  std::string out = "|";
  for (const auto& column : table.columns) out += " " + MarkdownEscape(column) + " |";
  out += "\n|";
  for (size_t c = 0; c < table.columns.size(); ++c) out += " ---: |";
  out += '\n';
  for (const auto& row : table.rows) {
    out += "|";
    for (const auto& cell : row) out += " " + MarkdownEscape(FormatCell(cell)) + " |";
    out += '\n';
  }
  return out;
}

std::string SideBySideMarkdown(const ResultTable& result) {
  if (!result.thesis) return TableToMarkdown(result.table);
  Table merged;
  merged.columns = result.table.columns;
  merged.columns.push_back("│");
  for (const auto& column : result.thesis->columns) merged.columns.push_back("thesis: " + column);
  const size_t rows = std::max(result.table.rows.size(), result.thesis->rows.size());
  for (size_t r = 0; r < rows; ++r) {
    std::vector<Cell> row;
    for (size_t c = 0; c < result.table.columns.size(); ++c) {
      row.push_back(r < result.table.rows.size() ? result.table.rows[r][c] : Cell{});
    }
    row.emplace_back(std::string("│"));
    for (size_t c = 0; c < result.thesis->columns.size(); ++c) {
      row.push_back(r < result.thesis->rows.size() ? result.thesis->rows[r][c] : Cell{});
    }
    merged.rows.push_back(std::move(row));
  }
  return TableToMarkdown(merged);
}

void WriteResultFiles(const ResultTable& result, const std::string& out_dir) {
  const std::filesystem::path dir(out_dir);
  WriteFileAtomically((dir / (result.id + ".json")).string(), ResultToJson(result).dump(2) + "\n");
  WriteFileAtomically((dir / (result.id + ".csv")).string(), TableToCsv(result.table));
  if (result.trials) {
    WriteFileAtomically((dir / (result.id + "-trials.csv")).string(), TableToCsv(*result.trials));
  }
}

}  // namespace omnilrf::experiments::io
