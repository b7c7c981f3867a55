// streaming_stats_block_simd.cpp: the SIMD path of streaming_stats_block.h, compiled by Google Highway
// once per x86 target from this one source and chosen at run time (HWY_DYNAMIC_DISPATCH). Each lane
// repeats add_round_lanes_scalar's double operations in their order (no FMA: built with
// -ffp-contract=off), selecting by mask where the scalar code branches, so the moments and bucket
// estimates are the scalar loop's bit for bit. The lanes are padded to a multiple of 8, so there is
// no remainder; targets below AVX2 take the scalar loop.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/metrics/streaming_stats_block_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "sim/metrics/streaming_stats_block.h"

HWY_BEFORE_NAMESPACE();
namespace mtp::sim::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2

void AddRoundSimd(StreamingStatsBlock::Lanes& l, std::size_t rounds, double inv_log_gamma, double margin) {
  using D = hn::ScalableTag<double>;
  using DI = hn::RebindToSigned<D>;
  using DU = hn::RebindToUnsigned<D>;
  const D d;
  const DI di;
  const DU du;
  using V = hn::Vec<D>;
  using VI = hn::Vec<DI>;
  using VU = hn::Vec<DU>;
  const std::size_t lanes = hn::Lanes(d);
  const V one = hn::Set(d, 1.0), zero = hn::Zero(d), half = hn::Set(d, -0.5), third = hn::Set(d, 1.0 / 3);
  const V ln2 = hn::Set(d, kLn2), inv = hn::Set(d, inv_log_gamma), lo = hn::Set(d, margin),
          hi = hn::Set(d, 1.0 - margin);
  const VU mantissa = hn::Set(du, 0x000fffffffffffffULL), exponent_one = hn::Set(du, 0x3ff0000000000000ULL);
  const VU table_mask = hn::Set(du, (1u << kLogTableBits) - 1);
  const VI bias = hn::Set(di, 1023), max_biased = hn::Set(di, 0x7ff), zero_i = hn::Zero(di);
  const double* table = &kLogTable.e[0].log_c;  // (log_c, inv_c) pairs
  // Round after round, so that each accumulator's values go in order; the vectors of one round are
  // independent, and consecutive rounds overlap in the pipeline.
  for (std::size_t round = 0; round < rounds; ++round)
    for (std::size_t i = 0; i + lanes <= l.width; i += lanes) {
      const std::size_t at = round * l.width + i;  // this round's values of lanes [i, i + lanes)
      const V use = hn::LoadU(d, &l.use[at]);
      const auto on = hn::Gt(use, zero);
      if (hn::AllFalse(d, on)) continue;
      const V x = hn::LoadU(d, &l.x[at]);
      const V n = hn::Add(hn::LoadU(d, &l.n[i]), one);
      // Neumaier.
      const V sum = hn::LoadU(d, &l.sum[i]);
      const V t = hn::Add(sum, x);
      const V comp = hn::IfThenElse(hn::Ge(hn::Abs(sum), hn::Abs(x)), hn::Add(hn::Sub(sum, t), x),
                                    hn::Add(hn::Sub(x, t), sum));
      const V sum_c = hn::LoadU(d, &l.sum_c[i]);
      hn::StoreU(hn::IfThenElse(on, hn::Add(sum_c, comp), sum_c), d, &l.sum_c[i]);
      hn::StoreU(hn::IfThenElse(on, t, sum), d, &l.sum[i]);
      // Welford (lanes not in use may divide by zero: their results are discarded).
      const V mean = hn::LoadU(d, &l.mean[i]), m2 = hn::LoadU(d, &l.m2[i]);
      const V dx = hn::Sub(x, mean);
      const V mean1 = hn::Add(mean, hn::Div(dx, n));
      const V m21 = hn::Add(m2, hn::Mul(dx, hn::Sub(x, mean1)));
      hn::StoreU(hn::IfThenElse(on, mean1, mean), d, &l.mean[i]);
      hn::StoreU(hn::IfThenElse(on, m21, m2), d, &l.m2[i]);
      // min and max as std::min / std::max order them ((x < min) ? x : min, (max < x) ? x : max).
      const V mn = hn::LoadU(d, &l.min[i]), mx = hn::LoadU(d, &l.max[i]);
      const auto first = hn::Eq(n, one);
      const V mn1 = hn::IfThenElse(hn::Or(first, hn::Lt(x, mn)), x, mn);
      const V mx1 = hn::IfThenElse(hn::Or(first, hn::Lt(mx, x)), x, mx);
      hn::StoreU(hn::IfThenElse(on, mn1, mn), d, &l.min[i]);
      hn::StoreU(hn::IfThenElse(on, mx1, mx), d, &l.max[i]);
      hn::StoreU(hn::IfThenElse(on, n, hn::LoadU(d, &l.n[i])), d, &l.n[i]);
      // The bucket estimate (detail::bucket_estimate).
      const VU bits = hn::BitCast(du, hn::Abs(x));
      const VI biased = hn::BitCast(di, hn::ShiftRight<52>(bits));
      const VI j2 =
          hn::BitCast(di, hn::ShiftLeft<1>(hn::And(hn::ShiftRight<52 - kLogTableBits>(bits), table_mask)));
      const V f = hn::BitCast(d, hn::Or(hn::And(bits, mantissa), exponent_one));
      const V log_c = hn::GatherIndex(d, table, j2);
      const V inv_c = hn::GatherIndex(d, table, hn::Add(j2, hn::Set(di, 1)));
      const V r = hn::Sub(hn::Mul(f, inv_c), one);
      const V log1p_r = hn::Mul(r, hn::Add(one, hn::Mul(r, hn::Add(half, hn::Mul(r, third)))));
      const V e = hn::ConvertTo(d, hn::Sub(biased, bias));
      const V y = hn::Mul(hn::Add(hn::Add(hn::Mul(e, ln2), log_c), log1p_r), inv);
      const V fl = hn::Floor(y);
      const V frac = hn::Sub(y, fl);
      const auto special = hn::RebindMask(d, hn::Or(hn::Eq(biased, zero_i), hn::Eq(biased, max_biased)));
      const auto exact = hn::Or(special, hn::Or(hn::Lt(frac, lo), hn::Gt(frac, hi)));
      hn::StoreU(hn::Add(hn::ConvertTo(di, fl), hn::Set(di, 1)), di, &l.bucket[at]);
      hn::StoreU(hn::IfThenElseZero(exact, one), d, &l.exact[at]);
    }
}

#else

void AddRoundSimd(StreamingStatsBlock::Lanes& l, std::size_t rounds, double inv_log_gamma, double margin) {
  add_round_lanes_scalar(l, rounds, inv_log_gamma, margin);
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace mtp::sim::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mtp::sim::detail {

HWY_EXPORT(AddRoundSimd);

void add_round_lanes(StreamingStatsBlock::Lanes& l, std::size_t rounds, double inv_log_gamma, double margin) {
  HWY_DYNAMIC_DISPATCH(AddRoundSimd)(l, rounds, inv_log_gamma, margin);
}

}  // namespace mtp::sim::detail
#endif
