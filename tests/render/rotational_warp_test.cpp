#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render/rasterizer.h"
#include "render/rotational_warp.h"
#include "render/scene.h"
#include "render_test_support.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::render;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::render::test::blob_image;
using mtp::render::test::centroid;
using mtp::render::test::symmetric_projection;

namespace {

const Quat kIdentity(1.0, 0.0, 0.0, 0.0);

glm::dmat3 rotation_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);  // columns
}
glm::dmat3 rotation_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(1, 0, 0, 0, c, s, 0, -s, c);
}

// Row-major matrices of scene-spec.md §7.
struct SpecHomography {
  int width, height;
  double m[3][3];
};
constexpr SpecHomography kSpecH[] = {{1080,
                                      1200,
                                      {{0.96798128, 0.0163066776, 28.0314631},
                                       {-0.0348994967, 1.01728947, -2.45622871},
                                       {-5.81658278e-05, 2.90696248e-05, 1.01320639}}},
                                     {2160,
                                      2160,
                                      {{0.96449133, 0.0180508551, 55.7178597},
                                       {-0.0348994967, 1.01728947, -0.652066026},
                                       {-3.23143488e-05, 1.61497916e-05, 1.01669634}}}};

void check_matches_spec(const glm::dmat3& H, const SpecHomography& spec) {
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      const double ours = H[col][row] / H[2][2], want = spec.m[row][col] / spec.m[2][2];
      INFO("row " << row << " column " << col << ": ours " << ours << ", spec " << want);
      CHECK_THAT(ours, WithinRel(want, 1e-6));
    }
}

// The camera of the spec's eye position (0, 0, 1.5) with an orientation and projection.
Camera camera_at(const Quat& q, const Projection& projection, glm::dvec3 position = {0.0, 0.0, 1.5}) {
  return eye_camera(Pose{q, position}, glm::dvec3(0.0), projection);
}

std::optional<glm::dvec2> project(const Camera& cam, const glm::dvec3& world) {
  return cam.projection.to_pixel(glm::dvec3(cam.view() * glm::dvec4(world, 1.0)));
}

}  // namespace

TEST_CASE("The timewarp homography equals the spec's numeric matrices for both resolutions", "[render]") {
  const SpecHomography& spec = GENERATE(kSpecH[0], kSpecH[1]);
  const Projection projection = symmetric_projection(spec.width, spec.height);
  const glm::dmat3 K = intrinsic_matrix(projection);
  INFO(spec.width << "x" << spec.height);
  // K = [[f, 0, W/2], [0, f, H/2], [0, 0, 1]] with f = H/2 for the spec's 90° vertical field of view.
  CHECK_THAT(K[0][0], WithinRel(spec.height / 2.0, 1e-12));
  CHECK_THAT(K[1][1], WithinRel(spec.height / 2.0, 1e-12));
  CHECK_THAT(K[2][0], WithinRel(spec.width / 2.0, 1e-12));
  CHECK_THAT(K[2][1], WithinRel(spec.height / 2.0, 1e-12));
  check_matches_spec(rotation_homography(K, rotation_y(deg_to_rad(2.0)) * rotation_x(deg_to_rad(1.0))), spec);
  // The same matrix from poses: K's frame has +z forward, so its Ry(2°)·Rx(1°) is the displayed eye
  // yawed 2° right and pitched 1° down from the rendered one (OpenXR: yaw left and pitch up positive).
  check_matches_spec(timewarp_homography(projection, kIdentity,
                                         quat_from_yaw_pitch_roll(deg_to_rad(-2.0), deg_to_rad(-1.0), 0.0)),
                     spec);
}

