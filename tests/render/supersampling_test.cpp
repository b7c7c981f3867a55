#include <catch2/catch.hpp>

#include <cmath>

#include "render/supersampling.h"
#include "render_test_support.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::render;
using namespace mtp::render::test;
using Catch::Matchers::WithinAbs;

TEST_CASE("Downsampling averages each block, rounded to nearest", "[render]") {
  ColorImage img(4, 2, Rgba8(0, 0, 0, 255));
  img.at(0, 0) = Rgba8(255, 1, 2, 255);
  img.at(1, 1) = Rgba8(255, 1, 0, 255);
  const ColorImage d = downsample(img, 2);
  REQUIRE(d.width == 2);
  REQUIRE(d.height == 1);
  CHECK(d.at(0, 0) == Rgba8(128, 1, 1, 255));  // 510/4 = 127.5 -> 128, 2/4 -> 1 (0.5 up), 2/4 -> 1
  CHECK(d.at(1, 0) == Rgba8(0, 0, 0, 255));
  CHECK_THROWS_AS(downsample(img, 3), std::invalid_argument);
}

namespace {
// A white triangle on black, its vertices at random positions of a 64×64 image; returns the summed
// intensity of the antialiased image in pixels (255 = one pixel) minus the triangle's exact area.
double coverage_error(std::uint64_t seed, int mode) {
  RandomStream rng(seed);
  const int W = 64, H = 64;
  Scene s;
  Object o;
  glm::dvec2 p[3];
  for (auto& q : p) q = glm::dvec2(rng.uniform(4, 60), rng.uniform(4, 60));
  // Counter-clockwise in pixels; the camera's frustum at z = -1 spans [-1, 1]², so pixel = (t + 1)·32.
  if ((p[1] - p[0]).x * (p[2] - p[0]).y - (p[1] - p[0]).y * (p[2] - p[0]).x < 0) std::swap(p[1], p[2]);
  for (auto& q : p) o.mesh.vertices.push_back({glm::vec3(q.x / 32 - 1, q.y / 32 - 1, -1), {0, 0, 1}, {0, 0}});
  o.mesh.indices = {0, 1, 2};
  o.material.ambient = glm::vec3(1.0f);
  o.material.diffuse = glm::vec3(0.0f);
  s.objects.push_back(o);
  s.clear_color = Rgba8(0, 0, 0, 255);
  const Camera cam =
      eye_camera(Pose{}, {0, 0, 0}, Projection(Fov{-kPi / 4, kPi / 4, kPi / 4, -kPi / 4}, W, H));
  const ColorImage img = mode == 0   ? render_frame(s, cam, W, H, 1)
                         : mode == 1 ? render_frame(s, cam, W, H, 4)
                                     : render_supersampled(s, cam, 4);
  double sum = 0;
  for (const Rgba8& q : img.pixels) sum += q.r / 255.0;
  const double area = std::abs((p[1] - p[0]).x * (p[2] - p[0]).y - (p[1] - p[0]).y * (p[2] - p[0]).x) / 2;
  return sum - area;
}
}  // namespace

TEST_CASE("4x MSAA and 4x4 supersampling measure a triangle's area better than one sample", "[render]") {
  double e1 = 0, e4 = 0, e16 = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    e1 += std::abs(coverage_error(seed, 0));
    e4 += std::abs(coverage_error(seed, 1));
    e16 += std::abs(coverage_error(seed, 2));
  }
  INFO("mean |error| in pixels: 1 sample " << e1 / 12 << ", 4x MSAA " << e4 / 12 << ", 16x SSAA "
                                           << e16 / 12);
  CHECK(e4 < 0.7 * e1);
  CHECK(e16 < 0.7 * e4);
  CHECK(e16 / 12 < 1.0);
}

TEST_CASE("Supersampling the spec scene keeps its check values", "[render]") {
  // Half resolution, 2× supersampled: 540×600 shown pixels, 1080×1200 rendered.
  const Scene& s = spec_scene(50, false);
  const ColorImage ss = render_supersampled(s, benchmark_camera(540, 600), 2);
  const ColorImage& full = raster_frame(50, false, 1);
  const CheckValues a = check_values(ss, s.clear_color), b = check_values(downsample(full, 2), s.clear_color);
  CHECK(ss.pixels == downsample(full, 2).pixels);  // the same samples, the same filter
  CHECK_THAT(a.coverage, WithinAbs(b.coverage, 1e-12));
  CHECK_THAT(a.mean_r, WithinAbs(kSpec10k.r, 1.0));
}
