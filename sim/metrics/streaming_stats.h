// streaming_stats.h: summary statistics of a stream of values in memory independent of its length.
//
// Models: what a metric of an hours-long run is reported as, accumulated value by value: count,
// mean (Neumaier-compensated sum), standard deviation (Welford's update), exact min and max, and
// quantiles from a histogram of logarithmic buckets (the DDSketch mapping of Masson, Rim and Lee,
// VLDB 2019): bucket i holds the values in (γ^(i−1), γ^i] with γ = (1 + α)/(1 − α), and answers with
// 2γ^i/(γ + 1), which is within a relative α of every value in it. Quantiles interpolate between
// order statistics as Distribution does (type 7): each of the two order statistics is estimated from
// its bucket and clamped to [min, max], so the result is within α·max(|x_k|, |x_k+1|) of the exact
// type-7 quantile (the stated, tested bound), and exact for a constant stream. Negative values use a
// mirrored histogram; |x| below `zero_below` (default kZeroBelow) counts as zero, so a quantile there
// is within that absolute resolution (a metric states its own, e.g. a micro-pixel). Memory: one counter per bucket between the
// smallest and largest magnitude seen (about 1 150 buckets per decade at α = 0.1 %), at most
// kMaxBuckets per sign: magnitudes further below the largest collapse into the lowest
// bucket kept (DDSketch's collapsing-lowest store), so quantiles down there are answered by that
// bucket's value (at most the bound's floor) while those above keep the bound, and memory stays bounded
// however long the run and however small its rare values.
// Ignores: merging sketches of different α; NaN (rejected).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/metrics/distribution.h"

namespace mtp::sim {

class StreamingStats {
 public:
  static constexpr double kDefaultRelativeError = 1e-3;  // α: 0.1 %
  static constexpr double kZeroBelow = 1e-12;
  static constexpr std::size_t kMaxBuckets = 32768;  // per sign: about 28 decades at α = 0.1 %

  explicit StreamingStats(double relative_error = kDefaultRelativeError, double zero_below = kZeroBelow);

  // Adds one value; throws std::invalid_argument for NaN or infinity.
  void add(double x);
  // Adds every value another accumulator (of the same α) has seen.
  void merge(const StreamingStats& other);

  std::size_t count() const { return n_; }
  double mean() const;
  double stddev() const;  // sample standard deviation (n − 1), 0 for fewer than two values
  double min() const { return min_; }
  double max() const { return max_; }
  // The q-quantile (0 <= q <= 1), type 7, within the bound above; 0 for an empty stream.
  double quantile(double q) const;
  Distribution summary() const;
  double relative_error() const { return alpha_; }
  // Counters held (the memory the histogram takes, in buckets).
  std::size_t buckets() const { return pos_.counts.size() + neg_.counts.size(); }

 private:
  struct Side {  // buckets of one sign: counts[i] is bucket (offset + i)
    std::int64_t offset = 0;
    std::vector<std::uint64_t> counts;
    void add(std::int64_t index, std::uint64_t n = 1);
  };
  std::int64_t index_of(double magnitude) const;
  double value_of(std::int64_t index) const;
  double order_statistic(std::uint64_t rank) const;  // 0-based rank, estimated

  double alpha_, gamma_, log_gamma_, zero_below_;
  double inv_log_gamma_;  // 1 / log γ: an index is a logarithm and a multiply
  std::uint64_t n_ = 0, zeros_ = 0;
  double sum_ = 0, sum_c_ = 0;    // Neumaier
  double w_mean_ = 0, w_m2_ = 0;  // Welford
  double min_ = 0, max_ = 0;
  Side pos_, neg_;
};

}  // namespace mtp::sim
