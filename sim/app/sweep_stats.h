// sweep_stats.h: a statistic across a sweep point's seeds: its mean and 95 % confidence interval.
// Models: the interval mean ± t(0.975, n − 1) · s / √n of n independent runs (s the sample standard
// deviation), Student's t quantile found by bisection on its CDF, 1 − I_x(ν/2, 1/2) / 2 with
// x = ν / (ν + t²) (the regularized incomplete beta function by its continued fraction, Numerical Recipes
// §6.4). Source: docs/models.md "Confidence interval across seeds".
// Ignores: correlation between seeds (each seeds its own random streams).
#pragma once

#include <optional>
#include <vector>

namespace mtp::sim {

// The regularized incomplete beta function I_x(a, b), for x in [0, 1] and a, b > 0.
double incomplete_beta(double x, double a, double b);
// Student's t distribution with `df` degrees of freedom (> 0): P(T <= t).
double student_t_cdf(double t, double df);
// Its quantile: the t with student_t_cdf(t, df) = p, for p in (0, 1).
double student_t_quantile(double p, double df);

struct SeedInterval {
  int n = 0;
  double mean = 0;
  std::optional<double> low, high;  // n >= 2
};
// The mean of `values` and its 95 % interval (none for fewer than two values).
SeedInterval seed_interval(const std::vector<double>& values);

}  // namespace mtp::sim
