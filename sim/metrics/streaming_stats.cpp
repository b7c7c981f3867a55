#include "sim/metrics/streaming_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace mtp::sim {

StreamingStats::StreamingStats(double relative_error, double zero_below)
    : alpha_(relative_error), zero_below_(zero_below) {
  if (!(relative_error > 0 && relative_error < 0.5))
    throw std::invalid_argument("StreamingStats: relative error must be in (0, 0.5)");
  gamma_ = (1 + alpha_) / (1 - alpha_);
  log_gamma_ = std::log(gamma_);
  inv_log_gamma_ = 1.0 / log_gamma_;
  bucket_margin_ = 1e-12 * inv_log_gamma_;
}

void StreamingStats::Side::add(std::int64_t index, std::uint64_t n) {
  constexpr auto kMax = static_cast<std::int64_t>(kMaxBuckets);
  if (low.empty()) {
    offset = index;
    low.assign(1, 0);
  } else if (index < offset) {
    // Never more than kMax buckets below the highest: lower magnitudes collapse into the lowest kept.
    const std::int64_t lowest = offset + static_cast<std::int64_t>(low.size()) - kMax;
    index = std::max(index, lowest);
    if (index < offset) {
      grow_to(low.size() + static_cast<std::size_t>(offset - index));
      low.insert(low.begin(), static_cast<std::size_t>(offset - index), 0);
      offset = index;
    }
  } else if (index >= offset + static_cast<std::int64_t>(low.size())) {
    grow_to(static_cast<std::size_t>(index - offset + 1));
    low.resize(static_cast<std::size_t>(index - offset + 1), 0);
    if (low.size() > kMaxBuckets) {  // the lowest buckets collapse into the new lowest
      const std::size_t drop = low.size() - kMaxBuckets;
      std::uint64_t merged = 0;
      for (std::size_t i = 0; i <= drop; ++i) merged += count(i);
      low.erase(low.begin(), low.begin() + static_cast<std::ptrdiff_t>(drop));
      offset += static_cast<std::int64_t>(drop);
      // Every carry at or below the new lowest goes (the new lowest's too: its count is set below).
      wraps.erase(wraps.begin(), std::upper_bound(wraps.begin(), wraps.end(), std::pair{offset, UINT64_MAX}));
      low[0] = static_cast<std::uint16_t>(merged & 0xffff);
      if (merged >> 16) add_wraps(offset, merged >> 16);
    }
  }
  const auto k = static_cast<std::size_t>(index - offset);
  const std::uint64_t total = low[k] + n;  // a count stays far below 2^64
  low[k] = static_cast<std::uint16_t>(total & 0xffff);
  if (total >> 16) add_wraps(index, total >> 16);
}

// A range grows a few buckets at a time, at either end: capacity in steps of an eighth (at least 64
// counters) rather than doubling, so that a long run's sparse, wide histograms hold little slack.
void StreamingStats::Side::grow_to(std::size_t n) {
  if (n <= low.capacity()) return;
  std::vector<std::uint16_t> grown;
  grown.reserve(n + std::max<std::size_t>(n / 8, 64));
  grown.assign(low.begin(), low.end());
  low.swap(grown);
}

void StreamingStats::Side::add_wraps(std::int64_t index, std::uint64_t n) {
  const auto it = std::lower_bound(wraps.begin(), wraps.end(), std::pair{index, std::uint64_t{0}});
  if (it != wraps.end() && it->first == index)
    it->second += n;
  else
    wraps.insert(it, {index, n});
}

std::uint64_t StreamingStats::Side::count(std::size_t k) const {
  const std::int64_t index = offset + static_cast<std::int64_t>(k);
  const auto it = std::lower_bound(wraps.begin(), wraps.end(), std::pair{index, std::uint64_t{0}});
  return low[k] + (it != wraps.end() && it->first == index ? it->second << 16 : 0);
}

double StreamingStats::value_of(std::int64_t i) const {
  return 2.0 * std::exp(static_cast<double>(i) * log_gamma_) / (gamma_ + 1.0);
}

