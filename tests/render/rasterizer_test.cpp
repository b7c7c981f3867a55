#include <catch2/catch.hpp>

#include <cmath>

#include "render/image.h"
#include "render/rasterizer.h"
#include "render_test_support.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::render;
using namespace mtp::render::test;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("The rasterizer's frames of the spec scene match llvmpipe's check values", "[render]") {
  const SpecRow row = GENERATE(kSpec10k, kSpec10kTex, kSpec100k, kSpec100kTex, kSpec100kMsaa);
  const CheckValues v =
      check_values(raster_frame(row.stacks, row.textured, row.samples), Rgba8(26, 26, 38, 255));
  INFO("stacks " << row.stacks << " samples " << row.samples << " textured " << row.textured << ": coverage "
                 << v.coverage << " mean " << v.mean_r << " " << v.mean_g << " " << v.mean_b);
  CHECK_THAT(v.coverage, WithinAbs(row.coverage, 0.002));
  CHECK_THAT(v.mean_r, WithinAbs(row.r, 1.0));
  CHECK_THAT(v.mean_g, WithinAbs(row.g, 1.0));
  CHECK_THAT(v.mean_b, WithinAbs(row.b, 1.0));
}
