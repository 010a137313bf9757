#include "models/core/option_schema.h"

#include <mutex>
#include <set>

namespace omnilrf::core {
namespace {

struct NoticeState {
  std::mutex mutex;
  std::function<void(const std::string&)> handler;
  std::set<std::string> delivered;
};

NoticeState& Notices() {
  static NoticeState state;
  return state;
}

}  // namespace

bool OptionRule::Holds(double value) const {
  switch (kind) {
    case Kind::kAny:
      return true;
    case Kind::kAtLeast:
      return value >= low;
    case Kind::kGreaterThan:
      return value > low;
    case Kind::kClosedRange:
      return value >= low && value <= high;
    case Kind::kHalfOpenRange:
      return value > low && value <= high;
    case Kind::kOpenRange:
      return value > low && value < high;
  }
  return true;
}

std::string OptionRule::ToString() const {
  using internal::FormatOptionValue;
  switch (kind) {
    case Kind::kAny:
      return "";
    case Kind::kAtLeast:
      return ">= " + FormatOptionValue(low);
    case Kind::kGreaterThan:
      return "> " + FormatOptionValue(low);
    case Kind::kClosedRange:
      return "in [" + FormatOptionValue(low) + ", " + FormatOptionValue(high) + "]";
    case Kind::kHalfOpenRange:
      return "in (" + FormatOptionValue(low) + ", " + FormatOptionValue(high) + "]";
    case Kind::kOpenRange:
      return "in (" + FormatOptionValue(low) + ", " + FormatOptionValue(high) + ")";
  }
  return "";
}

void SetOptionNoticeHandler(std::function<void(const std::string&)> handler) {
  NoticeState& state = Notices();
  const std::lock_guard<std::mutex> lock(state.mutex);
  state.handler = std::move(handler);
}

void OptionNotice(const std::string& notice) {
  NoticeState& state = Notices();
  const std::lock_guard<std::mutex> lock(state.mutex);
  if (!state.handler || !state.delivered.insert(notice).second) return;
  state.handler(notice);
}

namespace internal {

std::string FormatOptionValue(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

}  // namespace internal

std::string OptionReader::TypedKey(const OptionKey& key) {
  const std::string name = prefix_ + std::string(key.name);
  if (key.alias.empty()) return name;
  const std::string alias = prefix_ + std::string(key.alias);
  const bool has_name = map_->Has(name);
  const bool has_alias = map_->Has(alias);
  if (has_name && has_alias) {
    throw InvalidOptions("option '" + name + "' given twice for " + map_->context() +
                         ", also by its former name '" + alias + "'");
  }
  if (!has_alias) return name;
  OptionNotice("option '" + alias + "' is now called '" + name + "' (" + map_->context() + ")");
  return alias;
}

std::string FormatOptionDocs(const std::vector<OptionDoc>& docs, std::string_view indent) {
  std::string out;
  for (const OptionDoc& doc : docs) {
    out += std::string(indent) + doc.key + "=" + doc.default_value;
    if (!doc.unit.empty()) out += " " + doc.unit;
    if (!doc.rule.empty()) out += " (" + doc.rule + ")";
    out += ": " + doc.description;
    if (!doc.alias.empty()) out += " [formerly " + doc.alias + "]";
    out += "\n";
  }
  return out;
}

}  // namespace omnilrf::core
