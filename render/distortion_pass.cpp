#include "render/distortion_pass.h"

#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

#include "render/warp_kernels.h"

namespace mtp::render {

namespace {

// The lens's row constants with r² taken in pixels² (R0 divided out once, not per pixel).
detail::LensRow lens_row(const LensDistortion& lens, int y) {
  const double k2 = 1.0 / (lens.r0 * lens.r0);
  detail::LensRow row{};
  row.cx = static_cast<float>(lens.centre.x);
  row.cy = static_cast<float>(lens.centre.y);
  row.dx0 = static_cast<float>(0.5 - lens.centre.x);
  row.dy = static_cast<float>(y + 0.5 - lens.centre.y);
  for (std::size_t k = 0; k < 3; ++k) {
    row.c1[k] = static_cast<float>(lens.channels[k].c1 * k2);
    row.c2[k] = static_cast<float>(lens.channels[k].c2 * k2 * k2);
    row.c3[k] = static_cast<float>(lens.channels[k].c3 * k2 * k2 * k2);
  }
  return row;
}

detail::KernelSource checked_source(const ColorImage& src, const ColorImage& dst, const LensDistortion& lens,
                                    Border border, const char* what) {
  if (&src == &dst) throw std::invalid_argument(std::string(what) + ": dst must not be src");
  if (src.width < 1 || src.height < 1) throw std::invalid_argument(std::string(what) + ": empty source");
  lens.validate();
  return {src.pixels.data(), src.width, src.height, border == Border::black};
}

std::uint32_t* row_pixels(ColorImage& dst, int y) {
  return reinterpret_cast<std::uint32_t*>(dst.pixels.data() + static_cast<std::size_t>(y) * dst.width);
}

}  // namespace

void distortion_pass(const ColorImage& src, const LensDistortion& lens, ColorImage& dst, Border border,
                     Kernel kernel) {
  const detail::KernelSource source = checked_source(src, dst, lens, border, "distortion_pass");
  for (int y = 0; y < dst.height; ++y) {
    const detail::LensRow row = lens_row(lens, y);
    if (kernel == Kernel::simd)
      detail::distortion_row_simd(source, row, row_pixels(dst, y), dst.width);
    else
      detail::distortion_row_scalar(source, row, row_pixels(dst, y), dst.width);
  }
}

void fused_timewarp_distortion_pass(const ColorImage& src, const glm::dmat3& H, const LensDistortion& lens,
                                    ColorImage& dst, Border border, Kernel kernel) {
  const detail::KernelSource source =
      checked_source(src, dst, lens, border, "fused_timewarp_distortion_pass");
  // H·(c + s·d, 1) = H·(c, 1) + s·H·(d, 0); H·(d, 0) = dx·H₀ + dy·H₁ (H's columns), stepped along the row.
  const glm::dvec3 a = H * glm::dvec3(lens.centre, 1.0);
  for (int y = 0; y < dst.height; ++y) {
    detail::FusedRow row{};
    row.lens = lens_row(lens, y);
    const glm::dvec3 b0 = H * glm::dvec3(0.5 - lens.centre.x, y + 0.5 - lens.centre.y, 0.0);
    row.ax = static_cast<float>(a.x);
    row.ay = static_cast<float>(a.y);
    row.az = static_cast<float>(a.z);
    row.bx0 = static_cast<float>(b0.x);
    row.by0 = static_cast<float>(b0.y);
    row.bz0 = static_cast<float>(b0.z);
    row.h00 = static_cast<float>(H[0][0]);
    row.h10 = static_cast<float>(H[0][1]);
    row.h20 = static_cast<float>(H[0][2]);
    if (kernel == Kernel::simd)
      detail::fused_row_simd(source, row, row_pixels(dst, y), dst.width);
    else
      detail::fused_row_scalar(source, row, row_pixels(dst, y), dst.width);
  }
}

}  // namespace mtp::render
