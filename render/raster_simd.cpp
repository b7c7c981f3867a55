// raster_simd.cpp: the SIMD path of raster_tile.h, compiled by Google Highway once per x86 target from
// this one source and chosen at run time (HWY_DYNAMIC_DISPATCH). A 4×2 pixel quad fills 8 float lanes;
// targets with fewer lanes return false and the caller takes the scalar path. Edge values are the
// scalar path's int64 values, held in int32 lanes where a triangle's values over the quads it touches
// fit (checked per triangle and tile), else in double lanes (exact below 2^53: a triangle hundreds of
// pixels wide, or reaching into the guard band), so coverage is bit-exact; barycentrics, depth and
// shading repeat the scalar path's float operations in its order.
// Textures are sampled in lanes (gathers) where a quad's lanes share their two mip levels and the
// levels are powers of two; other quads sample lane by lane with the scalar code. The level of detail is
// per 2×2 quad, from lane differences (Shader::quad_lod).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/raster_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "render/raster_tile.h"

HWY_BEFORE_NAMESPACE();
namespace mtp::render::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2

constexpr int kQuadWidth = 4, kQuadHeight = 2, kLanes = kQuadWidth * kQuadHeight;
constexpr float kShininessBySquaring = 32.0f;  // shading.cpp's power(): x^32 by five squarings

using DF = hn::FixedTag<float, kLanes>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using DF4 = hn::Half<DF>;
using DU4 = hn::Half<DU>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

struct V3 {
  VF x, y, z;
};

HWY_INLINE VF dot(const V3& a, const V3& b) {
  return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}
// glm::normalize: v · (1 / sqrt(dot(v, v))).
HWY_INLINE V3 normalize(const V3& v) {
  const DF d;
  const VF inv = hn::Div(hn::Set(d, 1.0f), hn::Sqrt(dot(v, v)));
  return {hn::Mul(v.x, inv), hn::Mul(v.y, inv), hn::Mul(v.z, inv)};
}
HWY_INLINE V3 splat(const glm::vec3& v) {
  const DF d;
  return {hn::Set(d, v.x), hn::Set(d, v.y), hn::Set(d, v.z)};
}
// (q0·a + q1·b + q2·c) per component, as glm evaluates it.
HWY_INLINE V3 combine(VF q0, VF q1, VF q2, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const DF d;
  const auto one = [&](float x, float y, float z) {
    return hn::Add(hn::Add(hn::Mul(q0, hn::Set(d, x)), hn::Mul(q1, hn::Set(d, y))),
                   hn::Mul(q2, hn::Set(d, z)));
  };
  return {one(a.x, b.x, c.x), one(a.y, b.y, c.y), one(a.z, b.z, c.z)};
}

HWY_INLINE VF power(VF x, float e) {
  if (e == kShininessBySquaring) {
    VF r = hn::Mul(x, x);
    r = hn::Mul(r, r);
    r = hn::Mul(r, r);
    r = hn::Mul(r, r);
    return hn::Mul(r, r);
  }
  const DF d;
  HWY_ALIGN float lanes[kLanes];
  hn::Store(x, d, lanes);
  for (float& v : lanes) v = std::pow(v, e);
  return hn::Load(d, lanes);
}

// shading.cpp's add_light, where ndl > 0.
HWY_INLINE void add_light(const Material& m, const V3& n, const V3& v, const V3& to_light,
                          const glm::vec3& intensity, const V3& dt, V3& out) {
  const DF d;
  const VF ndl = dot(n, to_light);
  const MF lit = hn::Gt(ndl, hn::Zero(d));
  const V3 I = splat(intensity);
  out.x = hn::IfThenElse(lit, hn::Add(out.x, hn::Mul(hn::Mul(dt.x, I.x), ndl)), out.x);
  out.y = hn::IfThenElse(lit, hn::Add(out.y, hn::Mul(hn::Mul(dt.y, I.y), ndl)), out.y);
  out.z = hn::IfThenElse(lit, hn::Add(out.z, hn::Mul(hn::Mul(dt.z, I.z), ndl)), out.z);
  if (m.specular == glm::vec3(0.0f)) return;
  const V3 b = normalize({hn::Add(to_light.x, v.x), hn::Add(to_light.y, v.y), hn::Add(to_light.z, v.z)});
  const VF p = power(hn::Max(dot(n, b), hn::Zero(d)), m.shininess);
  const V3 s = splat(m.specular);
  out.x = hn::IfThenElse(lit, hn::Add(out.x, hn::Mul(hn::Mul(s.x, I.x), p)), out.x);
  out.y = hn::IfThenElse(lit, hn::Add(out.y, hn::Mul(hn::Mul(s.y, I.y), p)), out.y);
  out.z = hn::IfThenElse(lit, hn::Add(out.z, hn::Mul(hn::Mul(s.z, I.z), p)), out.z);
}