TEST_CASE("A yaw shifts the image centre horizontally by f times the tangent of the angle", "[render]") {
  const double angle_deg = GENERATE(0.5, 2.0, 10.0, -7.0);
  const Projection projection = symmetric_projection(401, 301);
  const double f = 301 / 2.0;
  const glm::dvec2 centre(200.5, 150.5);
  const glm::dmat3 H =
      timewarp_homography(projection, kIdentity, quat_from_yaw_pitch_roll(deg_to_rad(angle_deg), 0, 0));
  // Turning left (positive yaw) moves the scene right on the display.
  const glm::dvec2 shown = centre + glm::dvec2(f * std::tan(deg_to_rad(angle_deg)), 0.0);
  const glm::dvec2 back = apply_homography(H, shown);
  CHECK_THAT(back.x, WithinAbs(centre.x, 1e-9));
  CHECK_THAT(back.y, WithinAbs(centre.y, 1e-9));
  ColorImage out(401, 301);
  rotational_warp(blob_image(401, 301, centre), H, out, Border::black);
  const glm::dvec2 c = centroid(out, shown, 8);
  INFO("yaw " << angle_deg << " deg: blob at " << c.x << ", " << c.y << "; expected " << shown.x << ", "
              << shown.y);
  CHECK_THAT(c.x, WithinAbs(shown.x, 0.05));
  CHECK_THAT(c.y, WithinAbs(shown.y, 0.05));
}

TEST_CASE("A pitch shifts the image centre vertically by f times the tangent of the angle", "[render]") {
  const double angle_deg = GENERATE(0.5, 3.0, -12.0);
  const Projection projection = symmetric_projection(301, 401);
  const double f = 401 / 2.0;
  const glm::dvec2 centre(150.5, 200.5);
  const glm::dmat3 H =
      timewarp_homography(projection, kIdentity, quat_from_yaw_pitch_roll(0, deg_to_rad(angle_deg), 0));
  // Pitching up (positive) moves the scene down on the display (y up).
  const glm::dvec2 shown = centre - glm::dvec2(0.0, f * std::tan(deg_to_rad(angle_deg)));
  const glm::dvec2 back = apply_homography(H, shown);
  CHECK_THAT(back.x, WithinAbs(centre.x, 1e-9));
  CHECK_THAT(back.y, WithinAbs(centre.y, 1e-9));
  ColorImage out(301, 401);
  rotational_warp(blob_image(301, 401, centre), H, out, Border::black);
  const glm::dvec2 c = centroid(out, shown, 8);
  CHECK_THAT(c.x, WithinAbs(shown.x, 0.05));
  CHECK_THAT(c.y, WithinAbs(shown.y, 0.05));
}

TEST_CASE("A roll rotates the image about the principal point, which stays fixed while the corners turn",
          "[render]") {
  const double angle_deg = GENERATE(1.0, 5.0, -20.0);
  const double a = deg_to_rad(angle_deg);
  const int W = 400, Hh = 300;
  const Projection projection = symmetric_projection(W, Hh);
  const glm::dvec2 centre(200.0, 150.0);
  const glm::dmat3 H = timewarp_homography(projection, kIdentity, quat_from_yaw_pitch_roll(0, 0, a));
  // Rolling counter-clockwise (positive, about +Z) turns the scene clockwise on the display: the display
  // pixel p shows the rendered point at the centre + the counter-clockwise rotation of p − centre.
  const auto rendered_point = [&](glm::dvec2 p) {
    const glm::dvec2 d = p - centre;
    return centre + glm::dvec2(std::cos(a) * d.x - std::sin(a) * d.y, std::sin(a) * d.x + std::cos(a) * d.y);
  };
  for (const glm::dvec2 p :
       {centre, glm::dvec2(0, 0), glm::dvec2(W, 0), glm::dvec2(0, Hh), glm::dvec2(W, Hh)}) {
    const glm::dvec2 got = apply_homography(H, p), want = rendered_point(p);
    INFO("display point " << p.x << ", " << p.y);
    CHECK_THAT(got.x, WithinAbs(want.x, 1e-9));
    CHECK_THAT(got.y, WithinAbs(want.y, 1e-9));
  }
  // In the pass: a blob at the centre stays, one 100 px to the right turns clockwise by the angle.
  const glm::dvec2 off = centre + glm::dvec2(100.0, 0.0);
  const glm::dvec2 off_shown = centre + glm::dvec2(100.0 * std::cos(a), -100.0 * std::sin(a));
  ColorImage out(W, Hh);
  for (const auto& [at, shown] : {std::pair{centre, centre}, std::pair{off, off_shown}}) {
    rotational_warp(blob_image(W, Hh, at), H, out, Border::black);
    const glm::dvec2 c = centroid(out, shown, 8);
    CHECK_THAT(c.x, WithinAbs(shown.x, 0.05));
    CHECK_THAT(c.y, WithinAbs(shown.y, 0.05));
  }
}

