// The project's one option schema (Ceres' OPTION_GE in internal/ceres/solver.cc, typed once).
// An options struct declares each field once, with the key a user types, its unit and its rule:
//
//   template <typename Visitor> void Visit(Visitor& v) {
//     v("swarm_size", swarm_size, "particles", "N of Eq. 3.1", core::AtLeast(2));
//     v({"window_xy_m", "window_xy"}, window.xy_meters, "m", "x/y half-width", core::AtLeast(0));
//   }
//
// and the visitors below do the rest: reading `key=value` text (core::OptionMap) with the rule
// checked against the key as the user typed it, validating a struct (CheckRules, so Validate()
// only adds the rules that tie two fields together), and listing keys, defaults, units and rules
// (`omnilrf solvers`, `--help`). A key whose unit is physical carries it as a suffix
// (`_m`, `_deg`, `_rad`, `_s`, `_px`); a former name is accepted as an alias with a one-line
// notice (see SetOptionNoticeHandler). Enum fields need `const char* ToString(E)`,
// `bool FromString(std::string_view, E*)` and `std::string KnownValues(E)` findable by
// argument-dependent lookup.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "models/core/error.h"
#include "models/core/option_map.h"

namespace omnilrf::core {

// The key of one option, and the name it had before (accepted with a notice), if any.
struct OptionKey {
  OptionKey(const char* key_name) : name(key_name) {}  // NOLINT: a plain key reads as a literal
  OptionKey(const char* key_name, const char* former) : name(key_name), alias(former) {}
  std::string_view name;
  std::string_view alias;
};

// The rule one numeric option obeys.
struct OptionRule {
  enum class Kind { kAny, kAtLeast, kGreaterThan, kClosedRange, kHalfOpenRange, kOpenRange };
  Kind kind = Kind::kAny;
  double low = 0.0;
  double high = 0.0;

  bool Holds(double value) const;
  // ">= 2", "> 0", "in [0, 1]", "in (0, 1]", "in (0, 90)"; empty for kAny.
  std::string ToString() const;
};
inline OptionRule AtLeast(double low) { return {OptionRule::Kind::kAtLeast, low, 0.0}; }
inline OptionRule GreaterThan(double low) { return {OptionRule::Kind::kGreaterThan, low, 0.0}; }
// low <= value <= high.
inline OptionRule InRange(double low, double high) {
  return {OptionRule::Kind::kClosedRange, low, high};
}
// low < value <= high.
inline OptionRule InHalfOpenRange(double low, double high) {
  return {OptionRule::Kind::kHalfOpenRange, low, high};
}
// low < value < high.
inline OptionRule InOpenRange(double low, double high) {
  return {OptionRule::Kind::kOpenRange, low, high};
}

struct OptionDoc {
  std::string key;
  std::string default_value;
  std::string unit;
  std::string description;
  std::string rule;   // e.g. ">= 0"; empty when any value goes
  std::string alias;  // the former name, still accepted
};

// Receives the notices of option reading (a former key name used); the CLI prints them. Each
// distinct notice is delivered once per process. Without a handler notices are dropped.
void SetOptionNoticeHandler(std::function<void(const std::string&)> handler);
void OptionNotice(const std::string& notice);

namespace internal {

std::string FormatOptionValue(double value);
inline std::string FormatOptionValue(bool value) { return value ? "true" : "false"; }
inline std::string FormatOptionValue(const std::string& value) { return value; }
template <std::integral T>
requires(!std::same_as<T, bool>) std::string FormatOptionValue(T value) {
  return std::to_string(value);
}
template <typename T>
requires std::is_enum_v<T> std::string FormatOptionValue(T value) { return ToString(value); }

template <typename T>
constexpr bool kRuleApplies = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

// "-1 m" / "0" (value and unit, for messages).
template <typename T>
std::string ValueWithUnit(const T& value, std::string_view unit) {
  return FormatOptionValue(value) + (unit.empty() ? "" : " " + std::string(unit));
}

}  // namespace internal

// Reads every field the options struct declares from `map`, with keys prefixed by `prefix`
// (e.g. "pso." inside a hybrid), checking each typed value against its rule. Unknown keys are
// left for OptionMap::RejectUnknown().
class OptionReader {
 public:
  explicit OptionReader(OptionMap* map, std::string prefix = "")
      : map_(map), prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(const OptionKey& key, T& field, std::string_view unit, std::string_view /*why*/,
                  const OptionRule& rule = {}) {
    const std::string typed = TypedKey(key);
    if (typed.empty()) return;
    if constexpr (std::is_enum_v<T>) {
      std::string text = internal::FormatOptionValue(field);
      map_->Read(typed, &text);
      if (!FromString(text, &field)) {
        throw InvalidOptions("option '" + typed + "' = '" + text + "' for " + map_->context() +
                             ": must be one of " + KnownValues(field));
      }
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, double> ||
                         std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                         std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint64_t>) {
      map_->Read(typed, &field);
      if constexpr (internal::kRuleApplies<T>) {
        if (!rule.Holds(static_cast<double>(field))) {
          throw InvalidOptions("option '" + typed + "' = " + internal::ValueWithUnit(field, unit) +
                               " for " + map_->context() + ": must be " + rule.ToString() +
                               (unit.empty() ? "" : " " + std::string(unit)));
        }
      }
    } else {
      static_assert(sizeof(T) == 0, "unsupported option field type");
    }
  }

