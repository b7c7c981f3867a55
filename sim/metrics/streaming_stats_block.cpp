#include "sim/metrics/streaming_stats_block.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

namespace mtp::sim {

namespace {
constexpr std::size_t kPad = 8;  // the widest vector: 8 doubles (AVX-512)
}

StreamingStatsBlock::StreamingStatsBlock(std::size_t k, const StreamingStats& empty)
    : StreamingStatsBlock(std::vector<StreamingStats>(k, empty)) {}

StreamingStatsBlock::StreamingStatsBlock(std::vector<StreamingStats> empties) : acc_(std::move(empties)) {
  for (const StreamingStats& a : acc_) {
    if (a.count() != 0) throw std::invalid_argument("StreamingStatsBlock: a prototype holds values");
    if (a.relative_error() != acc_.front().relative_error())
      throw std::invalid_argument("StreamingStatsBlock: prototypes of different relative error");
  }
  lanes_.width = (acc_.size() + kPad - 1) / kPad * kPad;
  for (auto* v : {&lanes_.n, &lanes_.sum, &lanes_.sum_c, &lanes_.mean, &lanes_.m2, &lanes_.min, &lanes_.max})
    v->assign(lanes_.width, 0.0);
  const std::size_t buffered = kRounds * lanes_.width;
  lanes_.x.assign(buffered, 0.0);
  lanes_.use.assign(buffered, 0.0);
  lanes_.bucket.assign(buffered, 0);
  lanes_.exact.assign(buffered, 0.0);
}

void StreamingStatsBlock::add_round() {
  if (acc_.empty()) return;
  const double* x = &lanes_.x[rounds_ * lanes_.width];
  const double* use = &lanes_.use[rounds_ * lanes_.width];
  // An integer OR over the padded row's exponents, so that it vectorises: bit 11 of exponent + 1 is
  // set for infinities and NaN only. A lane not in use may hold an old value: the exact loop decides.
  std::uint64_t exponents = 0;
  for (std::size_t i = 0; i < lanes_.width; ++i)
    exponents |= ((std::bit_cast<std::uint64_t>(x[i]) >> 52) & 0x7ff) + 1;
  if (exponents & 0x800) [[unlikely]] {
    for (std::size_t i = 0; i < acc_.size(); ++i)
      if (use[i] != 0 && !std::isfinite(x[i])) {
        const double v = x[i];
        std::fill_n(&lanes_.use[rounds_ * lanes_.width], lanes_.width, 0.0);  // the round is dropped
        StreamingStats::reject(v);
      }
  }
  if (++rounds_ == kRounds) flush();
}

void StreamingStatsBlock::flush() const {
  if (rounds_ == 0) return;
  detail::add_round_lanes(lanes_, rounds_, acc_.front().inv_log_gamma_, acc_.front().bucket_margin_);
  add_histograms(rounds_);
  std::fill_n(lanes_.use.begin(), rounds_ * lanes_.width, 0.0);
  rounds_ = 0;
}

// StreamingStats::add's histogram step, with the lanes' bucket estimates: accumulator by accumulator,
// each in round order. The common case is inline, with the positive store's place held in locals: a
// positive value at or above the resolution whose estimated bucket that store already holds. Anything
// else (zeros, negative values, estimates near a boundary, a store to grow) takes add_to_histogram.
void StreamingStatsBlock::add_histograms(std::size_t rounds) const {
  const std::size_t w = lanes_.width;
  const double* const xs = lanes_.x.data();
  const double* const use = lanes_.use.data();
  const std::int64_t* const bucket = lanes_.bucket.data();
  const double* const exact = lanes_.exact.data();
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    StreamingStats& a = acc_[i];
    const double zero_below = a.zero_below_;
    StreamingStats::Side& pos = a.pos_;
    std::int64_t offset = pos.offset;
    std::uint64_t held = pos.low.size();
    for (std::size_t r = 0, k = i; r < rounds; ++r, k += w) {
      if (use[k] == 0) continue;
      const double x = xs[k];
      const bool estimated = exact[k] == 0;
      if (estimated && x > 0 && x >= zero_below) {
        const auto j = static_cast<std::uint64_t>(bucket[k] - offset);
        if (j < held) {
          pos.increment(j);
          continue;
        }
      }
      a.add_to_histogram(x, estimated ? &bucket[k] : nullptr);
      offset = pos.offset, held = pos.low.size();
    }
  }
}

StreamingStats StreamingStatsBlock::stats(std::size_t i) const {
  flush();
  StreamingStats s = acc_[i];
  s.n_ = static_cast<std::uint64_t>(lanes_.n[i]);
  s.sum_ = lanes_.sum[i], s.sum_c_ = lanes_.sum_c[i];
  s.w_mean_ = lanes_.mean[i], s.w_m2_ = lanes_.m2[i];
  s.min_ = lanes_.min[i], s.max_ = lanes_.max[i];
  return s;
}

namespace detail {

void add_round_lanes_scalar(StreamingStatsBlock::Lanes& l, std::size_t rounds, double inv_log_gamma,
                            double margin) {
  for (std::size_t r = 0; r < rounds; ++r)
    for (std::size_t i = 0; i < l.width; ++i) {
      const std::size_t k = r * l.width + i;
      if (l.use[k] == 0) continue;
      const double x = l.x[k];
      l.n[i] += 1.0;
      add_moments(x, l.n[i], l.sum[i], l.sum_c[i], l.mean[i], l.m2[i], l.min[i], l.max[i]);
      bool exact = false;
      l.bucket[k] = bucket_estimate(std::abs(x), inv_log_gamma, margin, exact);
      l.exact[k] = exact ? 1.0 : 0.0;
    }
}

}  // namespace detail

}  // namespace mtp::sim
