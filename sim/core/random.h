// random.h: seeded, independent random streams, one per component.
//
// Models: each component (an IMU's noise, a render-time jitter, a synthetic motion) draws from its own
// stream, seeded from (experiment seed, component name) through SplitMix64 over an FNV-1a hash of the
// name. Adding a component therefore never changes another component's numbers. The generator is
// xoshiro256++ (Blackman & Vigna 2018); uniform and normal variates are computed here, not by
// <random>'s distributions, so results are identical across standard libraries. Ignores:
// cryptographic quality.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace mtp {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);
  // The stream of component `name` in an experiment seeded with `seed`.
  static RandomStream for_component(std::uint64_t seed, std::string_view name);

  std::uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), unbiased (Lemire's method); n > 0.
  std::uint64_t below(std::uint64_t n);
  // Standard normal (Marsaglia's polar method; the spare variate is kept).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // Exponential with the given mean.
  double exponential(double mean);

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// FNV-1a, 64-bit: a stable hash of a component name.
std::uint64_t stable_hash(std::string_view s);
// SplitMix64's finalizer.
std::uint64_t mix64(std::uint64_t x);

}  // namespace mtp
