#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>

#include <glm/geometric.hpp>

#include "render/photosphere.h"
#include "render/rasterizer.h"
#include "render/ray_caster.h"
#include "render/scene.h"
#include "render_test_support.h"
#include "sim/core/random.h"
#include "test_support.h"

using namespace mtp::render;
using mtp::deg_to_rad;
using mtp::Pose;
using mtp::RandomStream;
namespace rtest = mtp::render::test;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

using DirectionColour = std::function<glm::dvec3(const glm::dvec3&)>;  // RGB in [0, 1] of a unit direction

// The direction itself as a colour, (d + 1)/2: a pixel's colour says which way it looks.
glm::dvec3 direction_colour(const glm::dvec3& d) {
  return 0.5 * (d + 1.0);
}

// A smooth colour that is not linear in the direction, for comparing two layouts of one function.
glm::dvec3 wavy_colour(const glm::dvec3& d) {
  return {0.5 + 0.5 * d.x * d.y, 0.5 + 0.4 * std::sin(2.0 * d.z), 0.5 + 0.5 * d.y * d.y * d.x};
}

Rgba8 quantize(const glm::dvec3& c) {
  const auto q = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return Rgba8(q(c.r), q(c.g), q(c.b), 255);
}

// An image of `f` at the texel centres: (u, v) = ((i + 0.5)/W, (j + 0.5)/H), j down from the top.
Photosphere equirect_of(const DirectionColour& f, int width, int height) {
  ColorImage img(width, height);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      img.at(i, height - 1 - j) = quantize(f(equirect_direction({(i + 0.5) / width, (j + 0.5) / height})));
  return Photosphere::equirect(std::move(img));
}

Photosphere cube_of(const DirectionColour& f, int n) {
  std::array<ColorImage, 6> faces;
  for (int face = 0; face < 6; ++face) {
    ColorImage img(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        img.at(i, n - 1 - j) = quantize(f(cube_direction({face, {(i + 0.5) / n, (j + 0.5) / n}})));
    faces[static_cast<std::size_t>(face)] = std::move(img);
  }
  return Photosphere::cube(std::move(faces));
}

Scene photosphere_scene(Photosphere p) {
  Scene s;
  s.photosphere = std::make_shared<const Photosphere>(std::move(p));
  return s;
}

Camera camera_at(double yaw_deg, double pitch_deg, double roll_deg, glm::dvec3 position = glm::dvec3(0.0),
                 int width = 96, int height = 80) {
  Pose head;
  head.orientation =
      mtp::quat_from_yaw_pitch_roll(deg_to_rad(yaw_deg), deg_to_rad(pitch_deg), deg_to_rad(roll_deg));
  head.position = position;
  return eye_camera(head, glm::dvec3(0.0), rtest::symmetric_projection(width, height, 100.0));
}

int channel_difference(Rgba8 a, Rgba8 b) {
  int worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(a[k]) - int(b[k])));
  return worst;
}

}  // namespace

TEST_CASE("Equirectangular coordinates put the view axis at the centre and the poles at the top and bottom",
          "[render]") {
  const auto [d, u, v] = GENERATE(table<glm::dvec3, double, double>({
      {{0, 0, -1}, 0.5, 0.5},    // straight ahead: the centre
      {{1, 0, 0}, 0.75, 0.5},    // a quarter turn right
      {{-1, 0, 0}, 0.25, 0.5},   // a quarter turn left
      {{0, 0, 1}, 1.0, 0.5},     // behind: the seam
      {{0, 1, 0}, -1, 0.0},      // up: the top row (any u: longitude has no meaning at a pole)
      {{0, -1, 0}, -1, 1.0},     // down: the bottom row
      {{1, 1, 0}, 0.75, 0.25},   // 45 degrees up, to the right
      {{0, -2, -2}, 0.5, 0.75},  // 45 degrees down, ahead (any length)
  }));
  const glm::dvec2 uv = equirect_uv(d);
  if (u >= 0) CHECK_THAT(uv.x, WithinAbs(u, 1e-12));
  CHECK_THAT(uv.y, WithinAbs(v, 1e-12));
}