TEST_CASE("The warp pass matches a direct bilinear evaluation at the homography of every pixel", "[render]") {
  const Border border = GENERATE(Border::black, Border::edge);
  const int W = 203, Hh = 157;
  ColorImage src(W, Hh);
  RandomStream rng(11);
  for (auto& p : src.pixels)
    p = Rgba8(static_cast<std::uint8_t>(rng.below(256)), static_cast<std::uint8_t>(rng.below(256)),
              static_cast<std::uint8_t>(rng.below(256)), 255);
  const Projection projection = symmetric_projection(W, Hh, 100.0);
  const glm::dmat3 H = timewarp_homography(
      projection, kIdentity, quat_from_yaw_pitch_roll(deg_to_rad(6), deg_to_rad(-4), deg_to_rad(9)));
  ColorImage out(W, Hh);
  rotational_warp(src, H, out, border);
  int worst = 0;
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::dvec2 s = apply_homography(H, {x + 0.5, y + 0.5});
      const Rgba8 want = sample_bilinear(src, s.x, s.y, border), got = out.at(x, y);
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(int(want[k]) - int(got[k])));
    }
  // 8-bit weights in two lerps against float: within 2 levels on random texels (gradients up to 255).
  CHECK(worst <= 2);
}

TEST_CASE("Warping a render at one orientation to another matches rendering there directly", "[render]") {
  const int W = 600, Hh = 600;
  const Projection projection = symmetric_projection(W, Hh);
  const Quat qa = quat_from_yaw_pitch_roll(deg_to_rad(1.0), 0.0, 0.0);
  const Quat qb = quat_from_yaw_pitch_roll(deg_to_rad(4.0), deg_to_rad(-2.5), deg_to_rad(1.5));
  const Camera ca = camera_at(qa, projection), cb = camera_at(qb, projection);
  const glm::dmat3 H = timewarp_homography(projection, qa, qb);
  const Scene& scene = test::spec_scene(50, false);

  // Scene points (the sphere's vertices, world space): the display pixel of each, through H, is exactly
  // where the rendered image has it.
  double worst_px = 0;
  for (const Vertex& v : scene.objects[0].mesh.vertices) {
    const glm::dvec3 world(scene.objects[0].model * glm::dvec4(glm::dvec3(v.position), 1.0));
    const auto pa = project(ca, world), pb = project(cb, world);
    REQUIRE(pa);
    REQUIRE(pb);
    worst_px = std::max(worst_px, glm::length(apply_homography(H, *pb) - *pa));
  }
  INFO("largest scene-point displacement " << worst_px << " px");
  CHECK(worst_px < 1e-6);

  // Images: the warp of A against B re-rendered, away from silhouettes and where A has data.
  const ColorImage a = render_frame(scene, ca, W, Hh), b = render_frame(scene, cb, W, Hh);
  ColorImage warped(W, Hh);
  rotational_warp(a, H, warped, Border::black);
  auto mask = test::away_from_silhouettes(warped, b, scene.clear_color, 2);
  std::size_t exposed = 0, compared = 0;
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::dvec2 s = apply_homography(H, {x + 0.5, y + 0.5});
      const bool inside = s.x >= 1.0 && s.y >= 1.0 && s.x <= W - 1.0 && s.y <= Hh - 1.0;
      exposed += !inside;
      const std::size_t i = std::size_t(y) * W + x;
      mask[i] = mask[i] && inside;
      compared += mask[i];
    }
  const std::size_t over2 = count_differing(warped, b, 2, &mask);
  const int worst = max_difference(warped, b, &mask);
  INFO(compared << " pixels compared, " << over2 << " differ by more than 2, at most by " << worst << "; "
                << exposed << " newly exposed border pixels");
  CHECK(compared > std::size_t(W) * Hh / 2);
  CHECK(double(over2) < 0.001 * double(compared));
  CHECK(worst <= 6);
  // The newly exposed border, counted independently of H: display rays (camera B) that miss A's image.
  std::size_t missing = 0;
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::dvec3 ray = cb.ray_direction({x + 0.5, y + 0.5});
      const auto s = ca.projection.to_pixel(glm::dvec3(ca.view() * glm::dvec4(ray, 0.0)));
      missing += !(s && s->x >= 1.0 && s->y >= 1.0 && s->x <= W - 1.0 && s->y <= Hh - 1.0);
    }
  CHECK(exposed == missing);
}

