#include <catch2/catch.hpp>

#include "render/image.h"
#include "render/ray_caster.h"
#include "render_test_support.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::render;
using namespace mtp::render::test;
using Catch::Matchers::WithinAbs;

TEST_CASE("The ray caster's frames of the spec scene match llvmpipe's check values", "[render]") {
  const SpecRow row = GENERATE(kSpec10k, kSpec100k);  // §8: untextured, no MSAA
  const CheckValues v = check_values(ray_frame(row.stacks), Rgba8(26, 26, 38, 255));
  INFO("stacks " << row.stacks << ": coverage " << v.coverage << " mean " << v.mean_r << " " << v.mean_g
                 << " " << v.mean_b);
  CHECK_THAT(v.coverage, WithinAbs(row.coverage, 0.002));
  CHECK_THAT(v.mean_r, WithinAbs(row.r, 1.0));
  CHECK_THAT(v.mean_g, WithinAbs(row.g, 1.0));
  CHECK_THAT(v.mean_b, WithinAbs(row.b, 1.0));
}

TEST_CASE("The ray caster's 100k frame matches llvmpipe's reference image", "[render]") {
  const auto path = mtp::test::shared_file("bench/ref/scene_1080x1200_t99856_msaa0_tex0.png");
  if (!path) return;
  const ColorImage ref = read_image(*path);
  const ColorImage& ours = ray_frame(158);
  const auto interior = away_from_silhouettes(ours, ref, Rgba8(26, 26, 38, 255), 1);
  const std::size_t over0 = count_differing(ours, ref, 0), over1 = count_differing(ours, ref, 1);
  INFO(over0 << " pixels differ, " << over1 << " by more than 1, " << count_differing(ours, ref, 1, &interior)
             << " of those away from silhouettes");
  // The spec's Embree reference differed on 84 of 1,296,000 pixels (77 by 1, 7 on the silhouette).
  CHECK(over0 < 1000);
  CHECK(over1 <= 20);
  CHECK(count_differing(ours, ref, 1, &interior) == 0);
}

TEST_CASE("The ray caster and the rasterizer draw the same spec frames away from silhouettes", "[render]") {
  const int stacks = GENERATE(50, 158);
  const ColorImage& ray = ray_frame(stacks);
  const ColorImage& raster = raster_frame(stacks, false, 1);
  const auto interior = away_from_silhouettes(ray, raster, Rgba8(26, 26, 38, 255), 1);
  const std::size_t over0 = count_differing(ray, raster, 0, &interior);
  const std::size_t all_over1 = count_differing(ray, raster, 1);
  INFO("stacks " << stacks << ": away from silhouettes " << over0 << " pixels differ, max by "
                 << max_difference(ray, raster, &interior) << "; everywhere " << all_over1
                 << " by more than 1");
  // Tolerance: 1 (of 255) per channel away from silhouettes (float rounding of the same equations);
  // the count of pixels differing by 1 is stated below.
  CHECK(max_difference(ray, raster, &interior) <= 1);
  CHECK(over0 < 1000);
  CHECK(all_over1 < 50);  // silhouette pixels: the fill rule and the ray's edge test disagree on a few
}

TEST_CASE("A ray that misses everything sees the clear colour, one that hits sees the shaded sphere",
          "[render]") {
  const Scene& s = spec_scene(50, false);
  const RayCaster rc(s);
  const glm::vec3 eye(0, 0, 1.5f);
  CHECK(rc.trace(Ray{eye, glm::vec3(0, 1, 0)}, eye) == s.clear_color);
  const Rgba8 c = rc.trace(Ray{eye, glm::vec3(0, 0, -1)}, eye);
  CHECK(c != s.clear_color);
  // Straight ahead the hit is near (0, 0, 1), normal ≈ (0, 0, 1): shade() there, in closed form.
  const glm::dvec3 L = glm::normalize(glm::dvec3(0.5, 0.7, 1.0)), n(0, 0, 1), v(0, 0, 1);
  const double ndl = glm::dot(n, L), spec = std::pow(glm::dot(n, glm::normalize(L + v)), 32);
  const glm::dvec3 albedo(0.8, 0.5, 0.3);
  for (int k = 0; k < 3; ++k)
    CHECK_THAT(double(c[k]), WithinAbs(std::min(1.0, albedo[k] * (0.1 + 0.8 * ndl) + 0.5 * spec) * 255, 3.0));
}