TEST_CASE("Cube face coordinates follow OpenGL's face table", "[render]") {
  // (face, s, t) = (face, (sc/|ma| + 1)/2, (tc/|ma| + 1)/2), OpenGL 4.6 table 8.19.
  const auto [d, face, s, t] = GENERATE(table<glm::dvec3, int, double, double>({
      {{2, 1, -0.5}, 0, 0.625, 0.25},   // +X: sc = -z, tc = -y
      {{-2, 1, -0.5}, 1, 0.375, 0.25},  // -X: sc = z, tc = -y
      {{0.5, 2, 1}, 2, 0.625, 0.75},    // +Y: sc = x, tc = z
      {{0.5, -2, 1}, 3, 0.625, 0.25},   // -Y: sc = x, tc = -z
      {{0.5, 1, 2}, 4, 0.625, 0.25},    // +Z: sc = x, tc = -y
      {{0.5, 1, -2}, 5, 0.375, 0.25},   // -Z: sc = -x, tc = -y
      {{0, 0, -1}, 5, 0.5, 0.5},        // the view axis: the centre of -Z
  }));
  const CubeUv at = cube_face_uv(d);
  CHECK(at.face == face);
  CHECK_THAT(at.st.x, WithinAbs(s, 1e-12));
  CHECK_THAT(at.st.y, WithinAbs(t, 1e-12));
}

TEST_CASE("Equirectangular and cube face coordinates turn back into the direction they came from",
          "[render]") {
  RandomStream rng(GENERATE(1u, 2u, 3u));
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 d = glm::normalize(
        glm::dvec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)) + 1e-9);
    const glm::dvec3 e = equirect_direction(equirect_uv(d));
    const glm::dvec3 c = cube_direction(cube_face_uv(d));
    CHECK(glm::length(e - d) < 1e-12);
    CHECK(glm::length(c - d) < 1e-12);
  }
}

TEST_CASE("Sampling across the equirectangular seam blends the last and the first column", "[render]") {
  // Four columns of distinct reds; u = 0 (behind, the seam) lies halfway between column 3's and column
  // 0's centres, u = 1/8 on column 0's centre.
  ColorImage img(4, 2);
  const std::uint8_t reds[4] = {200, 40, 80, 100};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) img.at(x, y) = Rgba8(reds[x], 0, 0, 255);
  const Photosphere p = Photosphere::equirect(img);
  const glm::dvec3 behind(0, 0, 1), column0 = equirect_direction({0.125, 0.5});
  for (const auto& sample : {std::function<Rgba8(const glm::dvec3&)>([&](auto d) { return p.sample(d); }),
                             std::function<Rgba8(const glm::dvec3&)>([&](auto d) { return p.colour(d); })}) {
    CHECK(int(sample(behind).r) == (200 + 100) / 2);
    CHECK(int(sample(column0).r) == 200);
    // A quarter texel either side of the seam: 3/4 of the nearer column.
    CHECK(int(sample(equirect_direction({1.0 / 16, 0.5})).r) == 175);
    CHECK(int(sample(equirect_direction({1.0 - 1.0 / 16, 0.5})).r) == 125);
    // Above the top row's centres the rows clamp: at the pole, the top row's value (columns 1 and 2).
    CHECK(int(sample(equirect_direction({0.5, 0.0})).r) == 60);
    CHECK(int(sample(equirect_direction({0.5, 0.25})).r) == 60);
  }
}

