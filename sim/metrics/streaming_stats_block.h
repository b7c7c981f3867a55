// streaming_stats_block.h: many streaming accumulators side by side, each fed at most one value per
// round, equal bit for bit to as many StreamingStats fed the same values.
//
// Models: the statistics a run keeps per measured line (error and latency, a value each per refresh)
// and per displayed frame (error, latency and its spans). Their updates are independent across
// accumulators, so the moments are kept in structure-of-arrays form and updated several accumulators
// per vector (Google Highway, the CPU's widest target chosen at run time, as error_batch.h): each lane
// repeats StreamingStats::add's double operations in its order, without FMA (Neumaier's sum, Welford's
// update, min and max, the bucket's logarithm estimate and its boundary test); the histogram counts,
// one increment per value, stay scalar, in each accumulator's own StreamingStats. Ignores: values
// that are not finite (add_round throws before changing anything, as StreamingStats::add does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/metrics/streaming_stats.h"

namespace mtp::sim {

class StreamingStatsBlock {
 public:
  // k accumulators, each a copy of `empty` (its accuracy and resolution; it must hold no value).
  StreamingStatsBlock(std::size_t k, const StreamingStats& empty);
  // One accumulator per prototype: empty, all of one relative error (their resolutions may differ).
  explicit StreamingStatsBlock(std::vector<StreamingStats> empties);
  std::size_t size() const { return acc_.size(); }

  // This round's value for accumulator i (a later put replaces it).
  void put(std::size_t i, double x) {
    lanes_.x[i] = x;
    lanes_.use[i] = 1.0;
  }
  // Adds every value put this round to its accumulator; the next round starts empty. Throws
  // std::invalid_argument, changing nothing, if a value is NaN or infinite.
  void add_round();
  // Accumulator i as a StreamingStats (its summary, quantiles, merging).
  StreamingStats stats(std::size_t i) const;

  // The padded structure of arrays the kernels work on (lanes up to the padded size are unused).
  struct Lanes {
    std::vector<double> x, use, n, sum, sum_c, mean, m2, min, max;
    std::vector<std::int64_t> bucket;  // out: ceil of the logarithm estimate
    std::vector<std::uint8_t> exact;   // out: 1 where the estimate is too near a boundary (std::log)
  };

 private:
  void add_histograms();

  std::vector<StreamingStats> acc_;  // the histograms and zero counts (moments live in the lanes)
  Lanes lanes_;
};

namespace detail {
// The moments and bucket estimates of every lane in use (`inv_log_gamma`, `margin`: the accumulators'
// StreamingStats constants). SIMD where the CPU has AVX2 or better, else the scalar loop.
void add_round_lanes(StreamingStatsBlock::Lanes& l, double inv_log_gamma, double margin);
void add_round_lanes_scalar(StreamingStatsBlock::Lanes& l, double inv_log_gamma, double margin);
}  // namespace detail

}  // namespace mtp::sim
