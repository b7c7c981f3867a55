// The side-by-side accumulators against StreamingStats fed the same values: every moment, extreme,
// quantile and bucket count equal bit for bit, with values of both signs, zeros, many decades and
// values at bucket boundaries, accumulators skipping rounds, and block sizes around the vector width;
// the SIMD lanes against the scalar loop; a non-finite value refused without a change.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

#include "sim/metrics/streaming_stats_block.h"

using namespace mtp::sim;

namespace {
void require_same(const StreamingStats& a, const StreamingStats& b) {
  REQUIRE(a.count() == b.count());
  REQUIRE(a.mean() == b.mean());
  REQUIRE(a.stddev() == b.stddev());
  REQUIRE(a.min() == b.min());
  REQUIRE(a.max() == b.max());
  REQUIRE(a.buckets() == b.buckets());
  for (double q : {0.0, 0.01, 0.25, 0.5, 0.9, 0.99, 1.0}) REQUIRE(a.quantile(q) == b.quantile(q));
}
}  // namespace

TEST_CASE("Accumulators side by side equal StreamingStats fed the same values, bit for bit", "[metrics]") {
  const std::size_t k = GENERATE(as<std::size_t>{}, 1, 3, 8, 9, 32, 33);
  const double alpha = GENERATE(1e-3, 1e-2);
  const StreamingStats empty(alpha, 1e-6);
  StreamingStatsBlock block(k, empty);
  std::vector<StreamingStats> reference(k, empty);
  std::mt19937_64 rng(k * 31 + static_cast<std::uint64_t>(alpha * 1e4));
  std::uniform_real_distribution<double> u(0, 1);
  std::lognormal_distribution<double> ln(0.0, 3.0);
  const double gamma = (1 + alpha) / (1 - alpha);
  for (int round = 0; round < 3000; ++round) {
    for (std::size_t i = 0; i < k; ++i) {
      const double p = u(rng);
      if (p < 0.1) continue;  // this accumulator skips the round
      double x;
      if (p < 0.15)
        x = 0.0;
      else if (p < 0.2)
        x = 1e-7 * u(rng);  // below the resolution
      else if (p < 0.3)
        x = std::pow(gamma, static_cast<int>(u(rng) * 200) - 100);  // a bucket boundary
      else if (p < 0.6)
        x = 30.0 + u(rng);
      else
        x = (u(rng) < 0.3 ? -1 : 1) * ln(rng);
      block.put(i, x);
      reference[i].add(x);
    }
    block.add_round();
    // Asked between the buffer's flushes (and twice in a row), the block holds every round ended.
    if (round == 1000 || round == 1001 || round == 1002) require_same(block.stats(k - 1), reference[k - 1]);
  }
  for (std::size_t i = 0; i < k; ++i) {
    INFO("accumulator " << i << " of " << k);
    require_same(block.stats(i), reference[i]);
  }
}

TEST_CASE("The SIMD lanes compute the scalar loop's moments and buckets, round after round", "[metrics]") {
  StreamingStatsBlock::Lanes a;
  const std::size_t n = 64, rounds = StreamingStatsBlock::kRounds;
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> ln(0.0, 4.0);
  a.width = n;
  for (auto* v : {&a.n, &a.sum, &a.sum_c, &a.mean, &a.m2, &a.min, &a.max}) v->assign(n, 0.0);
  for (auto* v : {&a.x, &a.use}) v->assign(n * rounds, 0.0);
  a.bucket.assign(n * rounds, 0);
  a.exact.assign(n * rounds, 0.0);
  StreamingStatsBlock::Lanes b = a;
  const double inv = 1.0 / std::log(1.002 / 0.998), margin = 1e-12 * inv;
  for (int batch = 0; batch < 20; ++batch) {
    const std::size_t used = 1 + rng() % rounds;  // a partly filled buffer, as when stats() flushes it
    for (std::size_t k = 0; k < n * used; ++k) {
      a.x[k] = b.x[k] = (rng() % 2 ? 1 : -1) * ln(rng);
      a.use[k] = b.use[k] = rng() % 5 ? 1.0 : 0.0;
    }
    detail::add_round_lanes(a, used, inv, margin);
    detail::add_round_lanes_scalar(b, used, inv, margin);
    for (std::size_t i = 0; i < n; ++i) {
      REQUIRE(a.n[i] == b.n[i]);
      REQUIRE(a.sum[i] == b.sum[i]);
      REQUIRE(a.sum_c[i] == b.sum_c[i]);
      REQUIRE(a.mean[i] == b.mean[i]);
      REQUIRE(a.m2[i] == b.m2[i]);
      REQUIRE(a.min[i] == b.min[i]);
      REQUIRE(a.max[i] == b.max[i]);
    }
    for (std::size_t k = 0; k < n * used; ++k)
      if (b.use[k] != 0) {
        REQUIRE(a.exact[k] == b.exact[k]);
        if (!b.exact[k]) REQUIRE(a.bucket[k] == b.bucket[k]);
      }
  }
}

TEST_CASE("A non-finite value is refused and changes no accumulator", "[metrics]") {
  StreamingStatsBlock block(4, StreamingStats());
  block.put(0, 1.0);
  block.put(2, 2.0);
  block.add_round();
  block.put(0, 3.0);
  block.put(1, std::nan(""));
  CHECK_THROWS_AS(block.add_round(), std::invalid_argument);
  CHECK(block.stats(0).count() == 1);
  CHECK(block.stats(0).mean() == 1.0);
  CHECK(block.stats(1).count() == 0);
  // The refused round is dropped whole; the next one starts empty.
  block.put(3, 4.0);
  block.add_round();
  CHECK(block.stats(0).count() == 1);
  CHECK(block.stats(1).count() == 0);
  CHECK(block.stats(3).count() == 1);
  CHECK_THROWS_AS(StreamingStatsBlock(2,
                                      [] {
                                        StreamingStats s;
                                        s.add(1.0);
                                        return s;
                                      }()),
                  std::invalid_argument);
}

TEST_CASE("Side by side, a bucket past 65 535 values keeps counting as StreamingStats does", "[metrics]") {
  StreamingStatsBlock block(3, StreamingStats());
  std::vector<StreamingStats> reference(3);
  for (int round = 0; round < 200'000; ++round) {
    const double v[] = {34.165021, round % 3 ? 2.0 : 3.0, round < 150'000 ? 1.0 : 1e6};
    for (std::size_t i = 0; i < 3; ++i) {
      block.put(i, v[i]);
      reference[i].add(v[i]);
    }
    block.add_round();
  }
  for (std::size_t i = 0; i < 3; ++i) require_same(block.stats(i), reference[i]);
  CHECK_THAT(block.stats(1).quantile(0.5), Catch::Matchers::WithinRel(2.0, 1e-3));  // 133 333 of 200 000
  CHECK_THAT(block.stats(2).quantile(0.74), Catch::Matchers::WithinRel(1.0, 1e-3));
  CHECK_THAT(block.stats(2).quantile(0.76), Catch::Matchers::WithinRel(1e6, 1e-3));
}