namespace detail {
LogTable::LogTable() {
  constexpr int n = 1 << kLogTableBits;
  for (int j = 0; j < n; ++j) {
    const double c = 1.0 + (j + 0.5) / n;
    e[j] = {std::log(c), 1.0 / c};
  }
}
const LogTable kLogTable;
}  // namespace detail

std::int64_t StreamingStats::exact_bucket_of(double m) const {
  return static_cast<std::int64_t>(std::ceil(std::log(m) * inv_log_gamma_));
}

void StreamingStats::reject(double x) {
  throw std::invalid_argument("StreamingStats: a non-finite value (" + std::to_string(x) + ")");
}

void StreamingStats::merge(const StreamingStats& o) {
  if (o.alpha_ != alpha_ || o.zero_below_ != zero_below_)
    throw std::invalid_argument("StreamingStats: merging sketches of different accuracy");
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  // Chan et al.'s pairwise update of the mean and M2.
  const double na = static_cast<double>(n_), nb = static_cast<double>(o.n_), d = o.w_mean_ - w_mean_;
  w_m2_ += o.w_m2_ + d * d * na * nb / (na + nb);
  w_mean_ += d * nb / (na + nb);
  const double t = sum_ + o.sum_;
  sum_c_ += (std::abs(sum_) >= std::abs(o.sum_) ? (sum_ - t) + o.sum_ : (o.sum_ - t) + sum_) + o.sum_c_;
  sum_ = t;
  n_ += o.n_;
  zeros_ += o.zeros_;
  min_ = std::min(min_, o.min_);
  max_ = std::max(max_, o.max_);
  for (const auto* side : {&o.pos_, &o.neg_}) {
    Side& mine = side == &o.pos_ ? pos_ : neg_;
    for (std::size_t i = 0; i < side->low.size(); ++i)
      if (const std::uint64_t c = side->count(i)) mine.add(side->offset + static_cast<std::int64_t>(i), c);
  }
}

double StreamingStats::mean() const {
  return n_ ? (sum_ + sum_c_) / static_cast<double>(n_) : 0.0;
}

double StreamingStats::stddev() const {
  return n_ > 1 ? std::sqrt(std::max(0.0, w_m2_) / static_cast<double>(n_ - 1)) : 0.0;
}

double StreamingStats::order_statistic(std::uint64_t rank) const {
  // In value order: negative buckets by decreasing magnitude, zeros, positive by increasing magnitude.
  std::uint64_t seen = 0;
  double v = 0;
  bool found = false;
  for (std::size_t k = neg_.low.size(); k-- > 0 && !found;) {
    seen += neg_.count(k);
    if (rank < seen) {
      v = -value_of(neg_.offset + static_cast<std::int64_t>(k));
      found = true;
    }
  }
  if (!found) {
    seen += zeros_;
    if (rank < seen) {
      v = 0;
      found = true;
    }
  }
  for (std::size_t k = 0; k < pos_.low.size() && !found; ++k) {
    seen += pos_.count(k);
    if (rank < seen) {
      v = value_of(pos_.offset + static_cast<std::int64_t>(k));
      found = true;
    }
  }
  if (!found) v = max_;
  return std::clamp(v, min_, max_);
}

double StreamingStats::quantile(double q) const {
  if (n_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const double h = static_cast<double>(n_ - 1) * q;
  const auto k = static_cast<std::uint64_t>(std::floor(h));
  const double xk = order_statistic(k);
  if (k + 1 >= n_) return xk;
  const double xk1 = order_statistic(k + 1);
  return xk + (h - static_cast<double>(k)) * (xk1 - xk);
}

Distribution StreamingStats::summary() const {
  Distribution d;
  d.count = n_;
  if (n_ == 0) return d;
  d.mean = mean();
  d.stddev = stddev();
  d.min = min_;
  d.max = max_;
  d.p50 = quantile(0.50);
  d.p95 = quantile(0.95);
  d.p99 = quantile(0.99);
  return d;
}

}  // namespace mtp::sim
