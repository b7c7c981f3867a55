#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/positional_warp.h"
#include "render/warp_accuracy.h"
#include "render_test_support.h"

using namespace mtp;
using namespace mtp::render;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::render::test::symmetric_projection;

namespace {

constexpr double kNear = 0.1, kFar = 100.0;

Camera camera_at(const Projection& projection, const glm::dvec3& position) {
  return eye_camera(Pose{Quat(1.0, 0.0, 0.0, 0.0), position}, glm::dvec3(0.0), projection, kNear, kFar);
}

DepthImage flat_depth(int width, int height, double d) {
  return {width, height,
          std::vector<float>(static_cast<std::size_t>(width) * height,
                             static_cast<float>(window_depth(d, kNear, kFar)))};
}

}  // namespace

TEST_CASE("The image difference of a uniform offset is that offset, with the PSNR of its square",
          "[render]") {
  const ColorImage a(40, 30, Rgba8(100, 50, 20, 255));
  ColorImage b = a;
  CHECK(image_difference(a, b).mean_abs == 0.0);
  CHECK(std::isinf(image_difference(a, b).psnr_db));
  for (Rgba8& p : b.pixels) p.r = static_cast<std::uint8_t>(p.r + 6);  // R off by 6: MSE 36 / 3 = 12
  const ImageDifference d = image_difference(a, b);
  CHECK(d.pixels == a.pixels.size());
  CHECK_THAT(d.mean_abs, WithinRel(2.0, 1e-12));
  CHECK_THAT(d.psnr_db, WithinRel(10.0 * std::log10(255.0 * 255.0 / 12.0), 1e-12));
}

TEST_CASE("A sideways move displaces every point of a fronto-parallel plane by f times dx over d unwarped",
          "[render]") {
  constexpr int W = 81, H = 61;
  constexpr double d = 2.0, dx = 0.05;
  const double shift = (H / 2.0) * dx / d;
  const Projection projection = symmetric_projection(W, H);
  const Camera a = camera_at(projection, {0.0, 0.0, 1.5}), b = camera_at(projection, {dx, 0.0, 1.5});
  const DepthImage depth = flat_depth(W, H, d);
  for (const WarpKind kind : {WarpKind::none, WarpKind::rotational}) {
    const Displacement s = scene_point_displacement(kind, depth, a, depth, b);
    CHECK(s.points > std::size_t(W - 2) * H);  // all but the columns the rendered view did not see
    CHECK_THAT(s.mean_px, WithinAbs(shift, 1e-4));
    CHECK_THAT(s.max_px, WithinAbs(shift, 1e-4));
  }
  // The positional warp moves each pixel by the shift, then its splat rounds to a pixel centre.
  const Displacement p = scene_point_displacement(WarpKind::positional, depth, a, depth, b);
  CHECK(p.max_px <= 1.0);
  // No motion: nothing moves.
  const Displacement still = scene_point_displacement(WarpKind::positional, depth, a, depth, a);
  CHECK(still.max_px == 0.0);
}

TEST_CASE("Pixels near a depth step are kept out of the measurement and the rest kept in", "[render]") {
  constexpr int W = 40, H = 20, step = 20, margin = 2;
  DepthImage depth = flat_depth(W, H, 1.0);
  const auto far = static_cast<float>(window_depth(3.0, kNear, kFar));
  for (int y = 0; y < H; ++y)
    for (int x = step; x < W; ++x) depth.depth[static_cast<std::size_t>(y) * W + x] = far;
  const std::vector<bool> mask = away_from_depth_edges(depth, kNear, kFar, margin);
  for (int y = margin; y < H - margin; ++y)
    for (int x = margin; x < W - margin; ++x) {
      INFO("pixel " << x << ", " << y);
      CHECK(mask[static_cast<std::size_t>(y) * W + x] == (std::abs(x - step + 0.5) > margin));
    }
}
