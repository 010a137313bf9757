// A set of `key=value` options that knows which keys its consumer understood.
// The consumer reads the keys it knows (Read/Get, which also records them as known) and then calls
// RejectUnknown(), which throws InvalidOptions naming every unknown key and listing the known ones
// (Cartographer's "fail on unused keys"). Values are parsed strictly: "3x" is not an integer.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace omnilrf::core {

class OptionMap {
 public:
  OptionMap() = default;
  // `context` names the consumer in messages, e.g. "solver 'pso'".
  explicit OptionMap(std::string context) : context_(std::move(context)) {}

  // Parses "key=value,key=value" (whitespace around items ignored; empty text = no options).
  // Throws InvalidOptions on an item without '=', an empty key, or a duplicated key.
  static OptionMap Parse(std::string_view text, std::string context = "options");

  void Set(const std::string& key, const std::string& value);
  bool Has(std::string_view key) const;
  bool empty() const { return values_.empty(); }
  const std::string& context() const { return context_; }
  std::vector<std::string> Keys() const;

  // If `key` is present, parses it into *value; otherwise leaves *value unchanged (its default).
  // Either way the key is recorded as known. Throws InvalidOptions if the value does not parse.
  void Read(std::string_view key, double* value);
  void Read(std::string_view key, int* value);
  void Read(std::string_view key, std::int64_t* value);
  void Read(std::string_view key, std::uint64_t* value);
  void Read(std::string_view key, bool* value);
  void Read(std::string_view key, std::string* value);

  template <typename T>
  T Get(std::string_view key, T default_value) {
    Read(key, &default_value);
    return default_value;
  }

  // Marks a key as known without reading it (for keys handled elsewhere).
  void Declare(std::string_view key) { known_.emplace(key); }

  // Throws InvalidOptions("unknown option 'foo' for solver 'pso'; known: a, b, c").
  void RejectUnknown() const;

  // "key=value,key=value" in key order.
  std::string ToString() const;

 private:
  const std::string* Find(std::string_view key);
  [[noreturn]] void Fail(std::string_view key, const std::string& value,
                         const char* expected) const;

  std::string context_ = "options";
  std::map<std::string, std::string, std::less<>> values_;
  std::set<std::string, std::less<>> known_;
};

}  // namespace omnilrf::core