 private:
  // The key the user typed for this field ("" when neither the key nor its alias is given).
  std::string TypedKey(const OptionKey& key);

  OptionMap* map_;
  std::string prefix_;
};

// Collects key, default (the value the field holds when visited), unit, reason and rule.
class OptionDocumenter {
 public:
  explicit OptionDocumenter(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(const OptionKey& key, T& field, std::string_view unit, std::string_view why,
                  const OptionRule& rule = {}) {
    docs_.push_back(
        OptionDoc{prefix_ + std::string(key.name), internal::FormatOptionValue(field),
                  std::string(unit), std::string(why), rule.ToString(),
                  key.alias.empty() ? std::string() : prefix_ + std::string(key.alias)});
  }
  std::vector<OptionDoc>& docs() { return docs_; }

 private:
  std::string prefix_;
  std::vector<OptionDoc> docs_;
};

// Checks every declared rule; throws InvalidOptions("<owner>: <key> = <value> <unit>; must be
// <rule>") naming the first broken one by its key.
class RuleChecker {
 public:
  explicit RuleChecker(std::string_view owner) : owner_(owner) {}

  template <typename T>
  void operator()(const OptionKey& key, T& field, std::string_view unit, std::string_view /*why*/,
                  const OptionRule& rule = {}) {
    if constexpr (internal::kRuleApplies<T>) {
      if (!rule.Holds(static_cast<double>(field))) {
        throw InvalidOptions(owner_ + ": " + std::string(key.name) + " = " +
                             internal::ValueWithUnit(field, unit) + "; must be " + rule.ToString());
      }
    }
  }

 private:
  std::string owner_;
};

// Checks the rules of every field `options` declares (see RuleChecker).
template <typename Options>
void CheckRules(Options options, std::string_view owner) {
  RuleChecker checker(owner);
  options.Visit(checker);
}

// Reads an options struct from `map` starting from `defaults`, then validates it.
template <typename Options>
Options ReadOptions(OptionMap* map, Options defaults, const std::string& prefix = "") {
  OptionReader reader(map, prefix);
  defaults.Visit(reader);
  defaults.Validate();
  return defaults;
}

// Parses "k=v,..." into a fresh struct over `defaults` and rejects unknown keys; `context` names
// the consumer in messages (e.g. "the localizer").
template <typename Options>
Options ParseOptions(std::string_view text, Options defaults, const std::string& context) {
  OptionMap map = OptionMap::Parse(text, context);
  Options options = ReadOptions(&map, std::move(defaults));
  map.RejectUnknown();
  return options;
}

template <typename Options>
std::vector<OptionDoc> DocumentOptions(Options defaults, const std::string& prefix = "") {
  OptionDocumenter documenter(prefix);
  defaults.Visit(documenter);
  return std::move(documenter.docs());
}

// "key=default unit (rule): why" lines, one per option, for --help listings.
std::string FormatOptionDocs(const std::vector<OptionDoc>& docs, std::string_view indent = "  ");

}  // namespace omnilrf::core