TEST_CASE("The photosphere's 8-bit kernel is within two levels of its double reference", "[render]") {
  RandomStream rng(11);
  const Photosphere sphere[] = {Photosphere::equirect(rtest::random_image(64, 32, 1)),
                                Photosphere::cube_strip(rtest::random_image(96, 16, 2))};
  for (const Photosphere& p : sphere)
    for (int i = 0; i < 20000; ++i) {
      const glm::dvec3 d(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
      if (glm::length(d) < 1e-3) continue;
      // fetch_bilinear's bound on random texels (tests/render/bilinear_test.cpp).
      CHECK(channel_difference(p.colour(d), p.sample(d)) <= 2);
    }
}

TEST_CASE("Pixel directions point along the camera's rays through the pixel centres", "[render]") {
  const Camera cam = camera_at(35, -20, 10, {1, 2, 3});
  for (const auto& [w, h] : {std::pair{96, 80}, std::pair{192, 160}}) {  // the camera's size and twice it
    const PixelDirections rays(cam, w, h);
    for (int y = 0; y < h; y += 7)
      for (int x = 0; x < w; x += 5) {
        const glm::dvec3 want = cam.ray_direction({(x + 0.5) * 96 / w, (y + 0.5) * 80 / h});
        CHECK(glm::length(glm::normalize(rays.at(x, y)) - want) < 1e-12);
      }
  }
}

TEST_CASE("A photosphere of its own directions shows every pixel the colour of that pixel's direction",
          "[render]") {
  const bool cube = GENERATE(false, true);
  // Ahead, turned right, looking behind across the seam, towards the zenith and the nadir, rolled.
  const auto [yaw, pitch, roll] = GENERATE(table<double, double, double>(
      {{0, 0, 0}, {-90, 0, 0}, {180, 10, 0}, {30, 85, 0}, {-120, -80, 20}, {45, 20, 60}}));
  const Scene s =
      photosphere_scene(cube ? cube_of(direction_colour, 128) : equirect_of(direction_colour, 512, 256));
  const Camera cam = camera_at(yaw, pitch, roll);
  const ColorImage img = render_frame(s, cam, 96, 80);
  int worst = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgba8 want = quantize(direction_colour(cam.ray_direction({x + 0.5, y + 0.5})));
      worst = std::max(worst, channel_difference(img.at(x, y), want));
    }
  // The texels and the result are each rounded to 8 bits (half a level each); bilinear interpolation of
  // this smooth function adds under 0.01 level, and clamping a pole row of the 512 x 256 image at most
  // 127.5 sin(0.35 deg) = 0.8 level.
  INFO("cube " << cube << ", yaw " << yaw << ", pitch " << pitch << ", roll " << roll);
  CHECK(worst <= 2);
}

TEST_CASE("Moving the camera without turning it leaves the photosphere's image unchanged", "[render]") {
  const bool cube = GENERATE(false, true);
  const Scene s = photosphere_scene(cube ? cube_of(wavy_colour, 64) : equirect_of(wavy_colour, 256, 128));
  const ColorImage at_origin = render_frame(s, camera_at(25, -10, 5), 96, 80);
  for (const glm::dvec3 p : {glm::dvec3(0.032, 0, 0), glm::dvec3(5, -3, 100), glm::dvec3(-1e4, 2e3, 7)}) {
    CHECK(render_frame(s, camera_at(25, -10, 5, p), 96, 80).pixels == at_origin.pixels);
    CHECK(RayCaster(s).render(camera_at(25, -10, 5, p)).pixels == at_origin.pixels);
  }
}

TEST_CASE("A cube map and an equirectangular image of the same panorama give the same picture", "[render]") {
  const auto [yaw, pitch, roll] =
      GENERATE(table<double, double, double>({{0, 0, 0}, {135, 30, 0}, {-45, -60, 30}, {90, 88, 0}}));
  const Camera cam = camera_at(yaw, pitch, roll);
  const ColorImage a = render_frame(photosphere_scene(equirect_of(wavy_colour, 1024, 512)), cam, 96, 80);
  const ColorImage b = render_frame(photosphere_scene(cube_of(wavy_colour, 256)), cam, 96, 80);
  // Each within 1 level of the function (as above), so within 2 of each other.
  CHECK(max_difference(a, b) <= 2);
}

TEST_CASE("Geometry hides the photosphere, which fills exactly the samples nothing was drawn on",
          "[render]") {
  const int samples = GENERATE(1, 4);
  const int threads = GENERATE(1, 3);
  Scene with = rtest::spec_scene(50, false);
  with.photosphere = std::make_shared<const Photosphere>(equirect_of(direction_colour, 256, 128));
  const Scene& without = rtest::spec_scene(50, false);
  const Camera cam = camera_at(20, 5, 0, {0, 0, 1.5}, 120, 100);
  RasterOptions options;
  options.threads = threads;
  Framebuffer a(120, 100, samples), b(120, 100, samples);
  a.clear(with.clear_color);
  b.clear(without.clear_color);
  const RasterStats stats = draw(with, cam, a, options);
  const PixelDirections rays(cam, 120, 100);
  draw(without, cam, b, options);
  std::size_t background = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      const Rgba8 sky = with.photosphere->colour(rays.at(x, y));
      bool any = false;
      for (int k = 0; k < samples; ++k) {
        const bool empty = b.depth_at(x, y)[k] >= 1.0f;
        any = any || empty;
        CHECK(a.depth_at(x, y)[k] == b.depth_at(x, y)[k]);
        CHECK(a.colour_at(x, y)[k] == (empty ? sky : b.colour_at(x, y)[k]));
      }
      background += any ? 1 : 0;
    }
  CHECK(stats.photosphere_pixels == background);
  CHECK(background > 1000);                // the sky shows around the sphere
  CHECK(background < 120u * 100u - 1000);  // and the sphere in front of it
}

