// The confidence interval across seeds (sim/app/sweep_stats.h) against closed forms of Student's t.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/app/sweep_stats.h"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Student's t quantile matches its closed forms for 1, 2 and 4 degrees of freedom", "[app]") {
  const double pi = 3.14159265358979323846;
  const double p = GENERATE(0.6, 0.9, 0.975, 0.995);
  // df 1 (Cauchy): tan(pi (p - 1/2)); df 2: a sqrt(2 / (1 - a^2)), a = 2p - 1;
  // df 4: 2 sqrt(cos(acos(sqrt(alpha)) / 3) / sqrt(alpha) - 1), alpha = 4p(1 - p).
  CHECK_THAT(mtp::sim::student_t_quantile(p, 1), WithinRel(std::tan(pi * (p - 0.5)), 1e-10));
  const double a = 2 * p - 1;
  CHECK_THAT(mtp::sim::student_t_quantile(p, 2), WithinRel(a * std::sqrt(2 / (1 - a * a)), 1e-10));
  const double alpha = 4 * p * (1 - p);
  const double t4 = 2 * std::sqrt(std::cos(std::acos(std::sqrt(alpha)) / 3) / std::sqrt(alpha) - 1);
  CHECK_THAT(mtp::sim::student_t_quantile(p, 4), WithinRel(t4, 1e-10));
  CHECK_THAT(mtp::sim::student_t_quantile(1 - p, 4), WithinRel(-t4, 1e-10));
}

TEST_CASE("Student's t CDF at 3 degrees of freedom is its closed form, and tends to the normal", "[app]") {
  const double pi = 3.14159265358979323846;
  const double t = GENERATE(-4.0, -0.5, 0.0, 0.7, 2.0, 9.0);
  const double u = t / std::sqrt(3.0);
  CHECK_THAT(mtp::sim::student_t_cdf(t, 3), WithinAbs(0.5 + (u / (1 + u * u) + std::atan(u)) / pi, 1e-13));
  CHECK_THAT(mtp::sim::student_t_cdf(t, 1e7), WithinAbs(0.5 * std::erfc(-t / std::sqrt(2.0)), 1e-6));
}

TEST_CASE("The seeds' interval is mean ± t(0.975, n-1) s / sqrt(n), none for one seed", "[app]") {
  const auto one = mtp::sim::seed_interval({4.0});
  CHECK(one.n == 1);
  CHECK(one.mean == 4.0);
  CHECK_FALSE(one.low.has_value());
  // 1, 2, 6: mean 3, s^2 = (4 + 1 + 9) / 2 = 7; df 2: t = 0.95 sqrt(2 / (1 - 0.95^2)).
  const auto three = mtp::sim::seed_interval({1.0, 2.0, 6.0});
  const double half = 0.95 * std::sqrt(2 / (1 - 0.95 * 0.95)) * std::sqrt(7.0 / 3.0);
  CHECK(three.mean == 3.0);
  CHECK_THAT(*three.low, WithinRel(3 - half, 1e-12));
  CHECK_THAT(*three.high, WithinRel(3 + half, 1e-12));
}