TEST_CASE("The rotational warp leaves the expansion of a forward move uncorrected", "[render]") {
  // The sphere (radius 1, centred on the axis at distance D) images as a disc of radius f/sqrt(D² − 1).
  // Moving the eye 5 cm forward grows it; the rotational warp, with no rotation, is the identity, and
  // keeps the disc of the old distance: the expansion f·(1/sqrt(D_b² − 1) − 1/sqrt(D_a² − 1)) remains.
  const int W = 600, Hh = 600;
  const double f = 300, Da = 1.5, Db = 1.45;
  const Projection projection = symmetric_projection(W, Hh);
  const Camera ca = camera_at(kIdentity, projection), cb = camera_at(kIdentity, projection, {0.0, 0.0, Db});
  const glm::dmat3 H = timewarp_homography(projection, kIdentity, kIdentity);  // both eyes look along -Z
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) CHECK_THAT(H[c][r], WithinAbs(c == r ? 1.0 : 0.0, 1e-15));
  const Scene& scene = test::spec_scene(158, false);
  ColorImage warped(W, Hh);
  rotational_warp(render_frame(scene, ca, W, Hh), H, warped, Border::black);
  const ColorImage b = render_frame(scene, cb, W, Hh);
  const auto disc_radius = [&](const ColorImage& img) {
    return std::sqrt(check_values(img, scene.clear_color).coverage * W * Hh / kPi);
  };
  const double ra = f / std::sqrt(Da * Da - 1), rb = f / std::sqrt(Db * Db - 1);
  INFO("disc radius: warped " << disc_radius(warped) << " (closed form " << ra << "), re-rendered "
                              << disc_radius(b) << " (closed form " << rb << ")");
  CHECK_THAT(disc_radius(warped), WithinAbs(ra, 0.5));
  CHECK_THAT(disc_radius(b), WithinAbs(rb, 0.5));
  CHECK(disc_radius(b) - disc_radius(warped) > 0.9 * (rb - ra));
}

TEST_CASE("A guard band sized for a rotation holds every pixel the warp reads for rotations up to it",
          "[render]") {
  const double max_deg = GENERATE(0.0, 2.0, 10.0);
  const Projection display = symmetric_projection(270, 300);
  const GuardBand band = guard_band(display, max_deg);
  // Yaw alone needs f·(tan(α + θ) − tan α) at the left and right sides, α the half-width angle.
  const double f = 150, alpha = std::atan(135.0 / 150.0);
  const double yaw_reach = f * (std::tan(alpha + deg_to_rad(max_deg)) - std::tan(alpha));
  INFO(max_deg << " deg: band " << band.left << " " << band.right << " " << band.bottom << " " << band.top
               << ", yaw alone " << yaw_reach);
  CHECK(band.left >= yaw_reach - 1e-9);
  CHECK(band.right >= yaw_reach - 1e-9);
  CHECK(double(band.max_side()) <= 1.5 * yaw_reach + 1.0);
  if (max_deg == 0.0) CHECK(band.max_side() == 0);
  // A head at 200 °/s over a horizon of max_deg/200 s turns by max_deg.
  CHECK(guard_band_for_motion(display, 200.0, max_deg / 200.0).max_side() == band.max_side());
  // The grown render's frustum: its edges lie margin pixels further out at the display's pixel density.
  const Projection grown = display.with_guard_band(band.max_side());
  CHECK_THAT(std::tan(grown.fov().angle_right), WithinRel((135.0 + band.max_side()) / 150.0, 1e-12));
  // A white guard-banded render warped by random rotations of up to the angle: no border pixel shows.
  const int margin = band.max_side();
  const Projection rendered = display.with_guard_band(margin);
  const ColorImage white(rendered.width(), rendered.height(), Rgba8(255, 255, 255, 255));
  ColorImage out(display.width(), display.height());
  RandomStream rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    const glm::dvec3 axis = glm::normalize(glm::dvec3(rng.normal(), rng.normal(), rng.normal()));
    const Quat q = quat_from_axis_angle(axis, deg_to_rad(max_deg) * rng.uniform(0.5, 1.0));
    rotational_warp(white, guard_band_offset(timewarp_homography(display, kIdentity, q), margin), out,
                    Border::black);
    std::size_t not_white = 0;
    for (const Rgba8 p : out.pixels) not_white += p != Rgba8(255, 255, 255, 255);
    CHECK(not_white == 0);
  }
}

