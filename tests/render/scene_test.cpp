#include <catch2/catch.hpp>

#include "render/positional_warp.h"
#include "render/rasterizer.h"
#include "render/scene.h"
#include "render/texture.h"

using namespace mtp::render;
using Catch::Matchers::WithinAbs;

TEST_CASE("The benchmark scene's model matrix is the spec's Rx(20)·Ry(30)", "[render]") {
  const Scene s = benchmark_scene(50, false);
  REQUIRE(s.objects.size() == 1);
  const double spec[3][3] = {{0.866025, 0.000000, 0.500000},
                             {0.171010, 0.939693, -0.296198},
                             {-0.469846, 0.342020, 0.813798}};  // row-major
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) CHECK_THAT(s.objects[0].model[c][r], WithinAbs(spec[r][c], 1e-6));
  CHECK(s.objects[0].model[3] == glm::dvec4(0, 0, 0, 1));
}

TEST_CASE("The benchmark scene's light, material and clear colour are the spec's", "[render]") {
  const Scene s = benchmark_scene(50, true);
  REQUIRE(s.lighting.directional.size() == 1);
  const glm::vec3 l = s.lighting.directional[0].to_light;
  CHECK_THAT(l.x, WithinAbs(0.379049, 1e-6));
  CHECK_THAT(l.y, WithinAbs(0.530669, 1e-6));
  CHECK_THAT(l.z, WithinAbs(0.758098, 1e-6));
  const Material& m = s.objects[0].material;
  CHECK_THAT(m.ambient.r + m.diffuse.r, WithinAbs(0.8 * 0.9, 1e-6));  // albedo · (0.1 + 0.8)
  CHECK(m.specular == glm::vec3(0.5f));
  CHECK(m.shininess == 32.0f);
  REQUIRE(m.texture);
  CHECK(m.texture->level_count() == 11);
  CHECK(m.uv_scale == glm::vec2(8, 4));
  CHECK(s.clear_color == Rgba8(26, 26, 38, 255));
}

TEST_CASE("The benchmark camera is the spec's view and projection", "[render]") {
  const Camera c = benchmark_camera(1080, 1200);
  CHECK(c.position() == glm::dvec3(0, 0, 1.5));
  const glm::dmat4 m = c.clip_from_world();
  CHECK_THAT(m[0][0], WithinAbs(1200.0 / 1080.0, 1e-12));
  CHECK_THAT(m[2][2], WithinAbs(-1.002002, 1e-6));
  CHECK_THAT(m[3][2], WithinAbs(-1.002002 * -1.5 - 0.2002002, 1e-6));  // the view's translation folded in
}

TEST_CASE("The backdrop scene's wall fills the spec camera's view 4 m away behind the sphere", "[render]") {
  constexpr int W = 108, H = 120;
  const Camera cam = benchmark_camera(W, H);
  const Scene scene = backdrop_scene(50);
  Framebuffer fb(W, H);
  fb.clear(scene.clear_color);
  draw(scene, cam, fb);
  const DepthImage depth = fb.depth_image();
  const auto at = [&](int x, int y) {
    return view_depth(depth.depth[static_cast<std::size_t>(y) * W + x], cam.near, cam.far);
  };
  for (float w : depth.depth) REQUIRE(w < 1.0f);  // no background pixel
  // A fronto-parallel wall at z = kBackdropZ: view depth 1.5 − kBackdropZ at every corner; the sphere's
  // nearest point (radius 1, at the origin) 0.5 m away at the centre.
  for (const auto& [x, y] :
       {std::pair{0, 0}, std::pair{W - 1, 0}, std::pair{0, H - 1}, std::pair{W - 1, H - 1}})
    CHECK_THAT(at(x, y), WithinAbs(1.5 - kBackdropZ, 1e-3));
  CHECK_THAT(at(W / 2, H / 2), WithinAbs(0.5, 2e-3));
}
