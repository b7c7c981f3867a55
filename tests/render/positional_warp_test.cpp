#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

#include "render/positional_warp.h"
#include "render/rasterizer.h"
#include "render/rotational_warp.h"
#include "render/scene.h"
#include "render/warp_accuracy.h"
#include "render_test_support.h"

using namespace mtp;
using namespace mtp::render;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::render::test::blob_image;
using mtp::render::test::centroid;
using mtp::render::test::symmetric_projection;

namespace {

const Quat kIdentity(1.0, 0.0, 0.0, 0.0);
constexpr double kNear = 0.1, kFar = 100.0;
constexpr int kW = 540, kH = 600;  // rendered test frames: half the spec's size each way
const glm::dvec3 kSpecEye(0.0, 0.0, 1.5);
const Rgba8 kWall(40, 80, 200, 255), kNearColour(220, 30, 30, 255);

Camera camera_at(const Projection& projection, const glm::dvec3& position, const Quat& q = kIdentity) {
  return eye_camera(Pose{q, position}, glm::dvec3(0.0), projection, kNear, kFar);
}

struct Frame {
  ColorImage colour;
  DepthImage depth;
};

Frame render_with_depth(const Scene& scene, const Camera& camera) {
  Framebuffer fb(camera.projection.width(), camera.projection.height());
  fb.clear(scene.clear_color);
  draw(scene, camera, fb);
  return {fb.resolve(), fb.depth_image()};
}

const Scene& backdrop() {
  static const Scene scene = backdrop_scene(50);
  return scene;
}

// A frame of `colour` whose every pixel lies at view depth d.
Frame flat_frame(ColorImage colour, double d) {
  const auto w = static_cast<float>(window_depth(d, kNear, kFar));
  DepthImage depth{colour.width, colour.height, std::vector<float>(colour.pixels.size(), w)};
  return {std::move(colour), std::move(depth)};
}

std::size_t holes_in(const PositionalWarpResult& r, int x0, int y0, int x1, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      n += r.hole[static_cast<std::size_t>(y) * r.colour.width + x] != HoleKind::none;
  return n;
}

}  // namespace

TEST_CASE("View depth read back from window depth is the distance the clip matrix projected", "[render]") {
  const double d = GENERATE(0.1, 0.5, 1.5, 4.0, 37.0, 100.0);
  const Projection projection = symmetric_projection(64, 48);
  const glm::dvec4 clip = projection.clip_matrix(kNear, kFar) * glm::dvec4(0.2, -0.1, -d, 1.0);
  const double w = 0.5 * (clip.z / clip.w + 1.0);
  INFO("depth " << d << " m, window depth " << w);
  CHECK_THAT(view_depth(w, kNear, kFar), WithinRel(d, 1e-9));
  CHECK_THAT(window_depth(d, kNear, kFar), WithinAbs(w, 1e-12));
}

TEST_CASE("With no motion the positional warp reproduces the rendered frame exactly and opens no holes",
          "[render]") {
  const Splat splat = GENERATE(Splat::point, Splat::footprint_2x2);
  const Camera cam = camera_at(symmetric_projection(kW, kH), kSpecEye);
  const Frame f = render_with_depth(backdrop(), cam);
  const PositionalWarpResult r = positional_warp(f.colour, f.depth, cam, cam, {splat, HoleFill::black});
  CHECK(r.holes() == 0);
  CHECK(count_differing(r.colour, f.colour, 0) == 0);
  for (std::size_t i = 0; i < f.depth.depth.size(); i += 97) {
    const float w = f.depth.depth[i];
    if (w < 1.0f)
      CHECK_THAT(r.depth[i], WithinRel(view_depth(w, kNear, kFar), 1e-5));
    else
      CHECK(std::isinf(r.depth[i]));
  }
}

