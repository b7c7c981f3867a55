#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "render/bilinear.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::render;

namespace {

Rgba8 unpack(std::uint32_t t) {
  return Rgba8(t & 0xffu, (t >> 8) & 0xffu, (t >> 16) & 0xffu, t >> 24);
}

ColorImage two_by_two() {
  ColorImage img(2, 2);
  img.at(0, 0) = Rgba8(0, 100, 200, 255);
  img.at(1, 0) = Rgba8(100, 200, 0, 255);
  img.at(0, 1) = Rgba8(200, 0, 100, 255);
  img.at(1, 1) = Rgba8(40, 40, 40, 255);
  return img;
}

}  // namespace

TEST_CASE("Bilinear fetches return texels at their centres and the mean of four between them", "[render]") {
  const ColorImage img = two_by_two();
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      CHECK(sample_bilinear(img, x + 0.5, y + 0.5, Border::black) == img.at(x, y));
      CHECK(unpack(fetch_bilinear(img, x + 0.5f, y + 0.5f, Border::black)) == img.at(x, y));
    }
  const Rgba8 mean(85, 85, 85, 255);  // (0+100+200+40)/4, (100+200+0+40)/4, (200+0+100+40)/4
  CHECK(sample_bilinear(img, 1.0, 1.0, Border::black) == mean);
  CHECK(unpack(fetch_bilinear(img, 1.0f, 1.0f, Border::black)) == mean);
}

TEST_CASE("Outside the image a fetch blends towards opaque black or repeats the edge", "[render]") {
  const ColorImage img = two_by_two();
  // Half a texel beyond the left edge, on row 0's centre: half texel (0, 0), half the border.
  CHECK(sample_bilinear(img, 0.0, 0.5, Border::black) == Rgba8(0, 50, 100, 255));
  CHECK(unpack(fetch_bilinear(img, 0.0f, 0.5f, Border::black)) == Rgba8(0, 50, 100, 255));
  CHECK(sample_bilinear(img, 0.0, 0.5, Border::edge) == img.at(0, 0));
  CHECK(unpack(fetch_bilinear(img, 0.0f, 0.5f, Border::edge)) == img.at(0, 0));
  // Far away, infinite and NaN coordinates: the border, never a wrapped texel.
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (const auto& [x, y] : {std::pair{-1e30f, 0.5f}, std::pair{1e30f, 1e30f}, std::pair{inf, 0.5f},
                             std::pair{-inf, -inf}, std::pair{nan, 1.0f}, std::pair{1.0f, nan}}) {
    INFO("at " << x << ", " << y);
    CHECK(fetch_bilinear(img, x, y, Border::black) == kBorderBlack);
    CHECK(sample_bilinear(img, x, y, Border::black) == Rgba8(0, 0, 0, 255));
  }
  CHECK(unpack(fetch_bilinear(img, 1e30f, 1e30f, Border::edge)) == img.at(1, 1));
  CHECK(unpack(fetch_bilinear(img, -inf, 0.5f, Border::edge)) == img.at(0, 0));
}

TEST_CASE("The fixed-point fetch stays within two levels of the float reference everywhere", "[render]") {
  const Border border = GENERATE(Border::black, Border::edge);
  ColorImage img(37, 23);
  RandomStream rng(19);
  for (auto& p : img.pixels)
    p = Rgba8(static_cast<std::uint8_t>(rng.below(256)), static_cast<std::uint8_t>(rng.below(256)),
              static_cast<std::uint8_t>(rng.below(256)), static_cast<std::uint8_t>(rng.below(256)));
  int worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const float x = static_cast<float>(rng.uniform(-3.0, 40.0)),
                y = static_cast<float>(rng.uniform(-3.0, 26.0));
    const Rgba8 a = sample_bilinear(img, x, y, border), b = unpack(fetch_bilinear(img, x, y, border));
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(int(a[k]) - int(b[k])));
  }
  CHECK(worst <= 2);
}
