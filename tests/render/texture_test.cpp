#include <catch2/catch.hpp>

#include "render/texture.h"

using namespace mtp::render;
using Catch::Matchers::WithinAbs;

namespace {
float red(std::uint32_t t) {
  return float(t & 0xff) / 255.0f;
}
}  // namespace

TEST_CASE("The benchmark texture is the spec's checker with its 11-level box-filtered mip chain",
          "[render]") {
  const Texture t = benchmark_texture();
  REQUIRE(t.level_count() == 11);
  CHECK(t.level(10).width == 1);
  const MipLevel& l0 = t.level(0);
  CHECK((l0.texels[64] & 0xff) == 255u);                                      // x = 64: c = 1
  CHECK(l0.texels[0] == (64u | (255u << 24)));                                // x = y = 0: c = 0
  CHECK(((l0.texels[std::size_t(1023) * 1024 + 1023] >> 8) & 0xff) == 255u);  // G = x >> 2
  // Level 1 texel (3, 5) is the rounded mean of level 0's 2×2 block.
  for (int c = 0; c < 4; ++c) {
    unsigned sum = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        sum += (l0.texels[std::size_t(10 + dy) * 1024 + 6 + dx] >> (8 * c)) & 0xff;
    CHECK(((t.level(1).texels[std::size_t(5) * 512 + 3] >> (8 * c)) & 0xff) == (sum + 2) / 4);
  }
}

TEST_CASE("Bilinear sampling returns texels at their centres, means between them, and wraps", "[render]") {
  // A 4×2 texture with distinct reds.
  std::vector<std::uint32_t> texels;
  for (int i = 0; i < 8; ++i) texels.push_back(std::uint32_t(i * 30) | 0xff000000u);
  const Texture t(4, 2, texels);
  CHECK(t.level_count() == 3);
  CHECK_THAT(t.bilinear(0, {1.5f / 4, 0.5f / 2}).r, WithinAbs(red(texels[1]), 1e-6));
  CHECK_THAT(t.bilinear(0, {2.0f / 4, 0.5f / 2}).r, WithinAbs((red(texels[1]) + red(texels[2])) / 2, 1e-6));
  CHECK_THAT(t.bilinear(0, {1.5f / 4 + 3.0f, 0.5f / 2 - 2.0f}).r, WithinAbs(red(texels[1]), 1e-5));  // REPEAT
  // u = 0 lies between the last and the first texel of a row.
  CHECK_THAT(t.bilinear(0, {0.0f, 0.5f / 2}).r, WithinAbs((red(texels[3]) + red(texels[0])) / 2, 1e-6));
}

TEST_CASE("The level of detail is log2 of texels per pixel and trilinear blends two levels", "[render]") {
  const Texture t = benchmark_texture();
  const float texel = 1.0f / 1024;
  CHECK_THAT(t.lod({texel, 0}, {0, texel}), WithinAbs(0.0, 1e-5));
  CHECK_THAT(t.lod({4 * texel, 0}, {0, texel}), WithinAbs(2.0, 1e-5));
  CHECK_THAT(t.lod({0, 0}, {3 * texel, 4 * texel}), WithinAbs(std::log2(5.0), 1e-5));
  const glm::vec2 uv(0.3f, 0.7f);
  const glm::vec4 mid = t.trilinear(uv, 1.25f), a = t.bilinear(1, uv), b = t.bilinear(2, uv);
  CHECK_THAT(mid.g, WithinAbs(0.75 * a.g + 0.25 * b.g, 1e-6));
  CHECK(t.trilinear(uv, -3.0f) == t.bilinear(0, uv));  // magnification
  CHECK(t.trilinear(uv, 40.0f) == t.bilinear(10, uv));
  CHECK_THROWS_AS(Texture(2, 2, {1, 2, 3}), std::invalid_argument);
}