TEST_CASE("A pure rotation moves every pixel as the rotational warp's homography does, at any depth",
          "[render]") {
  const double depth = GENERATE(0.3, 2.0, 50.0, std::numeric_limits<double>::infinity());
  const Projection projection = symmetric_projection(kW, kH);
  const Quat displayed = quat_from_yaw_pitch_roll(deg_to_rad(4.0), deg_to_rad(-2.0), deg_to_rad(3.0));
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye, displayed);
  const glm::dmat3 H_inv = glm::inverse(timewarp_homography(projection, kIdentity, displayed));
  for (const glm::dvec2 p : {glm::dvec2(0.5, 0.5), glm::dvec2(270.0, 300.0), glm::dvec2(539.5, 10.25),
                             glm::dvec2(100.75, 599.5)}) {
    const auto r = reproject(rendered, target, p, depth);
    REQUIRE(r);
    const glm::dvec2 want = apply_homography(H_inv, p);
    INFO("depth " << depth << ", pixel " << p.x << ", " << p.y);
    CHECK_THAT(r->pixel.x, WithinAbs(want.x, 1e-6));
    CHECK_THAT(r->pixel.y, WithinAbs(want.y, 1e-6));
  }
}

TEST_CASE("A pure rotation of a rendered frame agrees with the rotational warp up to resampling",
          "[render]") {
  const Projection projection = symmetric_projection(kW, kH);
  const Quat displayed = quat_from_yaw_pitch_roll(deg_to_rad(3.0), deg_to_rad(-1.5), deg_to_rad(1.0));
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye, displayed);
  const Frame f = render_with_depth(backdrop(), rendered);
  const glm::dmat3 H = timewarp_homography(projection, kIdentity, displayed);
  ColorImage rotated(kW, kH);
  rotational_warp(f.colour, H, rotated, Border::black);
  const PositionalWarpResult r = positional_warp(f.colour, f.depth, rendered, target);
  // The 2×2 footprint closes every crack of the resampling: the only holes are where H sends a display
  // pixel outside the rendered image (within the footprint's one pixel at that border).
  std::size_t outside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const glm::dvec2 s = apply_homography(H, {x + 0.5, y + 0.5});
      outside += !(s.x >= 0 && s.y >= 0 && s.x < kW && s.y < kH);
    }
  INFO("outside holes " << r.outside_holes << ", pixels H sends outside " << outside);
  CHECK(r.disocclusion_holes == 0);
  CHECK(std::abs(double(r.outside_holes) - double(outside)) <= 2.0 * (kW + kH));
  // Nearest-pixel splats against bilinear sampling: the same image but for sub-pixel resampling.
  std::vector<bool> mask(static_cast<std::size_t>(kW) * kH);
  std::vector<bool> away = away_from_depth_edges(f.depth, kNear, kFar, 2);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = r.hole[i] == HoleKind::none && away[i];
  const ImageDifference diff = image_difference(r.colour, rotated, &mask);
  INFO("mean |difference| " << diff.mean_abs << " over " << diff.pixels << " pixels, PSNR " << diff.psnr_db);
  CHECK(diff.pixels > mask.size() / 2);
  CHECK(diff.mean_abs < 3.0);
  CHECK(diff.psnr_db > 25.0);
}

TEST_CASE("A sideways move shifts a fronto-parallel plane at depth d by f times dx over d pixels",
          "[render]") {
  const double d = GENERATE(0.5, 2.0);
  const double dx = GENERATE(0.01, 0.03);
  constexpr int W = 201, H = 151;
  const double f = H / 2.0;  // 90° vertical field of view
  const Projection projection = symmetric_projection(W, H);
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye + glm::dvec3(dx, 0.0, 0.0));
  const glm::dvec2 centre(100.5, 75.5);
  const double shift = f * dx / d;  // the eye moves right: the plane moves left
  const auto r = reproject(rendered, target, centre, d);
  REQUIRE(r);
  CHECK_THAT(r->pixel.x, WithinAbs(centre.x - shift, 1e-9));
  CHECK_THAT(r->pixel.y, WithinAbs(centre.y, 1e-9));
  CHECK_THAT(r->depth, WithinAbs(d, 1e-12));

  const Frame f0 = flat_frame(blob_image(W, H, centre), d);
  const PositionalWarpResult out =
      positional_warp(f0.colour, f0.depth, rendered, target, {Splat::point, HoleFill::black});
  const glm::dvec2 c = centroid(out.colour, centre - glm::dvec2(shift, 0.0), 8);
  INFO("depth " << d << " m, dx " << dx << " m: blob at " << c.x << ", expected " << centre.x - shift);
  CHECK_THAT(c.x, WithinAbs(centre.x - shift, 0.5));  // one-pixel splats round to a pixel
  CHECK_THAT(c.y, WithinAbs(centre.y, 1e-9));
  // Source column x lands in output column floor(x + 0.5 − shift): the last columns see nothing, and the
  // rendered view never saw what they show.
  const int empty_columns = W - 1 - static_cast<int>(std::floor(W - 0.5 - shift));
  CHECK(out.disocclusion_holes == 0);
  CHECK(out.outside_holes == static_cast<std::size_t>(empty_columns) * H);
}

