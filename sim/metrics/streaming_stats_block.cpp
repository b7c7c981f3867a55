#include "sim/metrics/streaming_stats_block.h"

#include <algorithm>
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
  const std::size_t padded = (acc_.size() + kPad - 1) / kPad * kPad;
  for (auto* v : {&lanes_.x, &lanes_.use, &lanes_.n, &lanes_.sum, &lanes_.sum_c, &lanes_.mean, &lanes_.m2,
                  &lanes_.min, &lanes_.max})
    v->assign(padded, 0.0);
  lanes_.bucket.assign(padded, 0);
  lanes_.exact.assign(padded, 0);
}

void StreamingStatsBlock::add_round() {
  if (acc_.empty()) return;
  for (std::size_t i = 0; i < acc_.size(); ++i)
    if (lanes_.use[i] != 0 && !std::isfinite(lanes_.x[i])) StreamingStats::reject(lanes_.x[i]);
  detail::add_round_lanes(lanes_, acc_.front().inv_log_gamma_, acc_.front().bucket_margin_);
  add_histograms();
  std::fill(lanes_.use.begin(), lanes_.use.end(), 0.0);
}

// StreamingStats::add's histogram step, with the lanes' bucket estimates.
void StreamingStatsBlock::add_histograms() {
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    if (lanes_.use[i] == 0) continue;
    acc_[i].add_to_histogram(lanes_.x[i], lanes_.exact[i] ? nullptr : &lanes_.bucket[i]);
  }
}

StreamingStats StreamingStatsBlock::stats(std::size_t i) const {
  StreamingStats s = acc_[i];
  s.n_ = static_cast<std::uint64_t>(lanes_.n[i]);
  s.sum_ = lanes_.sum[i], s.sum_c_ = lanes_.sum_c[i];
  s.w_mean_ = lanes_.mean[i], s.w_m2_ = lanes_.m2[i];
  s.min_ = lanes_.min[i], s.max_ = lanes_.max[i];
  return s;
}

namespace detail {

void add_round_lanes_scalar(StreamingStatsBlock::Lanes& l, double inv_log_gamma, double margin) {
  for (std::size_t i = 0; i < l.x.size(); ++i) {
    if (l.use[i] == 0) continue;
    const double x = l.x[i];
    l.n[i] += 1.0;
    add_moments(x, l.n[i], l.sum[i], l.sum_c[i], l.mean[i], l.m2[i], l.min[i], l.max[i]);
    bool exact = false;
    l.bucket[i] = bucket_estimate(std::abs(x), inv_log_gamma, margin, exact);
    l.exact[i] = exact;
  }
}

}  // namespace detail

}  // namespace mtp::sim
