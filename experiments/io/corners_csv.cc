#include "experiments/io/corners_csv.h"

#include <cmath>
#include <map>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string_view f =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
    out.push_back(f);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

std::vector<CornerView> ReadCornersCsv(const std::string& path) {
  LineReader reader(path);
  return ReadCornersCsv(reader);
}

std::vector<CornerView> ReadCornersCsv(LineReader& reader) {
  std::string_view line;
  std::vector<std::string_view> header;
  while (reader.Next(&line)) {
    if (line.empty() || line.front() == '#') continue;
    header = SplitCommas(line);
    break;
  }
  if (header.empty()) reader.Fail("no header line");
  const auto column = [&](auto&& matches, const char* what) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (matches(header[i])) return i;
    }
    reader.Fail(std::string("header has no ") + what + " column");
  };
  const size_t image = column([](std::string_view h) { return h == "image"; }, "'image'");
  const size_t u = column([](std::string_view h) { return h == "u0_opencv"; }, "'u0_opencv'");
  const size_t v = column([](std::string_view h) { return h == "v0_opencv"; }, "'v0_opencv'");
  const size_t bx = column([](std::string_view h) { return h.starts_with("X_"); }, "'X_*'");
  const size_t by = column([](std::string_view h) { return h.starts_with("Y_"); }, "'Y_*'");
  const size_t bz = column([](std::string_view h) { return h.starts_with("Z"); }, "'Z*'");
  std::vector<CornerView> views;
  std::map<std::string, size_t, std::less<>> index;
  std::string number;
  while (reader.Next(&line)) {
    if (line.empty() || line.front() == '#') continue;
    const auto fields = SplitCommas(line);
    if (fields.size() != header.size()) {
      reader.Fail(std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(header.size()));
    }
    const auto value = [&](size_t i) {
      number.assign(fields[i]);
      char* end = nullptr;
      const double d = std::strtod(number.c_str(), &end);
      if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(d)) {
        reader.Fail(std::string(header[i]) + " = '" + number + "' is not a finite number");
      }
      return d;
    };
    auto it = index.find(fields[image]);
    if (it == index.end()) {
      it = index.emplace(std::string(fields[image]), views.size()).first;
      views.push_back({.image = std::string(fields[image])});
    }
    CornerView& view = views[it->second];
    view.u_px.push_back(value(u));
    view.v_px.push_back(value(v));
    view.board_x.push_back(value(bx));
    view.board_y.push_back(value(by));
    view.board_z.push_back(value(bz));
  }
  if (views.empty()) reader.Fail("no corner rows");
  return views;
}

}  // namespace omnilrf::experiments::io
