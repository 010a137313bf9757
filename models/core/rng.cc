#include "models/core/rng.h"

#include <cmath>

namespace omnilrf::core {

std::uint64_t DeriveSeed(std::uint64_t base_seed, std::string_view key, std::uint64_t index) {
  // FNV-1a over the key, then mixed with the base seed and the index.
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  for (char c : key) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001B3ULL;
  }
  std::uint64_t state = base_seed ^ hash;
  SplitMix64(state);
  state ^= index * 0xD1B54A32D192ED03ULL;
  return SplitMix64(state);
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t state = seed;
  std::seed_seq sequence{
      static_cast<std::uint32_t>(SplitMix64(state)), static_cast<std::uint32_t>(SplitMix64(state)),
      static_cast<std::uint32_t>(SplitMix64(state)), static_cast<std::uint32_t>(SplitMix64(state))};
  engine_.seed(sequence);
}

double Rng::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

std::uint64_t Rng::UniformIndex(std::uint64_t n) {
  // Rejection sampling avoids modulo bias.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t value;
  do {
    value = engine_();
  } while (value >= limit);
  return value % n;
}

double Rng::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_normal_ = true;
  return u * factor;
}

}  // namespace omnilrf::core