// Texture::bilinear of one level at (u, v) in all lanes, RGB; false where a coordinate is beyond the
// range the integer wrap handles (the caller then samples lane by lane).
HWY_INLINE bool bilinear(const MipLevel& lv, VF u, VF v, V3& out) {
  const DF d;
  const DI di;
  constexpr float kIntRange = 1073741824.0f;  // 2^30: floor(x) converts to int32 exactly
  const VF x = hn::Sub(hn::Mul(u, hn::Set(d, float(lv.width))), hn::Set(d, 0.5f));
  const VF y = hn::Sub(hn::Mul(v, hn::Set(d, float(lv.height))), hn::Set(d, 0.5f));
  const VF fx = hn::Floor(x), fy = hn::Floor(y);
  if (!hn::AllTrue(
          d, hn::And(hn::Lt(hn::Abs(fx), hn::Set(d, kIntRange)), hn::Lt(hn::Abs(fy), hn::Set(d, kIntRange)))))
    return false;
  const VF ax = hn::Sub(x, fx), ay = hn::Sub(y, fy);
  // wrap(fmod(f, n), n) = f mod n in [0, n): for a power of two n, the low bits of f.
  const VI wmask = hn::Set(di, lv.width - 1), hmask = hn::Set(di, lv.height - 1);
  const VI ix = hn::And(hn::ConvertTo(di, fx), wmask), iy = hn::And(hn::ConvertTo(di, fy), hmask);
  const VI ix1 = hn::And(hn::Add(ix, hn::Set(di, 1)), wmask),
           iy1 = hn::And(hn::Add(iy, hn::Set(di, 1)), hmask);
  const VI row0 = hn::Mul(iy, hn::Set(di, lv.width)), row1 = hn::Mul(iy1, hn::Set(di, lv.width));
  const auto* texels = reinterpret_cast<const std::int32_t*>(lv.texels.data());
  const VI t00 = hn::GatherIndex(di, texels, hn::Add(row0, ix)),
           t10 = hn::GatherIndex(di, texels, hn::Add(row0, ix1));
  const VI t01 = hn::GatherIndex(di, texels, hn::Add(row1, ix)),
           t11 = hn::GatherIndex(di, texels, hn::Add(row1, ix1));
  const VF one = hn::Set(d, 1.0f), inv255 = hn::Set(d, 1.0f / 255.0f);
  const VF bx = hn::Sub(one, ax), by = hn::Sub(one, ay);
  const VI byte = hn::Set(di, 0xff);
  const auto channel = [&](VI texel, int shift) {
    return hn::Mul(hn::ConvertTo(d, hn::And(hn::ShiftRightSame(texel, shift), byte)), inv255);
  };
  VF c[3];
  for (int k = 0; k < 3; ++k) {
    const VF top = hn::Add(hn::Mul(channel(t00, 8 * k), bx), hn::Mul(channel(t10, 8 * k), ax));
    const VF bottom = hn::Add(hn::Mul(channel(t01, 8 * k), bx), hn::Mul(channel(t11, 8 * k), ax));
    c[k] = hn::Add(hn::Mul(top, by), hn::Mul(bottom, ay));
  }
  out = {c[0], c[1], c[2]};
  return true;
}