TEST_CASE("The ray caster shows the photosphere where its rays miss, as the rasterizer draws it",
          "[render]") {
  Scene s = rtest::spec_scene(50, false);
  s.photosphere = std::make_shared<const Photosphere>(cube_of(wavy_colour, 64));
  const Camera cam = camera_at(-15, 10, 0, {0, 0, 1.5}, 120, 100);
  const RayCaster caster(s);
  const ColorImage ray = caster.render(cam);
  Framebuffer fb(120, 100);
  fb.clear(s.clear_color);
  draw(s, cam, fb);
  const ColorImage raster = fb.resolve();
  // Where neither renderer drew the sphere (they differ by a pixel along its silhouette).
  const std::vector<bool> hit = caster.hit_mask(cam);
  std::vector<bool> miss(hit.size());
  std::size_t misses = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      const std::size_t i = std::size_t(y) * 120 + std::size_t(x);
      misses += (miss[i] = !hit[i] && *fb.depth_at(x, y) >= 1.0f) ? 1 : 0;
    }
  CHECK(misses > 1000);
  // The same direction for the same pixel centre: the same texels, the same colour.
  CHECK(max_difference(ray, raster, &miss) == 0);
  // trace() of one ray: the photosphere along it.
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.9, 0.2));  // up, away from the sphere
  CHECK(caster.trace(Ray{glm::vec3(cam.position()), glm::vec3(d)}, glm::vec3(cam.position())) ==
        s.photosphere->colour(glm::dvec3(glm::vec3(d))));
}

TEST_CASE("A photosphere file loads as the image it holds, PNG or EXR, and a cube as a strip of six faces",
          "[render]") {
  mtp::test::ScratchDir dir("photosphere_load");
  const ColorImage img = rtest::random_image(12, 6, 7);
  for (const char* name : {"p.png", "p.exr"}) {
    write_image(dir.path() / name, img);
    const Photosphere p = Photosphere::load(dir.path() / name, PhotosphereLayout::equirect);
    REQUIRE(p.images() == 1);
    // PNG holds 8 bits exactly; OpenImageIO's EXR holds half floats, within half a level of them.
    CHECK(max_difference(p.image(0), img) <= 1);
  }
  const ColorImage strip = rtest::random_image(12, 2, 8);
  write_image(dir.path() / "strip.png", strip);
  const Photosphere cube = Photosphere::load(dir.path() / "strip.png", PhotosphereLayout::cube);
  REQUIRE(cube.images() == 6);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) CHECK(cube.image(f).at(x, y) == strip.at(2 * f + x, y));
}

TEST_CASE("A missing, unreadable or misshapen photosphere file is an error naming its path", "[render]") {
  mtp::test::ScratchDir dir("photosphere_bad");
  write_image(dir.path() / "wide.png", ColorImage(10, 2));
  write_image(dir.path() / "dot.png", ColorImage(1, 1));
  std::ofstream(dir.path() / "junk.png") << "not an image";
  const auto [name, layout, problem] = GENERATE(table<std::string, PhotosphereLayout, std::string>({
      {"none.png", PhotosphereLayout::equirect, "no such file"},
      {"junk.png", PhotosphereLayout::equirect, "cannot read"},
      {"wide.png", PhotosphereLayout::cube, "width = 6 x height"},
      {"dot.png", PhotosphereLayout::equirect, "has 2 x 1 to 16384 x 16384 texels, this one 1 x 1"},
  }));
  const auto path = dir.path() / name;
  REQUIRE_THROWS_WITH(Photosphere::load(path, layout), Contains(path.string()) && Contains(problem));
}

TEST_CASE("A photosphere larger than its kernel's coordinates hold is refused, saying how large it may be",
          "[render]") {
  REQUIRE_THROWS_WITH(Photosphere::equirect(ColorImage(kMaxPhotosphereSide + 1, 1)),
                      Contains("2 x 1 to 16384 x 16384 texels, this one 16385 x 1"));
  CHECK_NOTHROW(Photosphere::equirect(ColorImage(kMaxPhotosphereSide, 1)));
  std::array<ColorImage, 6> faces;
  for (auto& f : faces) f = ColorImage(2, 2);
  faces[3] = ColorImage(2, 3);
  REQUIRE_THROWS_WITH(Photosphere::cube(faces), Contains("face 3 is 2 x 3"));
}