TEST_CASE("At a 170 degree field of view and a large turn the warp reads no NaN and no wrapped coordinates",
          "[render]") {
  // Tangents up to tan(85°) ≈ 11.4; a 40° yaw turns part of the display behind the rendered eye.
  const double yaw_deg = GENERATE(20.0, 40.0, 100.0);
  const int W = 341, Hh = 341;
  const double edge = deg_to_rad(85.0);
  const Projection projection(Fov{-edge, edge, edge, -edge}, W, Hh);
  const glm::dmat3 H =
      timewarp_homography(projection, kIdentity, quat_from_yaw_pitch_roll(deg_to_rad(yaw_deg), 0, 0));
  const ColorImage white(W, Hh, Rgba8(255, 255, 255, 255));
  ColorImage out(W, Hh);
  rotational_warp(white, H, out, Border::black);
  std::size_t wrong = 0, black = 0;
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      // Where the direction is behind the rendered eye or more than a texel outside: black; more than a
      // texel inside: white. The fixed-point kernel may differ only within a texel of the edge.
      const glm::dvec3 s = H * glm::dvec3(x + 0.5, y + 0.5, 1.0);
      const glm::dvec2 q = glm::dvec2(s) / s.z;
      const bool behind = !(s.z > 0);
      const bool outside = behind || q.x < -0.5 || q.y < -0.5 || q.x > W + 0.5 || q.y > Hh + 0.5;
      const bool inside = !behind && q.x > 1.5 && q.y > 1.5 && q.x < W - 1.5 && q.y < Hh - 1.5;
      const Rgba8 p = out.at(x, y);
      black += p == Rgba8(0, 0, 0, 255);
      if (outside && p != Rgba8(0, 0, 0, 255)) ++wrong;
      if (inside && p != Rgba8(255, 255, 255, 255)) ++wrong;
    }
  INFO("yaw " << yaw_deg << ": " << black << " black pixels");
  CHECK(wrong == 0);
  CHECK(black > 0);
}

TEST_CASE("The rotational warp leaves the parallax of a sideways or vertical move uncorrected", "[render]") {
  // Moving the eye by (dx, dy) with no rotation: H is the identity, and every scene point at depth d keeps
  // its displacement f·dx/d horizontally (f·dy/d vertically), opposite to the move, nearer points more.
  const glm::dvec3 move =
      GENERATE(glm::dvec3(0.02, 0.0, 0.0), glm::dvec3(0.0, -0.01, 0.0), glm::dvec3(0.005, 0.03, 0.0));
  const int W = 600, Hh = 600;
  const double f = 300;
  const Projection projection = symmetric_projection(W, Hh);
  const glm::dvec3 eye(0.0, 0.0, 1.5);
  const Camera ca = camera_at(kIdentity, projection, eye), cb = camera_at(kIdentity, projection, eye + move);
  const glm::dmat3 H = timewarp_homography(projection, kIdentity, kIdentity);
  const Scene& scene = test::spec_scene(50, false);
  double nearest = 0;
  for (const Vertex& v : scene.objects[0].mesh.vertices) {
    const glm::dvec3 world(scene.objects[0].model * glm::dvec4(glm::dvec3(v.position), 1.0));
    const auto pa = project(ca, world), pb = project(cb, world);
    REQUIRE(pa);
    REQUIRE(pb);
    const double d = eye.z - world.z;  // depth in front of eye A (both look along -Z)
    const glm::dvec2 residual = apply_homography(H, *pb) - *pa;
    CHECK_THAT(residual.x, WithinAbs(-f * move.x / d, 1e-9));
    CHECK_THAT(residual.y, WithinAbs(-f * move.y / d, 1e-9));
    nearest = std::max(nearest, glm::length(residual));
  }
  CHECK(nearest > 1.0);  // pixels: not negligible for a move of a centimetre or two
}
