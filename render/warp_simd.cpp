// warp_simd.cpp: the SIMD path of warp_kernels.h, compiled by Google Highway once per x86 target from
// this one source and chosen at run time (HWY_DYNAMIC_DISPATCH). A vector of consecutive output pixels
// (8 on AVX2, 16 on AVX-512) repeats the scalar kernels' float operations in their order; the fetch
// clamps the four texel addresses into the image, gathers them, replaces texels outside by the border
// (black policy) by mask, and blends in 16-bit lanes with the scalar kernel's 8-bit weights and rounding,
// so the image is the scalar path's bit for bit. Targets below AVX2 take the scalar kernels.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/warp_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstring>
#include <limits>

#include "render/warp_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace mtp::render::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using D16 = hn::Repartition<std::uint16_t, DU>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using V16 = hn::Vec<D16>;

// (a·(256 − w) + b·w + 128) >> 8 in 16-bit lanes (bilinear.h's lerp_lanes).
HWY_INLINE V16 Lerp(V16 a, V16 b, V16 w) {
  const D16 d16;
  const V16 inv = hn::Sub(hn::Set(d16, std::uint16_t{kWeightOne}), w);
  return hn::ShiftRight<kWeightBits>(
      hn::Add(hn::Add(hn::Mul(a, inv), hn::Mul(b, w)), hn::Set(d16, std::uint16_t{0x80})));
}

// bilinear.h's fetch_bilinear in lanes.
HWY_INLINE VU Fetch(const KernelSource& src, VF x, VF y) {
  const DF df;
  const DI di;
  const DU du;
  const D16 d16;
  const VF lo = hn::Set(df, -2.0f);
  VF u = hn::Sub(x, hn::Set(df, 0.5f)), v = hn::Sub(y, hn::Set(df, 0.5f));
  u = hn::IfThenElse(hn::Gt(u, lo), hn::Min(u, hn::Set(df, static_cast<float>(src.width) + 1.0f)), lo);
  v = hn::IfThenElse(hn::Gt(v, lo), hn::Min(v, hn::Set(df, static_cast<float>(src.height) + 1.0f)), lo);
  const VF one = hn::Set(df, static_cast<float>(kWeightOne)), two = hn::Set(df, 2.0f);
  const VI ui = hn::ConvertTo(di, hn::Mul(hn::Add(u, two), one));
  const VI vi = hn::ConvertTo(di, hn::Mul(hn::Add(v, two), one));
  const VI x0 = hn::Sub(hn::ShiftRight<kWeightBits>(ui), hn::Set(di, 2));
  const VI y0 = hn::Sub(hn::ShiftRight<kWeightBits>(vi), hn::Set(di, 2));
  const VI x1 = hn::Add(x0, hn::Set(di, 1)), y1 = hn::Add(y0, hn::Set(di, 1));
  const VI zero = hn::Zero(di), xmax = hn::Set(di, src.width - 1), ymax = hn::Set(di, src.height - 1);
  const VI xa = hn::Min(hn::Max(x0, zero), xmax), xb = hn::Min(hn::Max(x1, zero), xmax);
  const VI ya = hn::Min(hn::Max(y0, zero), ymax), yb = hn::Min(hn::Max(y1, zero), ymax);
  const VI width = hn::Set(di, src.width);
  const VI row_a = hn::Mul(ya, width), row_b = hn::Mul(yb, width);
  const auto* base = reinterpret_cast<const std::int32_t*>(src.pixels);
  VU t00 = hn::BitCast(du, hn::GatherIndex(di, base, hn::Add(row_a, xa)));
  VU t10 = hn::BitCast(du, hn::GatherIndex(di, base, hn::Add(row_a, xb)));
  VU t01 = hn::BitCast(du, hn::GatherIndex(di, base, hn::Add(row_b, xa)));
  VU t11 = hn::BitCast(du, hn::GatherIndex(di, base, hn::Add(row_b, xb)));
  if (src.black) {
    const VU black = hn::Set(du, kBorderBlack);
    const auto in_x0 = hn::RebindMask(du, hn::Eq(xa, x0)), in_x1 = hn::RebindMask(du, hn::Eq(xb, x1));
    const auto in_y0 = hn::RebindMask(du, hn::Eq(ya, y0)), in_y1 = hn::RebindMask(du, hn::Eq(yb, y1));
    t00 = hn::IfThenElse(hn::And(in_x0, in_y0), t00, black);
    t10 = hn::IfThenElse(hn::And(in_x1, in_y0), t10, black);
    t01 = hn::IfThenElse(hn::And(in_x0, in_y1), t01, black);
    t11 = hn::IfThenElse(hn::And(in_x1, in_y1), t11, black);
  }
  // Weights in both 16-bit halves of each lane.
  const VU wxu = hn::BitCast(du, hn::And(ui, hn::Set(di, kWeightOne - 1)));
  const VU wyu = hn::BitCast(du, hn::And(vi, hn::Set(di, kWeightOne - 1)));
  const V16 wx = hn::BitCast(d16, hn::Or(wxu, hn::ShiftLeft<16>(wxu)));
  const V16 wy = hn::BitCast(d16, hn::Or(wyu, hn::ShiftLeft<16>(wyu)));
  const VU mask = hn::Set(du, 0x00ff00ffu);
  const auto rb = [&](VU t) { return hn::BitCast(d16, hn::And(t, mask)); };                     // R, B
  const auto ga = [&](VU t) { return hn::BitCast(d16, hn::And(hn::ShiftRight<8>(t), mask)); };  // G, A
  const V16 out_rb = Lerp(Lerp(rb(t00), rb(t10), wx), Lerp(rb(t01), rb(t11), wx), wy);
  const V16 out_ga = Lerp(Lerp(ga(t00), ga(t10), wx), Lerp(ga(t01), ga(t11), wx), wy);
  return hn::Or(hn::BitCast(du, out_rb), hn::ShiftLeft<8>(hn::BitCast(du, out_ga)));
}

