#include "render/rotational_warp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

#include "render/warp_kernels.h"

namespace mtp::render {

namespace {

// Diagonal (1, 1, −1): OpenXR view directions (−z forward) to K's frame (+z forward) and back.
const glm::dmat3 kFlipZ(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);

constexpr int kGuardSamplesPerSide = 64;  // display border points per side for the guard band

}  // namespace

glm::dmat3 intrinsic_matrix(const Projection& projection) {
  // to_pixel: x_px = (tx − tan l)·W/(tan r − tan l) with tx = x/(−z); likewise y. Read the scale and
  // offset off the projection itself so K is its exact affine map of tangents to pixels.
  const auto origin = projection.to_pixel({0.0, 0.0, -1.0});
  const auto unit_x = projection.to_pixel({1.0, 0.0, -1.0});
  const auto unit_y = projection.to_pixel({0.0, 1.0, -1.0});
  glm::dmat3 K(1.0);  // K[column][row]
  K[0][0] = unit_x->x - origin->x;
  K[1][1] = unit_y->y - origin->y;
  K[2][0] = origin->x;
  K[2][1] = origin->y;
  return K;
}

glm::dmat3 rotation_homography(const glm::dmat3& K, const glm::dmat3& R) {
  return K * R * glm::inverse(K);
}

glm::dmat3 timewarp_homography(const Projection& projection, const Quat& rendered, const Quat& displayed) {
  // A display-eye direction v goes to the world as displayed·v and into the rendered eye as
  // rendered⁻¹·displayed·v.
  const glm::dmat3 rendered_from_displayed = glm::mat3_cast(glm::conjugate(rendered) * displayed);
  return rotation_homography(intrinsic_matrix(projection), kFlipZ * rendered_from_displayed * kFlipZ);
}

glm::dvec2 apply_homography(const glm::dmat3& H, const glm::dvec2& p) {
  const glm::dvec3 s = H * glm::dvec3(p, 1.0);
  return glm::dvec2(s) / s.z;
}

void rotational_warp(const ColorImage& src, const glm::dmat3& H, ColorImage& dst, Border border,
                     Kernel kernel) {
  if (&src == &dst) throw std::invalid_argument("rotational_warp: dst must not be src");
  if (src.width < 1 || src.height < 1) throw std::invalid_argument("rotational_warp: empty source image");
  const detail::KernelSource source{src.pixels.data(), src.width, src.height, border == Border::black};
  for (int y = 0; y < dst.height; ++y) {
    // The row's start in double (rows do not drift), then s = start + x·(H's first column) in float.
    const glm::dvec3 start = H * glm::dvec3(0.5, y + 0.5, 1.0);
    const detail::WarpRow row{static_cast<float>(start.x), static_cast<float>(start.y),
                              static_cast<float>(start.z), static_cast<float>(H[0][0]),
                              static_cast<float>(H[0][1]), static_cast<float>(H[0][2])};
    auto* out = reinterpret_cast<std::uint32_t*>(dst.pixels.data() + static_cast<std::size_t>(y) * dst.width);
    if (kernel == Kernel::simd)
      detail::warp_row_simd(source, row, out, dst.width);
    else
      detail::warp_row_scalar(source, row, out, dst.width);
  }
}

int GuardBand::max_side() const {
  return std::max({left, right, bottom, top});
}

GuardBand guard_band(const Projection& display, double max_rotation_deg) {
  if (!(max_rotation_deg >= 0.0 && max_rotation_deg < 90.0))
    throw std::invalid_argument("guard_band: the rotation must lie in [0, 90) degrees, got " +
                                std::to_string(max_rotation_deg));
  const double W = display.width(), Hh = display.height();
  std::array<glm::dvec3, 26> axes{};
  std::size_t n = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i != 0 || j != 0 || k != 0) axes[n++] = glm::normalize(glm::dvec3(i, j, k));
  double left = 0, right = 0, bottom = 0, top = 0;
  const double angle = deg_to_rad(max_rotation_deg);
  for (const glm::dvec3& axis : axes) {
    const glm::dmat3 H =
        timewarp_homography(display, Quat(1.0, 0.0, 0.0, 0.0), quat_from_axis_angle(axis, angle));
    for (int side = 0; side < 4; ++side)
      for (int i = 0; i <= kGuardSamplesPerSide; ++i) {
        const double t = double(i) / kGuardSamplesPerSide;
        const glm::dvec2 p = side == 0   ? glm::dvec2(0.0, t * Hh)
                             : side == 1 ? glm::dvec2(W, t * Hh)
                             : side == 2 ? glm::dvec2(t * W, 0.0)
                                         : glm::dvec2(t * W, Hh);
        const glm::dvec3 s = H * glm::dvec3(p, 1.0);
        if (!(s.z > 0.0))
          throw std::invalid_argument("guard_band: a rotation of " + std::to_string(max_rotation_deg) +
                                      " degrees turns the display past the rendered eye's horizon");
        const glm::dvec2 q = glm::dvec2(s) / s.z;
        left = std::max(left, -q.x);
        right = std::max(right, q.x - W);
        bottom = std::max(bottom, -q.y);
        top = std::max(top, q.y - Hh);
      }
  }
  // Rounded up; a reach within 1e-9 pixel of an edge is the edge (rotation 0 needs no band).
  const auto side_pixels = [](double reach) {
    return static_cast<int>(std::ceil(std::max(0.0, reach - 1e-9)));
  };
  return {side_pixels(left), side_pixels(right), side_pixels(bottom), side_pixels(top)};
}

GuardBand guard_band_for_motion(const Projection& display, double angular_speed_deg_per_s, double horizon_s) {
  return guard_band(display, std::abs(angular_speed_deg_per_s) * std::abs(horizon_s));
}

glm::dmat3 guard_band_offset(const glm::dmat3& H, int margin) {
  glm::dmat3 T(1.0);
  T[2][0] = margin;
  T[2][1] = margin;
  return T * H;
}

}  // namespace mtp::render
