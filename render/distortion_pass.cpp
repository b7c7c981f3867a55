#include "render/distortion_pass.h"

#include <array>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

namespace mtp::render {

namespace {

constexpr float kMinHomogeneousZ = 1e-12f;  // as rotational_warp.cpp: s.z below it is behind the eye
constexpr std::uint32_t kOpaque = 0xff000000u;

struct ChannelCoefficients {
  std::array<float, 3> c1, c2, c3;
};

// The lens's coefficients with r² taken in pixels² (divided by R0² once, not per pixel).
ChannelCoefficients pixel_coefficients(const LensDistortion& lens) {
  const double k2 = 1.0 / (lens.r0 * lens.r0);
  ChannelCoefficients out{};
  for (std::size_t k = 0; k < 3; ++k) {
    out.c1[k] = static_cast<float>(lens.channels[k].c1 * k2);
    out.c2[k] = static_cast<float>(lens.channels[k].c2 * k2 * k2);
    out.c3[k] = static_cast<float>(lens.channels[k].c3 * k2 * k2 * k2);
  }
  return out;
}

void check_pass(const ColorImage& src, const ColorImage& dst, const LensDistortion& lens, const char* what) {
  if (&src == &dst) throw std::invalid_argument(std::string(what) + ": dst must not be src");
  if (src.width < 1 || src.height < 1) throw std::invalid_argument(std::string(what) + ": empty source");
  lens.validate();
}

void store(ColorImage& dst, std::size_t index, std::uint32_t texel) {
  std::memcpy(reinterpret_cast<unsigned char*>(dst.pixels.data()) + 4 * index, &texel, sizeof texel);
}

}  // namespace

void distortion_pass(const ColorImage& src, const LensDistortion& lens, ColorImage& dst, Border border) {
  check_pass(src, dst, lens, "distortion_pass");
  const ChannelCoefficients c = pixel_coefficients(lens);
  const float cx = static_cast<float>(lens.centre.x), cy = static_cast<float>(lens.centre.y);
  for (int y = 0; y < dst.height; ++y) {
    const float dy = static_cast<float>(y + 0.5 - lens.centre.y);
    const float dy2 = dy * dy;
    const std::size_t row = static_cast<std::size_t>(y) * dst.width;
    float dx = static_cast<float>(0.5 - lens.centre.x);
    for (int x = 0; x < dst.width; ++x, dx += 1.0f) {
      const float r2 = dx * dx + dy2;
      std::uint32_t out = kOpaque;
      for (std::size_t k = 0; k < 3; ++k) {
        const float s = 1.0f + r2 * (c.c1[k] + r2 * (c.c2[k] + r2 * c.c3[k]));
        const std::uint32_t t = fetch_bilinear(src, cx + dx * s, cy + dy * s, border);
        out |= t & (0xffu << (8 * k));
      }
      store(dst, row + static_cast<std::size_t>(x), out);
    }
  }
}

void fused_timewarp_distortion_pass(const ColorImage& src, const glm::dmat3& H, const LensDistortion& lens,
                                    ColorImage& dst, Border border) {
  check_pass(src, dst, lens, "fused_timewarp_distortion_pass");
  const ChannelCoefficients c = pixel_coefficients(lens);
  // H·(c + s·d, 1) = H·(c, 1) + s·H·(d, 0); H·(d, 0) = dx·H₀ + dy·H₁ (H's columns).
  const glm::dvec3 a = H * glm::dvec3(lens.centre, 1.0);
  const float ax = static_cast<float>(a.x), ay = static_cast<float>(a.y), az = static_cast<float>(a.z);
  const float h00 = static_cast<float>(H[0][0]), h10 = static_cast<float>(H[0][1]),
              h20 = static_cast<float>(H[0][2]);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < dst.height; ++y) {
    const double dyd = y + 0.5 - lens.centre.y, dx0 = 0.5 - lens.centre.x;
    const glm::dvec3 b0 = H * glm::dvec3(dx0, dyd, 0.0);  // H·(d, 0) at the row's first pixel
    const float bx0 = static_cast<float>(b0.x), by0 = static_cast<float>(b0.y),
                bz0 = static_cast<float>(b0.z);
    const float dy = static_cast<float>(dyd), dy2 = dy * dy;
    const std::size_t row = static_cast<std::size_t>(y) * dst.width;
    float dx = static_cast<float>(dx0), fx = 0.0f;
    for (int x = 0; x < dst.width; ++x, dx += 1.0f, fx += 1.0f) {
      const float r2 = dx * dx + dy2;
      const float bx = bx0 + fx * h00, by = by0 + fx * h10, bz = bz0 + fx * h20;
      std::uint32_t out = kOpaque;
      for (std::size_t k = 0; k < 3; ++k) {
        const float s = 1.0f + r2 * (c.c1[k] + r2 * (c.c2[k] + r2 * c.c3[k]));
        const float sz = az + s * bz;
        const float w = sz > kMinHomogeneousZ ? 1.0f / sz : nan;
        const std::uint32_t t = fetch_bilinear(src, (ax + s * bx) * w, (ay + s * by) * w, border);
        out |= t & (0xffu << (8 * k));
      }
      store(dst, row + static_cast<std::size_t>(x), out);
    }
  }
}

}  // namespace mtp::render
