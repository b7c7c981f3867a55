// Welch's band power against closed forms: a sinusoid above the cut-off has RMS B/√2, one below it
// contributes nothing, white noise gives σ·√(3·(1 − 2·cutoff/rate)); invalid samples split the runs.
#include "sim/metrics/error_spectrum.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

using namespace mtp;
using namespace mtp::metrics;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
std::vector<Vec3> sines(std::size_t n, double rate, double a, double f_low, double b, double f_high) {
  std::vector<Vec3> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate;
    const double low = a * std::sin(2 * std::numbers::pi * f_low * t + 0.3);
    const double high = b * std::sin(2 * std::numbers::pi * f_high * t + 1.1);
    x[i] = Vec3(low + high, 0.5 * low, 0.0);  // the high part on one axis only
  }
  return x;
}
}  // namespace

TEST_CASE("A sinusoid above the cut-off has band RMS B over root two and one below it none", "[metrics]") {
  const double rate = GENERATE(60.0, 90.0, 120.0);
  const double cutoff = 5;
  const auto x = sines(20000, rate, 3.0, 0.8, 0.2, 13.0);
  const BandPower p = power_above(x, {}, rate, cutoff);
  INFO("rate " << rate << " Hz: " << p.segments << " segments of " << p.segment);
  CHECK_THAT(p.rms, WithinRel(0.2 / std::sqrt(2.0), 0.01));
  // Only the slow part: its 3-degree swing leaks less than a thousandth of itself past the cut-off.
  const BandPower slow = power_above(sines(20000, rate, 3.0, 0.8, 0.0, 13.0), {}, rate, cutoff);
  CHECK(slow.rms < 3e-3);
}

TEST_CASE("White noise keeps the share of its power above the cut-off", "[metrics]") {
  const double cutoff = GENERATE(0.0, 5.0, 20.0);
  const double rate = 90, sigma = 0.7;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0.0, sigma);
  std::vector<Vec3> x(200000);
  for (Vec3& v : x) v = Vec3(nd(rng), nd(rng), nd(rng));
  const BandPower p = power_above(x, {}, rate, cutoff);
  // Bins are discrete: the share above is the fraction of bins whose |f| exceeds the cut-off.
  std::size_t above = 0;
  for (std::size_t k = 0; k < p.segment; ++k)
    above += static_cast<double>(std::min(k, p.segment - k)) * rate / static_cast<double>(p.segment) > cutoff;
  const double expect = sigma * std::sqrt(3.0 * static_cast<double>(above) / static_cast<double>(p.segment));
  INFO("cut-off " << cutoff << " Hz, closed form " << sigma * std::sqrt(3.0 * (1 - 2 * cutoff / rate)));
  CHECK_THAT(p.rms, WithinRel(expect, 0.02));
}

TEST_CASE("Invalid samples split the signal into runs and too short a signal gives NaN", "[metrics]") {
  const double rate = 90;
  auto x = sines(4000, rate, 1.0, 0.5, 0.4, 20.0);
  std::vector<std::uint8_t> valid(x.size(), 1);
  // A burst of garbage, marked invalid, must not count.
  for (std::size_t i = 1000; i < 1100; ++i) x[i] = Vec3(1e6, -1e6, 1e6), valid[i] = 0;
  const BandPower p = power_above(x, valid, rate, 5.0);
  CHECK_THAT(p.rms, WithinRel(0.4 / std::sqrt(2.0), 0.02));
  const std::vector<Vec3> tiny(10, Vec3(1, 2, 3));
  CHECK(std::isnan(power_above(tiny, {}, rate, 5.0).rms));
  // A short run shrinks the segment to fit, down to 16 samples.
  const BandPower short_run = power_above(sines(100, rate, 0.0, 0.5, 0.4, 30.0), {}, rate, 5.0);
  CHECK(short_run.segment == 64);
  CHECK_THAT(short_run.rms, WithinRel(0.4 / std::sqrt(2.0), 0.1));
}

TEST_CASE("A cut-off at or above the Nyquist rate, a bad segment or mask is refused", "[metrics]") {
  const std::vector<Vec3> x(300, Vec3(0));
  CHECK_THROWS_AS(power_above(x, {}, 90, 45), std::invalid_argument);
  CHECK_THROWS_AS(power_above(x, {}, 0, 5), std::invalid_argument);
  CHECK_THROWS_AS(power_above(x, {}, 90, 5, 100), std::invalid_argument);
  CHECK_THROWS_AS(power_above(x, std::vector<std::uint8_t>(3, 1), 90, 5), std::invalid_argument);
}