HWY_INLINE bool power_of_two(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

// texture.h's lod_log2, lane by lane the same operations.
HWY_INLINE VF lod_log2(VF x) {
  const DF d;
  const DU du;
  const DI di;
  const VU bits = hn::BitCast(du, x);
  const VF exponent = hn::ConvertTo(
      d, hn::Sub(hn::BitCast(di, hn::And(hn::ShiftRight<23>(bits), hn::Set(du, 0xffu))), hn::Set(di, 127)));
  const VF m = hn::BitCast(d, hn::Or(hn::And(bits, hn::Set(du, 0x007fffffu)), hn::Set(du, 0x3f800000u)));
  const VF one = hn::Set(d, 1.0f);
  const VF s = hn::Div(hn::Sub(m, one), hn::Add(m, one)), s2 = hn::Mul(s, s);
  VF p = hn::Add(hn::Mul(hn::Set(d, kLog2Series[3]), s2), hn::Set(d, kLog2Series[2]));
  p = hn::Add(hn::Mul(p, s2), hn::Set(d, kLog2Series[1]));
  p = hn::Add(hn::Mul(p, s2), hn::Set(d, kLog2Series[0]));
  const VF y = hn::Add(exponent, hn::Mul(p, s));
  return hn::IfThenElse(hn::Eq(x, x), y, x);  // NaN stays NaN
}

// Shader::texture_rgb at Shader::quad_lod for the quad's lanes, the same operations lane by lane: uv
// (u, w) and λ of every lane, and the texture's RGB in out, or false (out not computed) where the lanes'
// trilinear levels differ or a level is not a power of two wide and high.
HWY_INLINE bool texture_quad(const Shader& sh, const SetupTriangle& t, VF l0, VF l1, VF l2, V3& out, VF& u,
                             VF& w, VF& lambda) {
  const DF d;
  const Material& m = sh.material;
  const Texture& tex = *m.texture;
  const auto v = sh.varyings(t);
  {
    const VF q0 = hn::Mul(l0, hn::Set(d, t.inv_w[0])), q1 = hn::Mul(l1, hn::Set(d, t.inv_w[1])),
             q2 = hn::Mul(l2, hn::Set(d, t.inv_w[2]));
    const VF s = hn::Div(hn::Set(d, 1.0f), hn::Add(hn::Add(q0, q1), q2));
    const auto one = [&](float a, float b, float c) {
      return hn::Add(hn::Add(hn::Mul(q0, hn::Set(d, a)), hn::Mul(q1, hn::Set(d, b))),
                     hn::Mul(q2, hn::Set(d, c)));
    };
    u = hn::Mul(one(v[0]->uv.x, v[1]->uv.x, v[2]->uv.x), s);
    w = hn::Mul(one(v[0]->uv.y, v[1]->uv.y, v[2]->uv.y), s);
  }
  // The 4×2 quad is two 2×2 quads, lanes {0, 1, 4, 5} and {2, 3, 6, 7}: each lane takes the uv of its
  // 2×2 quad's corner, of the corner's right neighbour and of its upper one, then Texture::lod's ρ.
  HWY_ALIGN static constexpr std::int32_t kCorner[kLanes] = {0, 0, 2, 2, 0, 0, 2, 2};
  HWY_ALIGN static constexpr std::int32_t kRight[kLanes] = {1, 1, 3, 3, 1, 1, 3, 3};
  HWY_ALIGN static constexpr std::int32_t kUp[kLanes] = {4, 4, 6, 6, 4, 4, 6, 6};
  const auto corner = hn::SetTableIndices(d, kCorner);
  const VF uc = hn::TableLookupLanes(u, corner), wc = hn::TableLookupLanes(w, corner);
  const VF ks = hn::Set(d, m.uv_scale.x), kt = hn::Set(d, m.uv_scale.y);
  VF rho[2];
  for (int axis = 0; axis < 2; ++axis) {
    const auto next = hn::SetTableIndices(d, axis == 0 ? kRight : kUp);
    const VF a = hn::Mul(hn::Mul(hn::Sub(hn::TableLookupLanes(u, next), uc), ks),
                         hn::Set(d, float(tex.level(0).width)));
    const VF b = hn::Mul(hn::Mul(hn::Sub(hn::TableLookupLanes(w, next), wc), kt),
                         hn::Set(d, float(tex.level(0).height)));
    rho[axis] = hn::Sqrt(hn::Add(hn::Mul(a, a), hn::Mul(b, b)));
  }
  // std::max(rx, ry) = rx < ry ? ry : rx.
  const VF r = hn::IfThenElse(hn::Lt(rho[0], rho[1]), rho[1], rho[0]);
  // Texture::trilinear's cases as levels (a, b) and weight f, a·(1 - f) + b·f (with f = 0 that is a
  // exactly): !(λ > 0): level 0; λ >= the last level: the last; else floor(λ), floor(λ) + 1.
  lambda = lod_log2(r);
  const VF zero = hn::Zero(d), one = hn::Set(d, 1.0f), last = hn::Set(d, float(tex.level_count() - 1));
  const MF magnified = hn::Not(hn::Gt(lambda, zero));
  const MF smallest = hn::AndNot(magnified, hn::Ge(lambda, last));
  const VF fl = hn::Floor(lambda);
  const VF la_v = hn::IfThenElse(magnified, zero, hn::IfThenElse(smallest, last, fl));
  const VF lb_v = hn::IfThenElse(magnified, hn::Set(d, tex.level_count() > 1 ? 1.0f : 0.0f),
                                 hn::IfThenElse(smallest, last, hn::Add(fl, one)));
  const VF f = hn::IfThenElse(hn::Or(magnified, smallest), zero, hn::Sub(lambda, fl));
  const float a0 = hn::GetLane(la_v), b0 = hn::GetLane(lb_v);
  if (!hn::AllTrue(d, hn::And(hn::Eq(la_v, hn::Set(d, a0)), hn::Eq(lb_v, hn::Set(d, b0))))) return false;
  const int level0 = static_cast<int>(a0), level1 = static_cast<int>(b0);
  const MipLevel& la = tex.level(level0);
  const MipLevel& lb = tex.level(level1);
  if (!power_of_two(la.width) || !power_of_two(la.height) || !power_of_two(lb.width) ||
      !power_of_two(lb.height))
    return false;
  const VF su = hn::Mul(u, ks), sv = hn::Mul(w, kt);
  V3 ca, cb;
  if (!bilinear(la, su, sv, ca) || !bilinear(lb, su, sv, cb)) return false;
  const VF g = hn::Sub(one, f);
  out = {hn::Add(hn::Mul(ca.x, g), hn::Mul(cb.x, f)), hn::Add(hn::Mul(ca.y, g), hn::Mul(cb.y, f)),
         hn::Add(hn::Mul(ca.z, g), hn::Mul(cb.z, f))};
  return true;
}

// The colour of the quad's pixels as RGBA8 words: Shader::operator() then to_rgba8, lane by lane the
// same operations. `want` says which lanes need it (the textured lanes are sampled one by one).
HWY_INLINE VU shade_quad(const Shader& sh, const SetupTriangle& t, VF l0, VF l1, VF l2, MF want) {
  const DF d;
  const DI di;
  const auto v = sh.varyings(t);
  const VF q0 = hn::Mul(l0, hn::Set(d, t.inv_w[0])), q1 = hn::Mul(l1, hn::Set(d, t.inv_w[1])),
           q2 = hn::Mul(l2, hn::Set(d, t.inv_w[2]));
  const VF s = hn::Div(hn::Set(d, 1.0f), hn::Add(hn::Add(q0, q1), q2));
  V3 out;
  if (sh.shading == ShadingFrequency::per_vertex) {
    const V3 c = combine(q0, q1, q2, v[0]->colour, v[1]->colour, v[2]->colour);
    out = {hn::Mul(c.x, s), hn::Mul(c.y, s), hn::Mul(c.z, s)};
  } else {
    const Material& m = sh.material;
    const V3 w = combine(q0, q1, q2, v[0]->world, v[1]->world, v[2]->world);
    const V3 p{hn::Mul(w.x, s), hn::Mul(w.y, s), hn::Mul(w.z, s)};
    const V3 n = normalize(combine(q0, q1, q2, v[0]->normal, v[1]->normal, v[2]->normal));
    V3 tex = splat(glm::vec3(1.0f));
    VF tu, tw, lambda;
    if (m.texture && !texture_quad(sh, t, l0, l1, l2, tex, tu, tw, lambda)) {
      // Lanes sampling different mip levels, or texels beyond int range: one lane at a time.
      HWY_ALIGN float a0[kLanes], a1[kLanes], a2[kLanes], r[kLanes], g[kLanes], b[kLanes];
      hn::Store(tu, d, a0);
      hn::Store(tw, d, a1);
      hn::Store(lambda, d, a2);
      const std::uint64_t bits = [&] {
        HWY_ALIGN std::uint8_t packed[8] = {};
        hn::StoreMaskBits(d, want, packed);
        return std::uint64_t(packed[0]);
      }();
      for (int k = 0; k < kLanes; ++k) {
        glm::vec3 c(1.0f);
        if (bits >> k & 1u) c = sh.texture_rgb(glm::vec2(a0[k], a1[k]), a2[k]);
        r[k] = c.x;
        g[k] = c.y;
        b[k] = c.z;
      }
      tex = {hn::Load(d, r), hn::Load(d, g), hn::Load(d, b)};
    }
    const Lighting& L = sh.lighting;
    const V3 amb = splat(m.ambient), Ia = splat(L.ambient), dif = splat(m.diffuse);
    out = {hn::Mul(hn::Mul(amb.x, tex.x), Ia.x), hn::Mul(hn::Mul(amb.y, tex.y), Ia.y),
           hn::Mul(hn::Mul(amb.z, tex.z), Ia.z)};
    const V3 e = splat(sh.eye);
    const V3 view = normalize({hn::Sub(e.x, p.x), hn::Sub(e.y, p.y), hn::Sub(e.z, p.z)});
    const V3 dt{hn::Mul(dif.x, tex.x), hn::Mul(dif.y, tex.y), hn::Mul(dif.z, tex.z)};
    for (const DirectionalLight& dl : L.directional)
      add_light(m, n, view, splat(dl.to_light), dl.intensity, dt, out);
    for (const PointLight& pl : L.point) {
      const V3 pos = splat(pl.position);
      add_light(m, n, view, normalize({hn::Sub(pos.x, p.x), hn::Sub(pos.y, p.y), hn::Sub(pos.z, p.z)}),
                pl.intensity, dt, out);
    }
    const VF zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    out = {hn::Min(hn::Max(out.x, zero), one), hn::Min(hn::Max(out.y, zero), one),
           hn::Min(hn::Max(out.z, zero), one)};
  }
  // to_rgba8: clamp, · 255 + 0.5, truncated.
  const VF zero = hn::Zero(d), one = hn::Set(d, 1.0f), k255 = hn::Set(d, 255.0f), half = hn::Set(d, 0.5f);
  const auto q = [&](VF c) {
    return hn::BitCast(DU(), hn::ConvertTo(di, hn::Add(hn::Mul(hn::Min(hn::Max(c, zero), one), k255), half)));
  };
  const DU du;
  return hn::Or(hn::Or(q(out.x), hn::ShiftLeft<8>(q(out.y))),
                hn::Or(hn::ShiftLeft<16>(q(out.z)), hn::Set(du, 0xff000000u)));
}

// Whether every edge value of t at the pixel centres (and samples) of [x0, x1] × [y0, y1] is below
// `limit` in magnitude.
bool edges_within(const SetupTriangle& t, int x0, int y0, int x1, int y1, std::int64_t limit) {
  for (std::size_t i = 0; i < 3; ++i) {
    // Sample offsets are within half a pixel of the centre.
    const std::int64_t extra = (std::llabs(t.dx[i]) + std::llabs(t.dy[i])) * (kSubpixelScale / 2);
    for (const int x : {x0, x1})
      for (const int y : {y0, y1}) {
        const std::int64_t e = t.c[i] + x * t.step_x[i] + y * t.step_y[i];
        if (std::llabs(e) + extra >= limit) return false;
      }
  }
  return true;
}
constexpr std::int64_t kInt32Limit = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kDoubleExactLimit = std::int64_t(1) << 53;  // integers a double holds exactly

// A triangle's edge values over a quad, as floats (the scalar path's static_cast<float> of the int64
// value: rounded to nearest once), and which lanes' samples they cover. Two ways, the same values:
// int32 lanes where the triangle's values over the tile fit (Narrow), else double lanes (Wide: the
// int64 values are exact there), each rounded to float once. A rounded value has its integer's sign
// (round to nearest keeps 0 at 0 and a negative integer at or below -1), so e >= 0 is read off it.
template <int Samples>
struct QuadEdges {
  VF e[3];
  MF cover[Samples];
  MF any;
};

template <int Samples>
class NarrowEdges {
 public:
  static constexpr bool kRejectBlocks = false;
  NarrowEdges(const SetupTriangle& t, VI lx, VI ly) : t_(t) {
    const DI di;
    for (std::size_t i = 0; i < 3; ++i) {
      lane_[i] = hn::Add(hn::Mul(lx, hn::Set(di, static_cast<std::int32_t>(t.step_x[i]))),
                         hn::Mul(ly, hn::Set(di, static_cast<std::int32_t>(t.step_y[i]))));
      for (int s = 0; s < Samples; ++s) {
        // As traverse(): offsets in sub-pixel units, exact multiples of 1/8 pixel.
        const auto ox = static_cast<std::int64_t>(sample_offset_x<Samples>(s) * kSubpixelScale);
        const auto oy = static_cast<std::int64_t>(sample_offset_y<Samples>(s) * kSubpixelScale);
        sample_[i][s] = static_cast<std::int32_t>(ox * t.dx[i] + oy * t.dy[i]);
      }
    }
  }
  QuadEdges<Samples> at(int qx, int qy) const {
    const DF d;
    const DI di;
    const VI minus_one = hn::Set(di, -1);
    QuadEdges<Samples> q;
    VI e[3];
    for (std::size_t i = 0; i < 3; ++i) {
      e[i] = hn::Add(hn::Set(di, static_cast<std::int32_t>(t_.c[i] + qx * t_.step_x[i] + qy * t_.step_y[i])),
                     lane_[i]);
      q.e[i] = hn::ConvertTo(d, e[i]);
    }
    if constexpr (Samples == 1) {
      q.cover[0] = hn::RebindMask(d, hn::Gt(hn::Or(hn::Or(e[0], e[1]), e[2]), minus_one));
      q.any = q.cover[0];
    } else {
      q.any = hn::FirstN(d, 0);
      for (int s = 0; s < Samples; ++s) {
        VI es[3];
        for (std::size_t i = 0; i < 3; ++i) es[i] = hn::Add(e[i], hn::Set(di, sample_[i][s]));
        q.cover[s] = hn::RebindMask(d, hn::Gt(hn::Or(hn::Or(es[0], es[1]), es[2]), minus_one));
        q.any = hn::Or(q.any, q.cover[s]);
      }
    }
    return q;
  }

 private:
  const SetupTriangle& t_;
  VI lane_[3];
  std::int32_t sample_[3][Samples];
};

template <int Samples>
class WideEdges {
 public:
  static constexpr bool kRejectBlocks = true;
  using DD = hn::FixedTag<double, kLanes / 2>;  // one row of the quad
  using VD = hn::Vec<DD>;
  explicit WideEdges(const SetupTriangle& t) : t_(t) {
    const DD dd;
    for (std::size_t i = 0; i < 3; ++i) {
      HWY_ALIGN double lo[kQuadWidth], hi[kQuadWidth];
      for (int k = 0; k < kQuadWidth; ++k) {
        lo[k] = static_cast<double>(k * t.step_x[i]);
        hi[k] = static_cast<double>(k * t.step_x[i] + t.step_y[i]);
      }
      row0_[i] = hn::Load(dd, lo);
      row1_[i] = hn::Load(dd, hi);
      for (int s = 0; s < Samples; ++s) {
        const auto ox = static_cast<std::int64_t>(sample_offset_x<Samples>(s) * kSubpixelScale);
        const auto oy = static_cast<std::int64_t>(sample_offset_y<Samples>(s) * kSubpixelScale);
        sample_[i][s] = static_cast<double>(ox * t.dx[i] + oy * t.dy[i]);
      }
    }
  }
  QuadEdges<Samples> at(int qx, int qy) const {
    const DF d;
    const DD dd;
    const hn::Rebind<float, DD> d4;
    const auto to_float = [&](VD lo, VD hi) {
      return hn::Combine(d, hn::DemoteTo(d4, hi), hn::DemoteTo(d4, lo));
    };
    const VF zero = hn::Zero(d);
    QuadEdges<Samples> q;
    VD lo[3], hi[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const VD base = hn::Set(dd, static_cast<double>(t_.c[i] + qx * t_.step_x[i] + qy * t_.step_y[i]));
      lo[i] = hn::Add(base, row0_[i]);
      hi[i] = hn::Add(base, row1_[i]);
      q.e[i] = to_float(lo[i], hi[i]);
    }
    if constexpr (Samples == 1) {
      q.cover[0] = hn::And(hn::And(hn::Ge(q.e[0], zero), hn::Ge(q.e[1], zero)), hn::Ge(q.e[2], zero));
      q.any = q.cover[0];
    } else {
      q.any = hn::FirstN(d, 0);
      for (int s = 0; s < Samples; ++s) {
        MF c = hn::Not(hn::FirstN(d, 0));
        for (std::size_t i = 0; i < 3; ++i) {
          const VD o = hn::Set(dd, sample_[i][s]);
          c = hn::And(c, hn::Ge(to_float(hn::Add(lo[i], o), hn::Add(hi[i], o)), zero));
        }
        q.cover[s] = c;
        q.any = hn::Or(q.any, c);
      }
    }
    return q;
  }

 private:
  const SetupTriangle& t_;
  VD row0_[3], row1_[3];
  double sample_[3][Samples];
};

// One triangle over the quads of one tile: per kDepthBlockSize² block, trivial rejection by the edges
// (rect_outside) and by the hierarchical depth, then per 4×2 quad coverage, early depth, shading and
// writes. [x0, x1] × [y0, y1] is the triangle's part of the tile, (qx0, qy0) its first quad.
template <int Samples, class Edges, class Scalar>
void draw_quads(const TileArgs& a, const SetupTriangle& t, const Edges& edges, int qx0, int qy0, int x0,
                int y0, int x1, int y1, const Scalar& scalar, TileBlocks& blocks, TileCounts& counts) {
  const DF d;
  const DU du;
  const DF4 d4;
  const DU4 du4;
  Framebuffer& fb = a.fb;
  const float near = nearest_depth(t);
  const DepthPlane dp = depth_plane(t);
  const VF inv_area2 = hn::Set(d, t.inv_area2);
  const VF z0 = hn::Set(d, t.z[0]), z1 = hn::Set(d, t.z[1]), z2 = hn::Set(d, t.z[2]);
  // Blocks aligned to the tile (whose sides are multiples of the block's, which are of the quad's). A
  // triangle on int32 lanes is small: its quads' coverage costs less than rejecting its blocks, so its
  // one block is the tile.
  constexpr int kStep = Edges::kRejectBlocks ? kDepthBlockSize : kTileSize;
  const int bx_first = a.tx0 + ((x0 - a.tx0) & ~(kStep - 1));
  const int by_first = a.ty0 + ((y0 - a.ty0) & ~(kStep - 1));
  for (int by = by_first; by <= y1; by += kStep)
    for (int bx = bx_first; bx <= x1; bx += kStep) {
      if (Edges::kRejectBlocks && rect_outside(t, std::max(bx, x0), std::max(by, y0),
                                               std::min(bx + kStep - 1, x1), std::min(by + kStep - 1, y1)))
        continue;
      const int qy_end = std::min(by + kStep - 1, y1), qx_end = std::min(bx + kStep - 1, x1);
      for (int qy = std::max(by, qy0); qy <= qy_end; qy += kQuadHeight) {
        for (int qx = std::max(bx, qx0); qx <= qx_end; qx += kQuadWidth) {
          if (a.occlusion && fb.block_depth(qx / kDepthBlockSize, qy / kDepthBlockSize) <= near) {
            ++counts.occluded_quads;
            continue;
          }
          if (qx + kQuadWidth - 1 > a.tx1 || qy + kQuadHeight - 1 > a.ty1) {  // at the image's edge
            scalar(qx, qy, std::min(qx + kQuadWidth - 1, a.tx1), std::min(qy + kQuadHeight - 1, a.ty1));
            continue;
          }
          const QuadEdges<Samples> q = edges.at(qx, qy);
          const MF* cover = q.cover;
          if (hn::AllFalse(d, q.any)) continue;
          const VF l0 = hn::Mul(q.e[0], inv_area2), l1 = hn::Mul(q.e[1], inv_area2),
                   l2 = hn::Mul(q.e[2], inv_area2);
          const VF z = hn::Add(hn::Add(hn::Mul(l0, z0), hn::Mul(l1, z1)), hn::Mul(l2, z2));
          float* dp0 = fb.depth_at(qx, qy);
          float* dp1 = fb.depth_at(qx, qy + 1);
          auto* cp0 = reinterpret_cast<std::uint32_t*>(fb.colour_at(qx, qy));
          auto* cp1 = reinterpret_cast<std::uint32_t*>(fb.colour_at(qx, qy + 1));
          if constexpr (Samples == 1) {
            const VF old = hn::Combine(d, hn::LoadU(d4, dp1), hn::LoadU(d4, dp0));
            const MF pass = hn::And(cover[0], hn::Lt(z, old));
            if (hn::AllFalse(d, pass)) continue;
            const VU c = shade_quad(a.shader, t, l0, l1, l2, pass);
            const VF nd = hn::IfThenElse(pass, z, old);
            hn::StoreU(hn::LowerHalf(d4, nd), d4, dp0);
            hn::StoreU(hn::UpperHalf(d4, nd), d4, dp1);
            const VU oc = hn::Combine(du, hn::LoadU(du4, cp1), hn::LoadU(du4, cp0));
            const VU nc = hn::IfThenElse(hn::RebindMask(du, pass), c, oc);
            hn::StoreU(hn::LowerHalf(du4, nc), du4, cp0);
            hn::StoreU(hn::UpperHalf(du4, nc), du4, cp1);
            counts.fragments += hn::CountTrue(d, pass);
          } else {
            hn::Vec<DF4> a0, a1, a2, a3, b0, b1, b2, b3;
            hn::LoadInterleaved4(d4, dp0, a0, a1, a2, a3);
            hn::LoadInterleaved4(d4, dp1, b0, b1, b2, b3);
            const VF old[4] = {hn::Combine(d, b0, a0), hn::Combine(d, b1, a1), hn::Combine(d, b2, a2),
                               hn::Combine(d, b3, a3)};
            VF nd[4];
            MF pass[4];
            MF passed = hn::FirstN(d, 0);
            const VF dzdx = hn::Set(d, dp.dzdx), dzdy = hn::Set(d, dp.dzdy);
            for (int s = 0; s < 4; ++s) {
              const VF zs = hn::Add(hn::Add(z, hn::Mul(dzdx, hn::Set(d, sample_offset_x<Samples>(s)))),
                                    hn::Mul(dzdy, hn::Set(d, sample_offset_y<Samples>(s))));
              pass[s] = hn::And(cover[s], hn::Lt(zs, old[s]));
              passed = hn::Or(passed, pass[s]);
              nd[s] = hn::IfThenElse(pass[s], zs, old[s]);
            }
            if (hn::AllFalse(d, passed)) continue;
            const VU c = shade_quad(a.shader, t, l0, l1, l2, passed);
            hn::StoreInterleaved4(hn::LowerHalf(d4, nd[0]), hn::LowerHalf(d4, nd[1]),
                                  hn::LowerHalf(d4, nd[2]), hn::LowerHalf(d4, nd[3]), d4, dp0);
            hn::StoreInterleaved4(hn::UpperHalf(d4, nd[0]), hn::UpperHalf(d4, nd[1]),
                                  hn::UpperHalf(d4, nd[2]), hn::UpperHalf(d4, nd[3]), d4, dp1);
            hn::Vec<DU4> c0, c1, c2, c3, c4, c5, c6, c7;
            hn::LoadInterleaved4(du4, cp0, c0, c1, c2, c3);
            hn::LoadInterleaved4(du4, cp1, c4, c5, c6, c7);
            VU nc[4] = {hn::Combine(du, c4, c0), hn::Combine(du, c5, c1), hn::Combine(du, c6, c2),
                        hn::Combine(du, c7, c3)};
            for (int s = 0; s < 4; ++s) nc[s] = hn::IfThenElse(hn::RebindMask(du, pass[s]), c, nc[s]);
            hn::StoreInterleaved4(hn::LowerHalf(du4, nc[0]), hn::LowerHalf(du4, nc[1]),
                                  hn::LowerHalf(du4, nc[2]), hn::LowerHalf(du4, nc[3]), du4, cp0);
            hn::StoreInterleaved4(hn::UpperHalf(du4, nc[0]), hn::UpperHalf(du4, nc[1]),
                                  hn::UpperHalf(du4, nc[2]), hn::UpperHalf(du4, nc[3]), du4, cp1);
            counts.fragments += hn::CountTrue(d, passed);
          }
          blocks.mark(qx, qy);
        }
      }
    }
}

template <int Samples>
void draw_tile(const TileArgs& a, TileCounts& counts) {
  const DI di;
  Framebuffer& fb = a.fb;
  TileBlocks blocks{a.tx0 / kDepthBlockSize, a.ty0 / kDepthBlockSize, {}};
  // Lane k is pixel (k mod 4, k div 4) of the quad.
  HWY_ALIGN std::int32_t lane_x[kLanes], lane_y[kLanes];
  for (int k = 0; k < kLanes; ++k) {
    lane_x[k] = k % kQuadWidth;
    lane_y[k] = k / kQuadWidth;
  }
  const VI lx = hn::Load(di, lane_x), ly = hn::Load(di, lane_y);
  for (const std::uint32_t index : a.bin) {
    const SetupTriangle& t = a.tris[index];
    const int x0 = std::max(t.x0, a.tx0), x1 = std::min(t.x1, a.tx1);
    const int y0 = std::max(t.y0, a.ty0), y1 = std::min(t.y1, a.ty1);
    if (x0 > x1 || y0 > y1) continue;
    if (a.occlusion && occluded(fb, nearest_depth(t), x0, y0, x1, y1)) {
      ++counts.occluded_tile_triangles;
      continue;
    }
    const DepthPlane dp = depth_plane(t);
    const auto scalar = [&](int px0, int py0, int px1, int py1) {
      traverse<Samples>(t, px0, py0, px1, py1,
                        [&](int x, int y, const std::array<std::int64_t, 3>& e, unsigned mask) {
                          if (shade_fragment<Samples>(t, dp, x, y, e, mask, a.shader, fb)) {
                            ++counts.fragments;
                            blocks.mark(x, y);
                          }
                        });
    };
    // Quads aligned to the tile (whose sides are multiples of 4 and 2).
    const int qx0 = a.tx0 + ((x0 - a.tx0) & ~(kQuadWidth - 1)),
              qy0 = a.ty0 + ((y0 - a.ty0) & ~(kQuadHeight - 1));
    const int qx1 = x1 + kQuadWidth - 1, qy1 = y1 + kQuadHeight - 1;
    if (edges_within(t, qx0, qy0, qx1, qy1, kInt32Limit))
      draw_quads<Samples>(a, t, NarrowEdges<Samples>(t, lx, ly), qx0, qy0, x0, y0, x1, y1, scalar, blocks,
                          counts);
    else if (edges_within(t, qx0, qy0, qx1, qy1, kDoubleExactLimit))
      draw_quads<Samples>(a, t, WideEdges<Samples>(t), qx0, qy0, x0, y0, x1, y1, scalar, blocks, counts);
    else
      scalar(x0, y0, x1, y1);
  }
  if (a.refresh) blocks.refresh(fb);
}

bool DrawTile(int samples, const TileArgs& a, TileCounts& counts) {
  ++counts.simd_tiles;
  if (samples == 1)
    draw_tile<1>(a, counts);
  else
    draw_tile<4>(a, counts);
  return true;
}

#else

bool DrawTile(int, const TileArgs&, TileCounts&) {
  return false;
}  // under 8 float lanes: scalar path

#endif

}  // namespace HWY_NAMESPACE
}  // namespace mtp::render::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mtp::render::detail {

HWY_EXPORT(DrawTile);

bool draw_tile_simd(int samples, const TileArgs& a, TileCounts& counts) {
  if (a.shader.material.normal_map || a.shader.material.bump_map) return false;
  return HWY_DYNAMIC_DISPATCH(DrawTile)(samples, a, counts);
}

}  // namespace mtp::render::detail
#endif
