// distribution.h: summary statistics of a sample (count, mean, spread, percentiles).
//
// Models: the summary every metric of mtpsim is reported as. Percentiles interpolate linearly between
// order statistics (Hyndman & Fan type 7, numpy's default): p(q) = x[k] + f·(x[k+1] − x[k]) with
// h = (n − 1)·q, k = floor(h), f = h − k. The mean is accumulated with Kahan–Neumaier summation so
// hours-long runs stay exact to rounding. Ignores: weights.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

namespace mtp::sim {

struct Distribution {
  std::size_t count = 0;
  double mean = 0, stddev = 0, min = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};

// Summarizes `values` (taken by value: they are sorted). An empty sample gives count 0 and zeros.
Distribution summarize(std::vector<double> values);
// The q-quantile (0 <= q <= 1) of sorted values, type 7.
double quantile_sorted(const std::vector<double>& sorted, double q);

// Its statistics as JSON; for an empty sample, count 0 and every statistic null.
nlohmann::json to_json(const Distribution& d);

}  // namespace mtp::sim
