// One description of an options struct serves three uses: reading it from `key=value` text
// (core::OptionMap), listing it with defaults and units (`omnilrf solvers`), and printing a
// configured instance. An options struct exposes
//
//   template <typename Visitor> void Visit(Visitor& v) {
//     v("swarm_size", swarm_size, "particles", "enough to cover a 2 m x 90 deg window");
//   }
//
// and the visitors below do the rest, so a field's key, unit and reason live in one place.
// Enum fields need `const char* ToString(E)` and `bool FromString(std::string_view, E*)` and
// `std::string KnownValues(E)` findable by argument-dependent lookup.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "models/core/error.h"
#include "models/core/option_map.h"

namespace omnilrf::solvers {

struct OptionDoc {
  std::string key;
  std::string default_value;
  std::string unit;
  std::string description;
};

namespace internal {

inline std::string FormatOptionValue(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}
inline std::string FormatOptionValue(bool value) { return value ? "true" : "false"; }
inline std::string FormatOptionValue(const std::string& value) { return value; }
template <std::integral T>
requires(!std::same_as<T, bool>) std::string FormatOptionValue(T value) {
  return std::to_string(value);
}
template <typename T>
requires std::is_enum_v<T> std::string FormatOptionValue(T value) { return ToString(value); }

}  // namespace internal

// Reads every field the options struct declares from `map`, with keys prefixed by `prefix`
// (e.g. "pso." inside a hybrid). Unknown keys are left for OptionMap::RejectUnknown().
class OptionReader {
 public:
  OptionReader(core::OptionMap* map, std::string prefix = "")
      : map_(map), prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(std::string_view key, T& field, std::string_view /*unit*/,
                  std::string_view /*why*/) {
    const std::string full_key = prefix_ + std::string(key);
    if constexpr (std::is_enum_v<T>) {
      std::string text = internal::FormatOptionValue(field);
      map_->Read(full_key, &text);
      if (!FromString(text, &field)) {
        throw core::InvalidOptions("option " + full_key + " = '" + text + "' for " +
                                   map_->context() + "; known: " + KnownValues(field));
      }
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, double> ||
                         std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                         std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint64_t>) {
      map_->Read(full_key, &field);
    } else {
      static_assert(sizeof(T) == 0, "unsupported option field type");
    }
  }

 private:
  core::OptionMap* map_;
  std::string prefix_;
};

// Collects key, default (the value the field holds when visited), unit and reason of each field.
class OptionDocumenter {
 public:
  explicit OptionDocumenter(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(std::string_view key, T& field, std::string_view unit, std::string_view why) {
    docs_.push_back(OptionDoc{prefix_ + std::string(key), internal::FormatOptionValue(field),
                              std::string(unit), std::string(why)});
  }
  std::vector<OptionDoc>& docs() { return docs_; }

 private:
  std::string prefix_;
  std::vector<OptionDoc> docs_;
};

// Reads an options struct from `map` starting from `defaults`, then validates it.
template <typename Options>
Options ReadOptions(core::OptionMap* map, Options defaults, const std::string& prefix = "") {
  OptionReader reader(map, prefix);
  defaults.Visit(reader);
  defaults.Validate();
  return defaults;
}

template <typename Options>
std::vector<OptionDoc> DocumentOptions(Options defaults, const std::string& prefix = "") {
  OptionDocumenter documenter(prefix);
  defaults.Visit(documenter);
  return std::move(documenter.docs());
}

// Validation helpers: throw InvalidOptions("<Struct>::<field> = <value>; must be <rule>").
namespace internal {
template <typename T>
void Require(bool ok, std::string_view owner, std::string_view field, T value,
             std::string_view rule) {
  if (!ok) {
    throw core::InvalidOptions(std::string(owner) + "::" + std::string(field) + " = " +
                               FormatOptionValue(value) + "; must be " + std::string(rule));
  }
}
}  // namespace internal

}  // namespace omnilrf::solvers