HWY_INLINE VF ReciprocalInFront(VF z) {
  const DF df;
  return hn::IfThenElse(hn::Gt(z, hn::Set(df, kMinHomogeneousZ)), hn::Div(hn::Set(df, 1.0f), z),
                        hn::Set(df, std::numeric_limits<float>::quiet_NaN()));
}

HWY_INLINE VF LensScale(const LensRow& row, std::size_t k, VF r2) {
  const DF df;
  const VF inner = hn::Add(hn::Set(df, row.c2[k]), hn::Mul(r2, hn::Set(df, row.c3[k])));
  return hn::Add(hn::Set(df, 1.0f), hn::Mul(r2, hn::Add(hn::Set(df, row.c1[k]), hn::Mul(r2, inner))));
}

// Runs `pixel(fx)` (fx: the lanes' column indices as floats) over n pixels, storing whole vectors and
// the last part through a buffer.
template <class Pixel>
HWY_INLINE void ForRow(std::uint32_t* out, int n, const Pixel& pixel) {
  const DF df;
  const DU du;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VF iota = hn::Iota(df, 0.0f);
  int x = 0;
  for (; x + lanes <= n; x += lanes)
    hn::StoreU(pixel(hn::Add(hn::Set(df, static_cast<float>(x)), iota)), du, out + x);
  if (x < n) {
    HWY_ALIGN std::uint32_t buffer[hn::MaxLanes(du)];
    hn::Store(pixel(hn::Add(hn::Set(df, static_cast<float>(x)), iota)), du, buffer);
    std::memcpy(out + x, buffer, sizeof(std::uint32_t) * static_cast<std::size_t>(n - x));
  }
}

void WarpRowSimd(const KernelSource& src, const WarpRow& row, std::uint32_t* out, int n) {
  const DF df;
  ForRow(out, n, [&](VF fx) {
    const VF sx = hn::Add(hn::Set(df, row.sx0), hn::Mul(fx, hn::Set(df, row.h00)));
    const VF sy = hn::Add(hn::Set(df, row.sy0), hn::Mul(fx, hn::Set(df, row.h10)));
    const VF sz = hn::Add(hn::Set(df, row.sz0), hn::Mul(fx, hn::Set(df, row.h20)));
    const VF w = ReciprocalInFront(sz);
    return Fetch(src, hn::Mul(sx, w), hn::Mul(sy, w));
  });
}

