// angle_addition_simd.cpp: the SIMD path of angle_addition.h, compiled by Google Highway once per x86
// target from this one source and chosen at run time (HWY_DYNAMIC_DISPATCH). Each lane repeats the
// scalar loop's double operations in their order (no FMA: this file is built with -ffp-contract=off),
// so the results are the scalar loop's bit for bit. Targets below AVX2, and the times past the last
// full vector, take the scalar loop.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tracking/angle_addition_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "tracking/angle_addition.h"

HWY_BEFORE_NAMESPACE();
namespace mtp::tracking::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2

template <int N>
std::size_t AddLanes(const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0, double c0,
                     double* sh, double* ch) {
  using S = SinCosSeries<N>;
  using D = hn::ScalableTag<double>;
  using DI = hn::RebindToSigned<D>;
  const D d;
  const DI di;
  using V = hn::Vec<D>;
  const std::size_t lanes = hn::Lanes(d);
  const V ns = hn::Set(d, 1e-9), hs = hn::Set(d, half_speed), vs0 = hn::Set(d, s0), vc0 = hn::Set(d, c0),
          one = hn::Set(d, 1.0);
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const V x = hn::Mul(hs, hn::Mul(hn::ConvertTo(d, hn::LoadU(di, dt_ns + i)), ns));
    const V x2 = hn::Mul(x, x);
    V ps = hn::Set(d, S::sin[N - 1]), pc = hn::Set(d, S::cos[N]);
    for (int k = N - 2; k >= 0; --k) ps = hn::Add(hn::Set(d, S::sin[k]), hn::Mul(x2, ps));
    for (int k = N - 1; k >= 0; --k) pc = hn::Add(hn::Set(d, S::cos[k]), hn::Mul(x2, pc));
    const V s = hn::Add(x, hn::Mul(hn::Mul(x, x2), ps));
    const V c = hn::Add(one, hn::Mul(x2, pc));
    hn::StoreU(hn::Add(hn::Mul(vs0, c), hn::Mul(vc0, s)), d, sh + i);
    hn::StoreU(hn::Sub(hn::Mul(vc0, c), hn::Mul(vs0, s)), d, ch + i);
  }
  return i;
}

void AddHalfAnglesSimd(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                       double c0, double* sh, double* ch) {
  std::size_t done = 0;
  if (terms == kTinyTerms)
    done = AddLanes<kTinyTerms>(dt_ns, n, half_speed, s0, c0, sh, ch);
  else if (terms == kSmallTerms)
    done = AddLanes<kSmallTerms>(dt_ns, n, half_speed, s0, c0, sh, ch);
  add_half_angles_scalar(terms, dt_ns + done, n - done, half_speed, s0, c0, sh + done, ch + done);
}

#else

void AddHalfAnglesSimd(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                       double c0, double* sh, double* ch) {
  add_half_angles_scalar(terms, dt_ns, n, half_speed, s0, c0, sh, ch);
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace mtp::tracking::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mtp::tracking::detail {

HWY_EXPORT(AddHalfAnglesSimd);

void add_half_angles(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                     double c0, double* sh, double* ch) {
  HWY_DYNAMIC_DISPATCH(AddHalfAnglesSimd)(terms, dt_ns, n, half_speed, s0, c0, sh, ch);
}

}  // namespace mtp::tracking::detail
#endif
