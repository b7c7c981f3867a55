#include "render/positional_warp.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "render/rotational_warp.h"

namespace mtp::render {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr float kClearedDepth = 1.0f;  // window depth of the clear: no geometry, the background

// What the output pixel holds while splatting: nothing yet, a one-pixel splat, or only a footprint's.
enum class Cover : std::uint8_t { empty, point, footprint };

// The affine map of pixel coordinates to view tangents (tx, ty) = K⁻¹p for K = intrinsic_matrix.
struct Tangents {
  double fx, fy, cx, cy;
  explicit Tangents(const Projection& projection) {
    const glm::dmat3 K = intrinsic_matrix(projection);
    fx = K[0][0];
    fy = K[1][1];
    cx = K[2][0];
    cy = K[2][1];
  }
  glm::dvec3 direction(const glm::dvec2& p) const { return {(p.x - cx) / fx, (p.y - cy) / fy, -1.0}; }
  // The pixel of a view-space point (or direction) q with q.z < 0.
  glm::dvec2 pixel(const glm::dvec3& q) const {
    const double r = -1.0 / q.z;
    return {fx * q.x * r + cx, fy * q.y * r + cy};
  }
};

bool inside(const glm::dvec2& p, const Projection& projection) {
  return p.x >= 0.0 && p.y >= 0.0 && p.x < projection.width() && p.y < projection.height();
}

}  // namespace

double view_depth(double window, double near, double far) {
  return 2.0 * far * near / ((far + near) - (2.0 * window - 1.0) * (far - near));
}

double window_depth(double view, double near, double far) {
  const double ndc = (far + near) / (far - near) - 2.0 * far * near / ((far - near) * view);
  return 0.5 * (ndc + 1.0);
}

double PositionalWarpResult::hole_fraction() const {
  return hole.empty() ? 0.0 : static_cast<double>(holes()) / static_cast<double>(hole.size());
}

std::optional<WarpedPoint> reproject(const Camera& rendered, const Camera& target, const glm::dvec2& pixel,
                                     double depth) {
  const glm::dvec3 dir = Tangents(rendered.projection).direction(pixel);
  const glm::dmat4 target_from_rendered = target.view() * rendered.world_from_eye;
  const bool direction_only = std::isinf(depth);
  const glm::dvec3 q = direction_only ? glm::dmat3(target_from_rendered) * dir
                                      : glm::dvec3(target_from_rendered * glm::dvec4(depth * dir, 1.0));
  if (!(q.z < 0.0)) return std::nullopt;
  return WarpedPoint{Tangents(target.projection).pixel(q), direction_only ? kInfinity : -q.z};
}

PositionalWarpResult positional_warp(const ColorImage& colour, const DepthImage& depth,
                                     const Camera& rendered, const Camera& target,
                                     const PositionalWarpOptions& options) {
  PositionalWarpResult out;
  positional_warp(colour, depth, rendered, target, options, out);
  return out;
}

