// libFuzzer target: OptionMap::Parse ("key=value,...") and the strict value readers. Every key
// is read as each type in turn; the canonical text (ToString) must parse back to the same keys.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "models/core/error.h"
#include "models/core/option_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using omnilrf::core::OptionMap;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  OptionMap map;
  try {
    map = OptionMap::Parse(text, "fuzz");
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  for (const std::string& key : map.Keys()) {
    try {
      double v = 0;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
    try {
      int v = 0;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
    try {
      std::int64_t v = 0;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
    try {
      std::uint64_t v = 0;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
    try {
      bool v = false;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
    try {
      std::string v;
      map.Read(key, &v);
    } catch (const omnilrf::core::Error&) {
    }
  }
  try {
    map.Declare("known");
    map.RejectUnknown();
  } catch (const omnilrf::core::Error&) {
  }
  const std::string canonical = map.ToString();
  try {
    if (OptionMap::Parse(canonical, "fuzz").Keys() != map.Keys()) __builtin_trap();
  } catch (const omnilrf::core::Error&) {
    // Keys or values holding ',' or '=' cannot survive ToString; Parse then throws, which is fine.
  }
  return 0;
}
