#include <catch2/catch.hpp>

#include "render/image.h"
#include "test_support.h"

using namespace mtp::render;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

TEST_CASE("A colour image survives a PNG round trip, rows and all", "[render]") {
  mtp::test::ScratchDir dir("image_png");
  ColorImage img(5, 3, Rgba8(1, 2, 3, 255));
  img.at(0, 0) = Rgba8(255, 0, 0, 255);  // bottom left
  img.at(4, 2) = Rgba8(0, 0, 255, 128);  // top right
  write_image(dir.path() / "a.png", img);
  const ColorImage back = read_image(dir.path() / "a.png");
  REQUIRE(back.width == 5);
  REQUIRE(back.height == 3);
  CHECK(back.pixels == img.pixels);
}

TEST_CASE("Reading the spec's reference puts its top row at the top (y up)", "[render]") {
  const auto path = mtp::test::shared_file("bench/ref/scene_1080x1200_t99856_msaa0_tex0.png");
  if (!path) return;
  const ColorImage ref = read_image(*path);
  // The sphere's lit side faces the light at (0.5, 0.7, 1): up and right, so the upper half is brighter.
  double upper = 0, lower = 0;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) (y >= ref.height / 2 ? upper : lower) += ref.at(x, y).r;
  CHECK(upper > 1.2 * lower);
}

TEST_CASE("A depth image survives an EXR round trip exactly", "[render]") {
  mtp::test::ScratchDir dir("image_exr");
  DepthImage d{4, 2, {0.0f, 0.25f, 0.5f, 1.0f, 0.999999f, 1e-7f, 0.3333333f, 0.75f}};
  write_depth(dir.path() / "d.exr", d);
  const DepthImage back = read_depth(dir.path() / "d.exr");
  CHECK(back.width == 4);
  CHECK(back.depth == d.depth);
}

TEST_CASE("Check values count pixels off the clear colour by more than 1 and average all pixels",
          "[render]") {
  const Rgba8 clear(26, 26, 38, 255);
  ColorImage img(4, 1, clear);
  img.at(0, 0) = Rgba8(27, 25, 39, 255);  // within 1: not covered
  img.at(1, 0) = Rgba8(26, 26, 40, 255);  // by 2: covered
  img.at(2, 0) = Rgba8(200, 100, 0, 255);
  const CheckValues v = check_values(img, clear);
  CHECK_THAT(v.coverage, WithinAbs(0.5, 1e-12));
  CHECK_THAT(v.mean_r, WithinAbs((27 + 26 + 200 + 26) / 4.0, 1e-12));
  CHECK_THAT(v.mean_b, WithinAbs((39 + 40 + 0 + 38) / 4.0, 1e-12));
  ColorImage other = img;
  other.at(3, 0) = Rgba8(26, 29, 38, 255);
  CHECK(count_differing(img, other, 2) == 1);
  CHECK(count_differing(img, other, 3) == 0);
  CHECK(max_difference(img, other) == 3);
  const std::vector<bool> mask{true, true, true, false};
  CHECK(count_differing(img, other, 0, &mask) == 0);
  CHECK_THROWS_AS(count_differing(img, ColorImage(3, 1), 0), std::invalid_argument);
}

TEST_CASE("Unreadable and unwritable image files are errors naming the file", "[render]") {
  CHECK_THROWS_WITH(read_image("/nonexistent/x.png"), Contains("/nonexistent/x.png"));
  CHECK_THROWS_WITH(write_image("/nonexistent/dir/x.png", ColorImage(2, 2)),
                    Contains("/nonexistent/dir/x.png"));
}
