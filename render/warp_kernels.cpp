#include "render/warp_kernels.h"

#include <limits>

namespace mtp::render::detail {

namespace {

constexpr std::uint32_t kOpaque = 0xff000000u;

std::uint32_t fetch(const KernelSource& src, float x, float y) {
  return fetch_bilinear(src.pixels, src.width, src.height, x, y, src.black ? Border::black : Border::edge);
}

// 1/z, or NaN (read as the border) for z behind the rendered eye.
float reciprocal_in_front(float z) {
  return z > kMinHomogeneousZ ? 1.0f / z : std::numeric_limits<float>::quiet_NaN();
}

float lens_scale(const LensRow& row, std::size_t k, float r2) {
  return 1.0f + r2 * (row.c1[k] + r2 * (row.c2[k] + r2 * row.c3[k]));
}

}  // namespace

void warp_row_scalar(const KernelSource& src, const WarpRow& row, std::uint32_t* out, int n) {
  for (int x = 0; x < n; ++x) {
    const float fx = static_cast<float>(x);
    const float sx = row.sx0 + fx * row.h00, sy = row.sy0 + fx * row.h10, sz = row.sz0 + fx * row.h20;
    const float w = reciprocal_in_front(sz);
    out[x] = fetch(src, sx * w, sy * w);
  }
}

void distortion_row_scalar(const KernelSource& src, const LensRow& row, std::uint32_t* out, int n) {
  const float dy2 = row.dy * row.dy;
  for (int x = 0; x < n; ++x) {
    const float dx = row.dx0 + static_cast<float>(x);
    const float r2 = dx * dx + dy2;
    std::uint32_t texel = kOpaque;
    for (std::size_t k = 0; k < 3; ++k) {
      const float s = lens_scale(row, k, r2);
      texel |= fetch(src, row.cx + dx * s, row.cy + row.dy * s) & (0xffu << (8 * k));
    }
    out[x] = texel;
  }
}

void fused_row_scalar(const KernelSource& src, const FusedRow& row, std::uint32_t* out, int n) {
  const LensRow& lens = row.lens;
  const float dy2 = lens.dy * lens.dy;
  for (int x = 0; x < n; ++x) {
    const float fx = static_cast<float>(x);
    const float dx = lens.dx0 + fx;
    const float r2 = dx * dx + dy2;
    const float bx = row.bx0 + fx * row.h00, by = row.by0 + fx * row.h10, bz = row.bz0 + fx * row.h20;
    std::uint32_t texel = kOpaque;
    for (std::size_t k = 0; k < 3; ++k) {
      const float s = lens_scale(lens, k, r2);
      const float w = reciprocal_in_front(row.az + s * bz);
      texel |= fetch(src, (row.ax + s * bx) * w, (row.ay + s * by) * w) & (0xffu << (8 * k));
    }
    out[x] = texel;
  }
}

}  // namespace mtp::render::detail