void DistortionRowSimd(const KernelSource& src, const LensRow& row, std::uint32_t* out, int n) {
  const DF df;
  const DU du;
  const float dy2 = row.dy * row.dy;
  ForRow(out, n, [&](VF fx) {
    const VF dx = hn::Add(hn::Set(df, row.dx0), fx);
    const VF r2 = hn::Add(hn::Mul(dx, dx), hn::Set(df, dy2));
    VU texel = hn::Set(du, 0xff000000u);
    for (std::size_t k = 0; k < 3; ++k) {
      const VF s = LensScale(row, k, r2);
      const VU t = Fetch(src, hn::Add(hn::Set(df, row.cx), hn::Mul(dx, s)),
                         hn::Add(hn::Set(df, row.cy), hn::Mul(hn::Set(df, row.dy), s)));
      texel = hn::Or(texel, hn::And(t, hn::Set(du, 0xffu << (8 * k))));
    }
    return texel;
  });
}

void FusedRowSimd(const KernelSource& src, const FusedRow& row, std::uint32_t* out, int n) {
  const DF df;
  const DU du;
  const LensRow& lens = row.lens;
  const float dy2 = lens.dy * lens.dy;
  ForRow(out, n, [&](VF fx) {
    const VF dx = hn::Add(hn::Set(df, lens.dx0), fx);
    const VF r2 = hn::Add(hn::Mul(dx, dx), hn::Set(df, dy2));
    const VF bx = hn::Add(hn::Set(df, row.bx0), hn::Mul(fx, hn::Set(df, row.h00)));
    const VF by = hn::Add(hn::Set(df, row.by0), hn::Mul(fx, hn::Set(df, row.h10)));
    const VF bz = hn::Add(hn::Set(df, row.bz0), hn::Mul(fx, hn::Set(df, row.h20)));
    VU texel = hn::Set(du, 0xff000000u);
    for (std::size_t k = 0; k < 3; ++k) {
      const VF s = LensScale(lens, k, r2);
      const VF w = ReciprocalInFront(hn::Add(hn::Set(df, row.az), hn::Mul(s, bz)));
      const VU t = Fetch(src, hn::Mul(hn::Add(hn::Set(df, row.ax), hn::Mul(s, bx)), w),
                         hn::Mul(hn::Add(hn::Set(df, row.ay), hn::Mul(s, by)), w));
      texel = hn::Or(texel, hn::And(t, hn::Set(du, 0xffu << (8 * k))));
    }
    return texel;
  });
}

#endif

const char* TargetName() {
  return hwy::TargetName(HWY_TARGET);
}

#if !(HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2)

void WarpRowSimd(const KernelSource& src, const WarpRow& row, std::uint32_t* out, int n) {
  warp_row_scalar(src, row, out, n);
}
void DistortionRowSimd(const KernelSource& src, const LensRow& row, std::uint32_t* out, int n) {
  distortion_row_scalar(src, row, out, n);
}
void FusedRowSimd(const KernelSource& src, const FusedRow& row, std::uint32_t* out, int n) {
  fused_row_scalar(src, row, out, n);
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace mtp::render::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mtp::render::detail {

HWY_EXPORT(WarpRowSimd);
HWY_EXPORT(DistortionRowSimd);
HWY_EXPORT(FusedRowSimd);
HWY_EXPORT(TargetName);

void warp_row_simd(const KernelSource& src, const WarpRow& row, std::uint32_t* out, int n) {
  HWY_DYNAMIC_DISPATCH(WarpRowSimd)(src, row, out, n);
}
void distortion_row_simd(const KernelSource& src, const LensRow& row, std::uint32_t* out, int n) {
  HWY_DYNAMIC_DISPATCH(DistortionRowSimd)(src, row, out, n);
}
void fused_row_simd(const KernelSource& src, const FusedRow& row, std::uint32_t* out, int n) {
  HWY_DYNAMIC_DISPATCH(FusedRowSimd)(src, row, out, n);
}

const char* simd_target_name() {
  return HWY_DYNAMIC_DISPATCH(TargetName)();
}

}  // namespace mtp::render::detail
#endif
