#include "render/warp_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

#include "render/positional_warp.h"
#include "render/rotational_warp.h"

namespace mtp::render {

namespace {

constexpr double kP99 = 0.99;

// Eye-space point of pixel coordinates p at view depth d (tangents of K⁻¹p, z = −1, times d).
glm::dvec3 eye_point(const glm::dmat3& K_inv, const glm::dvec2& p, double d) {
  const glm::dvec3 t = K_inv * glm::dvec3(p, 1.0);
  return d * glm::dvec3(t.x, t.y, -1.0);
}

}  // namespace

Displacement scene_point_displacement(WarpKind warp, const DepthImage& rendered_depth, const Camera& rendered,
                                      const DepthImage& target_depth, const Camera& target,
                                      const std::vector<bool>* mask) {
  const int W = target.projection.width(), H = target.projection.height();
  const int sw = rendered.projection.width(), sh = rendered.projection.height();
  if (target_depth.width != W || target_depth.height != H || rendered_depth.width != sw ||
      rendered_depth.height != sh)
    throw std::invalid_argument("scene_point_displacement: depth images must have their cameras' sizes");
  const glm::dmat3 Kt_inv = glm::inverse(intrinsic_matrix(target.projection));
  const glm::dmat4 rendered_from_target = rendered.view() * target.world_from_eye;
  const glm::dmat3 H_inv = glm::inverse(
      timewarp_homography(rendered.projection, glm::quat_cast(glm::dmat3(rendered.world_from_eye)),
                          glm::quat_cast(glm::dmat3(target.world_from_eye))));
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      if ((mask && !(*mask)[i]) || !(target_depth.depth[i] < 1.0f)) continue;
      const glm::dvec2 q(x + 0.5, y + 0.5);
      const double dq = view_depth(target_depth.depth[i], target.near, target.far);
      const glm::dvec3 X = glm::dvec3(rendered_from_target * glm::dvec4(eye_point(Kt_inv, q, dq), 1.0));
      const auto p = rendered.projection.to_pixel(X);
      if (!p || p->x < 0 || p->y < 0 || p->x >= sw || p->y >= sh) continue;
      const int px = static_cast<int>(p->x), py = static_cast<int>(p->y);
      const float w = rendered_depth.depth[static_cast<std::size_t>(py) * sw + px];
      if (!(w < 1.0f)) continue;
      const double dp = view_depth(w, rendered.near, rendered.far);
      // Another surface at p in the rendered frame: X hidden there, or only part of a pixel at a silhouette.
      if (std::abs(dp + X.z) > -X.z * kVisibleDepthTolerance) continue;
      glm::dvec2 shown = *p;
      if (warp == WarpKind::rotational) {
        shown = apply_homography(H_inv, *p);
      } else if (warp == WarpKind::positional) {
        const auto r = reproject(rendered, target, glm::dvec2(px + 0.5, py + 0.5), dp);
        if (!r) continue;
        shown = glm::floor(r->pixel) + 0.5;
      }
      d.push_back(glm::length(shown - q));
    }
  Displacement out;
  out.points = d.size();
  if (d.empty()) return out;
  double sum = 0;
  for (double v : d) sum += v;
  out.mean_px = sum / static_cast<double>(d.size());
  const auto k = static_cast<std::size_t>(kP99 * static_cast<double>(d.size() - 1));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  out.p99_px = d[k];
  out.max_px = *std::max_element(d.begin(), d.end());
  return out;
}

std::vector<bool> away_from_depth_edges(const DepthImage& depth, double near, double far, int margin,
                                        double relative) {
  const int W = depth.width, H = depth.height;
  std::vector<double> d(depth.depth.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = depth.depth[i] < 1.0f ? view_depth(depth.depth[i], near, far)
                                 : std::numeric_limits<double>::infinity();
  std::vector<bool> mask(d.size(), false);
  for (int y = margin; y < H - margin; ++y)
    for (int x = margin; x < W - margin; ++x) {
      const double c = d[static_cast<std::size_t>(y) * W + x];
      bool flat = true;
      for (int dy = -margin; dy <= margin && flat; ++dy)
        for (int dx = -margin; dx <= margin && flat; ++dx) {
          const double e = d[static_cast<std::size_t>(y + dy) * W + x + dx];
          flat = std::isinf(c) ? std::isinf(e) : !std::isinf(e) && std::abs(e - c) <= relative * c;
        }
      mask[static_cast<std::size_t>(y) * W + x] = flat;
    }
  return mask;
}

ImageDifference image_difference(const ColorImage& a, const ColorImage& b, const std::vector<bool>* mask) {
  if (a.width != b.width || a.height != b.height || (mask && mask->size() != a.pixels.size()))
    throw std::invalid_argument("image_difference: sizes differ");
  double abs_sum = 0, sq_sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (mask && !(*mask)[i]) continue;
    for (int c = 0; c < 3; ++c) {
      const double e = double(a.pixels[i][c]) - double(b.pixels[i][c]);
      abs_sum += std::abs(e);
      sq_sum += e * e;
    }
    ++n;
  }
  ImageDifference out;
  out.pixels = n;
  if (n == 0) return out;
  out.mean_abs = abs_sum / (3.0 * static_cast<double>(n));
  const double mse = sq_sum / (3.0 * static_cast<double>(n));
  out.psnr_db = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace mtp::render
