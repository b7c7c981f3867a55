// texture.h: an RGBA8 texture with its mip chain, sampled bilinearly or trilinearly.
//
// Models: OpenGL's sampling of UNORM RGBA8 (no sRGB decode) with wrap REPEAT: texel centres at integer +
// 0.5, row 0 at v = 0; a full mip chain to 1×1 of rounded 2×2 box averages; bilinear within a level and
// LINEAR_MIPMAP_LINEAR between the two levels nearest λ = log2(ρ); the spec's checker texture (§5).
// Ignores: anisotropic filtering, LOD bias and clamps, border colours, non-power-of-two rounding
// subtleties (each level halves with floor, down to 1).
// Source: GL 4.6 §8.14; scene-spec.md §5; docs/models.md, "Mipmaps and antialiasing".
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "render/image.h"

namespace mtp::render {

// 2/ln 2 · (1, 1/3, 1/5, 1/7): log2(m) = Σ c_k s^(2k+1), s = (m - 1)/(m + 1).
inline constexpr float kLog2Series[4] = {2.8853900817779268f, 0.9617966939259756f, 0.5770780163555854f,
                                         0.4121985831111324f};

struct MipLevel {
  int width = 0, height = 0;
  std::vector<std::uint32_t> texels;  // RGBA8, R in the low byte; row-major, row 0 at v = 0
};

class Texture {
 public:
  // Builds the full mip chain from level 0 (width × height RGBA8 texels, R in the low byte), each level
  // the 2×2 box average of the one above, rounded to the nearest 8-bit value (as the level is stored).
  Texture(int width, int height, std::vector<std::uint32_t> texels);

  const MipLevel& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }
  int level_count() const { return static_cast<int>(levels_.size()); }

  // Bilinear sample of one level at texture coordinate uv (REPEAT), RGBA in [0, 1].
  glm::vec4 bilinear(int level, glm::vec2 uv) const;
  // Trilinear sample at level of detail `lod` (λ; <= 0: level 0 bilinear).
  glm::vec4 trilinear(glm::vec2 uv, float lod) const;
  // λ = log2(ρ), ρ = max(|∂(s,t)/∂x|, |∂(s,t)/∂y|) in texels per pixel, from the screen-space derivatives
  // of uv (per pixel, in texture-coordinate units). λ ≤ 0 magnifies with the bilinear level 0.
  float lod(glm::vec2 duv_dx, glm::vec2 duv_dy) const;

 private:
  std::vector<MipLevel> levels_;
};

// log2 of a positive float for the level of detail, as the exponent plus 2·atanh(s)/ln 2 to the s⁷ term
// for the mantissa m in [1, 2), s = (m - 1)/(m + 1) (absolute error under 2e-5 levels, far below what
// 8-bit texels show). Written out so that the SIMD shader repeats it lane by lane bit for bit; NaN stays
// NaN, 0 gives about -127 (a magnification either way), +inf about 129 (the smallest level either way).
inline float lod_log2(float x) {
  if (x != x) return x;
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const auto exponent = static_cast<float>(static_cast<int>((bits >> 23) & 0xffu) - 127);
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  const float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  return exponent +
         (((kLog2Series[3] * s2 + kLog2Series[2]) * s2 + kLog2Series[1]) * s2 + kLog2Series[0]) * s;
}

// A texture of an image: its row 0 (the picture's bottom, as ColorImage stores it) at v = 0, as OBJ
// texture coordinates and OpenGL loaders that flip files bottom-up have it.
Texture texture_of(const ColorImage& image);
// A texture from an image file (PNG, EXR, any format OpenImageIO reads, as 8-bit RGB or RGBA); throws
// std::runtime_error naming the path.
Texture read_texture(const std::filesystem::path& path);

// The spec's 1024×1024 checker: c = ((x>>6) ^ (y>>6)) & 1, R = c ? 255 : 64, G = x>>2, B = y>>2.
Texture benchmark_texture();

}  // namespace mtp::render