void positional_warp(const ColorImage& colour, const DepthImage& depth, const Camera& rendered,
                     const Camera& target, const PositionalWarpOptions& options, PositionalWarpResult& out) {
  const int sw = rendered.projection.width(), sh = rendered.projection.height();
  if (colour.width != sw || colour.height != sh || depth.width != sw || depth.height != sh ||
      depth.depth.size() != colour.pixels.size())
    throw std::invalid_argument("positional_warp: colour and depth must have the rendered projection's size");
  const int W = target.projection.width(), H = target.projection.height();
  const std::size_t n = static_cast<std::size_t>(W) * H;
  out.colour.width = W;
  out.colour.height = H;
  out.colour.pixels.assign(n, Rgba8(0, 0, 0, 255));
  out.depth.assign(n, static_cast<float>(kInfinity));
  out.hole.assign(n, HoleKind::none);
  out.disocclusion_holes = out.outside_holes = 0;
  out.coverage.assign(n, static_cast<std::uint8_t>(Cover::empty));
  const auto cover = [&](std::size_t i) -> Cover { return static_cast<Cover>(out.coverage[i]); };

  const Tangents src(rendered.projection), dst(target.projection);
  const glm::dmat4 M = target.view() * rendered.world_from_eye;  // target eye from rendered eye
  const glm::dmat3 R(M);
  const glm::dvec3 t(M[3]);
  const glm::dvec3 step = R * glm::dvec3(1.0 / src.fx, 0.0, 0.0);  // R·direction per pixel along a row
  const double near = rendered.near, far = rendered.far;

  const auto write = [&](int x, int y, double d, Rgba8 c, Cover kind) {
    const std::size_t i = static_cast<std::size_t>(y) * W + x;
    if (kind == Cover::footprint && cover(i) == Cover::point) return;  // a point splat takes precedence
    if (cover(i) == kind && !(d < out.depth[i])) return;               // the nearer wins; ties keep the first
    out.coverage[i] = static_cast<std::uint8_t>(kind);
    out.depth[i] = static_cast<float>(d);
    out.colour.at(x, y) = c;
  };
  // One pass over the rendered pixels: the one-pixel splats, or the footprints after them.
  const auto splat_pass = [&](Cover kind) {
    for (int y = 0; y < sh; ++y) {
      const glm::dvec3 row = R * src.direction({0.5, y + 0.5});
      for (int x = 0; x < sw; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * sw + x;
        const glm::dvec3 dir = row + static_cast<double>(x) * step;
        const float w = depth.depth[i];
        glm::dvec3 q;
        double d;
        if (w >= kClearedDepth) {
          q = dir;  // a direction: rotation only
          d = kInfinity;
        } else {
          q = view_depth(w, near, far) * dir + t;
          d = -q.z;
        }
        if (!(q.z < 0.0)) continue;  // behind the target eye
        const glm::dvec2 p = dst.pixel(q);
        const Rgba8 c = colour.pixels[i];
        if (kind == Cover::point) {
          if (inside(p, target.projection)) write(static_cast<int>(p.x), static_cast<int>(p.y), d, c, kind);
          continue;
        }
        // The four pixels whose centres surround p: [floor(p − 0.5), floor(p − 0.5) + 1]².
        if (!(p.x >= -0.5 && p.y >= -0.5 && p.x < W + 0.5 && p.y < H + 0.5)) continue;
        const int x0 = static_cast<int>(std::floor(p.x - 0.5)), y0 = static_cast<int>(std::floor(p.y - 0.5));
        for (int yy = y0; yy <= y0 + 1; ++yy)
          for (int xx = x0; xx <= x0 + 1; ++xx)
            if (xx >= 0 && yy >= 0 && xx < W && yy < H) write(xx, yy, d, c, kind);
      }
    }
  };
  splat_pass(Cover::point);
  if (options.splat == Splat::footprint_2x2) splat_pass(Cover::footprint);

  // Holes: runs of empty pixels along each row, filled from the farther of their two covered ends; a row
  // with no covered pixel (a border the rendered view never saw) takes, per pixel, the farther of the
  // nearest covered pixels above and below in its column.
  constexpr std::ptrdiff_t kNone = -1;
  const auto farther = [&](std::ptrdiff_t a, std::ptrdiff_t b) {
    if (a == kNone) return b;
    if (b == kNone) return a;
    return out.depth[static_cast<std::size_t>(a)] >= out.depth[static_cast<std::size_t>(b)] ? a : b;
  };
  const auto column_source = [&](int x, int y) {
    std::ptrdiff_t below = kNone, above = kNone;
    for (int yy = y - 1; yy >= 0 && below == kNone; --yy)
      if (cover(static_cast<std::size_t>(yy) * W + x) != Cover::empty) below = std::ptrdiff_t{yy} * W + x;
    for (int yy = y + 1; yy < H && above == kNone; ++yy)
      if (cover(static_cast<std::size_t>(yy) * W + x) != Cover::empty) above = std::ptrdiff_t{yy} * W + x;
    return farther(below, above);
  };
  const glm::dmat3 Rinv = glm::transpose(R);
  const glm::dvec3 tinv = -(Rinv * t);
  for (int y = 0; y < H; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * W;
    int x = 0;
    while (x < W) {
      if (cover(row + x) != Cover::empty) {
        ++x;
        continue;
      }
      const int a = x;
      while (x < W && cover(row + x) == Cover::empty) ++x;
      // The run's covered ends, where they lie in the row.
      const std::ptrdiff_t left = a > 0 ? static_cast<std::ptrdiff_t>(row) + a - 1 : kNone;
      const std::ptrdiff_t right = x < W ? static_cast<std::ptrdiff_t>(row) + x : kNone;
      const std::ptrdiff_t row_source = farther(left, right);
      for (int h = a; h < x; ++h) {
        const std::ptrdiff_t from = row_source != kNone ? row_source : column_source(h, y);
        const double fill_depth =
            from != kNone ? static_cast<double>(out.depth[static_cast<std::size_t>(from)]) : kInfinity;
        const glm::dvec3 dir = dst.direction({h + 0.5, y + 0.5});
        const glm::dvec3 back = std::isinf(fill_depth) ? Rinv * dir : Rinv * (fill_depth * dir) + tinv;
        const bool seen = back.z < 0.0 && inside(src.pixel(back), rendered.projection);
        out.hole[row + h] = seen ? HoleKind::disocclusion : HoleKind::outside;
        ++(seen ? out.disocclusion_holes : out.outside_holes);
        if (options.fill == HoleFill::background && from != kNone) {
          out.colour.pixels[row + h] = out.colour.pixels[static_cast<std::size_t>(from)];
          out.depth[row + h] = static_cast<float>(fill_depth);
        }
      }
    }
  }
}

}  // namespace mtp::render
