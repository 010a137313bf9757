#include "models/core/option_map.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "models/core/error.h"

namespace omnilrf::core {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

template <typename Int>
bool ParseInteger(const std::string& text, Int* out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, *out);
  return ec == std::errc() && ptr == end && !text.empty();
}

}  // namespace

OptionMap OptionMap::Parse(std::string_view text, std::string context) {
  OptionMap map(std::move(context));
  text = Trim(text);
  if (text.empty()) return map;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    std::string_view item = Trim(text.substr(start, comma - start));
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw InvalidOptions(map.context_ + ": '" + std::string(item) +
                           "' is not of the form key=value");
    }
    std::string key(Trim(item.substr(0, eq)));
    std::string value(Trim(item.substr(eq + 1)));
    if (key.empty())
      throw InvalidOptions(map.context_ + ": empty key in '" + std::string(item) + "'");
    if (map.values_.count(key)) {
      throw InvalidOptions(map.context_ + ": option '" + key + "' given twice");
    }
    map.values_.emplace(std::move(key), std::move(value));
    start = comma + 1;
  }
  return map;
}

void OptionMap::Set(const std::string& key, const std::string& value) { values_[key] = value; }

bool OptionMap::Has(std::string_view key) const { return values_.find(key) != values_.end(); }

std::vector<std::string> OptionMap::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, value] : values_) keys.push_back(key);
  return keys;
}

const std::string* OptionMap::Find(std::string_view key) {
  known_.emplace(key);
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

void OptionMap::Fail(std::string_view key, const std::string& value, const char* expected) const {
  throw InvalidOptions(context_ + ": option " + std::string(key) + "=" + value + " is not " +
                       expected);
}

void OptionMap::Read(std::string_view key, double* value) {
  const std::string* text = Find(key);
  if (!text) return;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(text->c_str(), &end);
  if (text->empty() || end != text->c_str() + text->size() || errno == ERANGE ||
      !std::isfinite(parsed)) {
    Fail(key, *text, "a finite number");
  }
  *value = parsed;
}

void OptionMap::Read(std::string_view key, int* value) {
  const std::string* text = Find(key);
  if (text && !ParseInteger(*text, value)) Fail(key, *text, "an integer");
}

void OptionMap::Read(std::string_view key, std::int64_t* value) {
  const std::string* text = Find(key);
  if (text && !ParseInteger(*text, value)) Fail(key, *text, "an integer");
}

void OptionMap::Read(std::string_view key, std::uint64_t* value) {
  const std::string* text = Find(key);
  if (text && !ParseInteger(*text, value)) Fail(key, *text, "a non-negative integer");
}

void OptionMap::Read(std::string_view key, bool* value) {
  const std::string* text = Find(key);
  if (!text) return;
  if (*text == "true" || *text == "1" || *text == "on" || *text == "yes") {
    *value = true;
  } else if (*text == "false" || *text == "0" || *text == "off" || *text == "no") {
    *value = false;
  } else {
    Fail(key, *text, "a boolean (true/false)");
  }
}

void OptionMap::Read(std::string_view key, std::string* value) {
  const std::string* text = Find(key);
  if (text) *value = *text;
}

void OptionMap::RejectUnknown() const {
  std::string unknown;
  for (const auto& [key, value] : values_) {
    if (known_.count(key)) continue;
    unknown += (unknown.empty() ? "'" : ", '") + key + "'";
  }
  if (unknown.empty()) return;
  std::string known;
  for (const auto& key : known_) known += (known.empty() ? "" : ", ") + key;
  throw InvalidOptions("unknown option " + unknown + " for " + context_ +
                       "; known: " + (known.empty() ? "(none)" : known));
}

std::string OptionMap::ToString() const {
  std::string out;
  for (const auto& [key, value] : values_) out += (out.empty() ? "" : ",") + key + "=" + value;
  return out;
}

}  // namespace omnilrf::core
