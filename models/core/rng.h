// Seeded random numbers. Every random choice in omnilrf flows from a seed through this class,
// and the distributions are implemented here (not std::normal_distribution, whose output differs
// between standard libraries), so the same seed gives the same numbers on every platform.
// Seeds for independent trials are derived from (base seed, name, index) by DeriveSeed, never
// from a trial's position in a run, so sweeps can be split and merged.
// Not thread-safe; give each thread or trial its own Rng.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace omnilrf::core {

// SplitMix64 step (Steele et al. 2014): advances `state` and returns a well-mixed 64-bit value.
// Inline: the swarm draws its per-iteration random numbers from it (a few cycles per draw, where
// std::mt19937_64 takes about 7 ns).
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A seed for the trial (`key`, `index`) under `base_seed`; distinct keys/indices give
// statistically independent streams.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::string_view key, std::uint64_t index = 0);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  // Uniform integer in [0, n); n must be > 0.
  std::uint64_t UniformIndex(std::uint64_t n);
  // Standard normal (Marsaglia polar method).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  bool Bernoulli(double probability) { return Uniform() < probability; }

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace omnilrf::core