TEST_CASE("A near square in front of a far wall opens a disocclusion gap of f dx (1/d_near minus 1/d_far)",
          "[render]") {
  const double dx = GENERATE(0.01, 0.02, 0.05);
  const HoleFill fill = GENERATE(HoleFill::background, HoleFill::black);
  constexpr int W = 301, H = 201, x0 = 120, x1 = 180, y0 = 80, y1 = 120;
  constexpr double d_near = 0.5, d_far = 4.0;
  const double f = H / 2.0;
  const Projection projection = symmetric_projection(W, H);
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye + glm::dvec3(dx, 0.0, 0.0));
  Frame fr = flat_frame(ColorImage(W, H, kWall), d_far);
  const auto w_near = static_cast<float>(window_depth(d_near, kNear, kFar));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      fr.colour.at(x, y) = kNearColour;
      fr.depth.depth[static_cast<std::size_t>(y) * W + x] = w_near;
    }
  const PositionalWarpResult out =
      positional_warp(fr.colour, fr.depth, rendered, target, {Splat::point, fill});
  const double gap = f * dx * (1.0 / d_near - 1.0 / d_far);
  for (int y = 0; y < H; ++y) {
    std::size_t disoccluded = 0;
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      if (out.hole[i] != HoleKind::disocclusion) continue;
      ++disoccluded;
      const Rgba8 want = fill == HoleFill::background ? kWall : Rgba8(0, 0, 0, 255);
      CHECK(out.colour.at(x, y) == want);
    }
    INFO("row " << y << ": " << disoccluded << " disoccluded pixels, the closed form " << gap);
    if (y >= y0 && y < y1)
      CHECK(std::abs(double(disoccluded) - gap) <= 1.0);
    else
      CHECK(disoccluded == 0);
  }
  // The 2×2 footprint narrows the gap by at most its one pixel from each side.
  const PositionalWarpResult closed =
      positional_warp(fr.colour, fr.depth, rendered, target, {Splat::footprint_2x2, fill});
  std::size_t row_holes = 0;
  for (int x = 0; x < W; ++x)
    row_holes += closed.hole[static_cast<std::size_t>(y0 + 1) * W + x] == HoleKind::disocclusion;
  CHECK(double(row_holes) >= gap - 3.0);
  CHECK(double(row_holes) <= gap + 1.0);
}

TEST_CASE("Moving towards a plane expands it, and the 2x2 footprint closes the cracks of one-pixel splats",
          "[render]") {
  constexpr int W = 201, H = 201;
  constexpr double d = 1.0, dz = 0.1;
  const Projection projection = symmetric_projection(W, H);
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye - glm::dvec3(0.0, 0.0, dz));
  // Expansion about the principal point by d / (d − dz).
  const auto r = reproject(rendered, target, {150.5, 100.5}, d);
  REQUIRE(r);
  CHECK_THAT(r->pixel.x, WithinAbs(100.5 + 50.0 * d / (d - dz), 1e-9));
  const Frame fr = flat_frame(blob_image(W, H, {100.5, 100.5}), d);
  const PositionalWarpResult point =
      positional_warp(fr.colour, fr.depth, rendered, target, {Splat::point, HoleFill::background});
  const PositionalWarpResult footprint =
      positional_warp(fr.colour, fr.depth, rendered, target, {Splat::footprint_2x2, HoleFill::background});
  const std::size_t cracks_point = holes_in(point, W / 4, H / 4, 3 * W / 4, 3 * H / 4);
  const std::size_t cracks_footprint = holes_in(footprint, W / 4, H / 4, 3 * W / 4, 3 * H / 4);
  INFO("interior holes: one-pixel " << cracks_point << ", 2x2 footprint " << cracks_footprint);
  CHECK(cracks_point > 0);
  CHECK(cracks_footprint == 0);
  CHECK(footprint.holes() == 0);  // expansion pushes the plane past every border: nothing is outside
}

