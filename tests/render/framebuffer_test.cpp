#include <catch2/catch.hpp>

#include "render/framebuffer.h"

using namespace mtp::render;

TEST_CASE("A cleared framebuffer resolves to the clear colour and depth", "[render]") {
  const int samples = GENERATE(1, 4);
  Framebuffer fb(7, 5, samples);
  fb.clear(Rgba8(26, 26, 38, 255), 0.75f);
  const ColorImage img = fb.resolve();
  CHECK(img.width == 7);
  for (const Rgba8& p : img.pixels) CHECK(p == Rgba8(26, 26, 38, 255));
  for (float d : fb.depth_image().depth) CHECK(d == 0.75f);
}

TEST_CASE("The MSAA resolve averages a pixel's four samples, rounded to nearest", "[render]") {
  Framebuffer fb(2, 1, 4);
  fb.clear(Rgba8(0, 0, 0, 255));
  Rgba8* s = fb.colour_at(1, 0);
  s[0] = Rgba8(255, 10, 1, 255);
  s[1] = Rgba8(255, 11, 2, 255);
  const ColorImage img = fb.resolve();
  CHECK(img.at(0, 0) == Rgba8(0, 0, 0, 255));
  CHECK(img.at(1, 0) == Rgba8(128, 5, 1, 255));  // 510/4 = 127.5 -> 128; 21/4 -> 5; 3/4 -> 1
}

TEST_CASE("The standard 4x sample pattern has one sample per row and column quarter", "[render]") {
  int rows = 0, columns = 0;
  for (const auto& p : kSamplePositions4) {
    rows |= 1 << int(p.y * 4);
    columns |= 1 << int(p.x * 4);
  }
  CHECK(rows == 0xf);
  CHECK(columns == 0xf);
  CHECK_THROWS_AS(Framebuffer(4, 4, 2), std::invalid_argument);
  CHECK_THROWS_AS(Framebuffer(0, 4), std::invalid_argument);
}