TEST_CASE(
    "Against re-rendering a few centimetres away scene points land within a pixel and the image "
    "differs little outside the holes",
    "[render]") {
  const Projection projection = symmetric_projection(kW, kH);
  const glm::dvec3 move(0.03, 0.01, -0.02);
  const Quat turned = quat_from_yaw_pitch_roll(deg_to_rad(2.0), deg_to_rad(1.0), 0.0);
  const Camera a = camera_at(projection, kSpecEye), b = camera_at(projection, kSpecEye + move, turned);
  const Frame fa = render_with_depth(backdrop(), a), fb = render_with_depth(backdrop(), b);
  const PositionalWarpResult r = positional_warp(fa.colour, fa.depth, a, b);
  const std::vector<bool> away = away_from_depth_edges(fb.depth, kNear, kFar, 2);
  const Displacement pos = scene_point_displacement(WarpKind::positional, fa.depth, a, fb.depth, b, &away);
  const Displacement rot = scene_point_displacement(WarpKind::rotational, fa.depth, a, fb.depth, b, &away);
  INFO("positional: mean " << pos.mean_px << " px, p99 " << pos.p99_px << ", max " << pos.max_px << " over "
                           << pos.points << " points; rotational: mean " << rot.mean_px << ", max "
                           << rot.max_px);
  CHECK(pos.points > away.size() / 2);
  // Between pixel centres (the splat's pixel and the pixel that shows the point): 0, 1 or √2 pixels.
  CHECK(pos.mean_px < 0.25);
  CHECK(pos.p99_px <= 1.0);
  CHECK(pos.max_px <= std::sqrt(2.0) + 1e-9);
  // The rotation alone leaves the translation's parallax: 3 cm at 0.5–4 m is several pixels.
  CHECK(rot.mean_px > 2.0);
  std::vector<bool> mask(away.size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = away[i] && r.hole[i] == HoleKind::none;
  const ImageDifference diff = image_difference(r.colour, fb.colour, &mask);
  const ImageDifference stale = image_difference(fa.colour, fb.colour, &mask);
  INFO("mean |difference| " << diff.mean_abs << " (stale " << stale.mean_abs << "), PSNR " << diff.psnr_db
                            << "; holes " << r.hole_fraction() << " (disocclusion " << r.disocclusion_holes
                            << ", outside " << r.outside_holes << ")");
  CHECK(diff.mean_abs < 4.0);
  CHECK(diff.mean_abs < 0.25 * stale.mean_abs);
  CHECK(r.hole_fraction() < 0.05);
  CHECK(r.disocclusion_holes > 0);  // the sphere uncovers the wall
}

TEST_CASE(
    "A move upwards leaves the top rows outside the rendered view, counted as outside and filled from "
    "below",
    "[render]") {
  const double dy = GENERATE(0.01, 0.04);
  constexpr int W = 151, H = 201;
  constexpr double d = 2.0;
  const double f = H / 2.0;
  const Projection projection = symmetric_projection(W, H);
  const Camera rendered = camera_at(projection, kSpecEye),
               target = camera_at(projection, kSpecEye + glm::dvec3(0.0, dy, 0.0));
  const Frame fr = flat_frame(ColorImage(W, H, kWall), d);
  const PositionalWarpResult out =
      positional_warp(fr.colour, fr.depth, rendered, target, {Splat::point, HoleFill::background});
  const double shift = f * dy / d;  // the eye moves up: the plane moves down
  const int empty_rows = H - 1 - static_cast<int>(std::floor(H - 0.5 - shift));
  INFO("dy " << dy << " m: shift " << shift << " px, " << empty_rows << " rows see nothing");
  CHECK(empty_rows >= 1);
  CHECK(out.disocclusion_holes == 0);
  CHECK(out.outside_holes == static_cast<std::size_t>(empty_rows) * W);
  for (int y = H - empty_rows; y < H; ++y) CHECK(out.colour.at(W / 2, y) == kWall);
}
