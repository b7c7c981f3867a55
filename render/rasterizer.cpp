#include "render/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "render/culling.h"
#include "render/raster_tile.h"

namespace mtp::render {
namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  ClipVertex r;
  r.clip = a.clip + (b.clip - a.clip) * t;
  r.v.world = a.v.world + (b.v.world - a.v.world) * t;
  r.v.normal = a.v.normal + (b.v.normal - a.v.normal) * t;
  r.v.uv = a.v.uv + (b.v.uv - a.v.uv) * t;
  r.v.colour = a.v.colour + (b.v.colour - a.v.colour) * t;
  return r;
}

// The clip planes as dot(plane, clip) >= 0, in the order of outcode's bits.
std::array<glm::vec4, 6> planes(const glm::vec2& g) {
  return {glm::vec4(0, 0, 1, 1),    glm::vec4(0, 0, -1, 1),  glm::vec4(1, 0, 0, g.x),
          glm::vec4(-1, 0, 0, g.x), glm::vec4(0, 1, 0, g.y), glm::vec4(0, -1, 0, g.y)};
}

}  // namespace

std::vector<ClipVertex> transform_vertices(const Object& object, const Camera& camera,
                                           const Lighting& lighting, ShadingFrequency shading) {
  const glm::mat4 model(object.model);
  const glm::mat3 normal_matrix(glm::inverseTranspose(glm::dmat3(object.model)));
  const glm::mat4 clip_from_world(camera.clip_from_world());
  const glm::vec3 eye(camera.position());
  std::vector<ClipVertex> out(object.mesh.vertices.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vertex& v = object.mesh.vertices[i];
    ClipVertex& o = out[i];
    const glm::vec4 world = model * glm::vec4(v.position, 1.0f);
    o.v.world = glm::vec3(world);
    o.v.normal = normal_matrix * v.normal;
    o.v.uv = v.uv;
    o.clip = clip_from_world * world;
    if (shading == ShadingFrequency::per_vertex)
      o.v.colour = shade(object.material, lighting, o.v.world, glm::normalize(o.v.normal), eye);
  }
  return out;
}

glm::vec2 guard_band(int width, int height) {
  return {static_cast<float>(1.0 + 2.0 * kGuardBandPixels / width),
          static_cast<float>(1.0 + 2.0 * kGuardBandPixels / height)};
}

unsigned outcode(const glm::vec4& c, const glm::vec2& g) {
  unsigned code = 0;
  const auto p = planes(g);
  for (unsigned i = 0; i < 6; ++i)
    if (glm::dot(p[i], c) < 0.0f) code |= 1u << i;
  return code;
}

int clip_triangle(const std::array<ClipVertex, 3>& in, const glm::vec2& guard,
                  std::array<ClipVertex, kMaxClipVertices>& out) {
  std::array<ClipVertex, kMaxClipVertices> a, b;
  std::copy(in.begin(), in.end(), a.begin());
  int n = 3;
  for (const glm::vec4& plane : planes(guard)) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& p = a[static_cast<std::size_t>(i)];
      const ClipVertex& q = a[static_cast<std::size_t>((i + 1) % n)];
      const float dp = glm::dot(plane, p.clip), dq = glm::dot(plane, q.clip);
      if (dp >= 0) b[static_cast<std::size_t>(m++)] = p;
      if ((dp >= 0) != (dq >= 0) && m < kMaxClipVertices)
        b[static_cast<std::size_t>(m++)] = lerp(p, q, dp / (dp - dq));
    }
    n = m;
    a = b;
    if (n < 3) return 0;
  }
  std::copy(a.begin(), a.begin() + n, out.begin());
  return n;
}

SetupResult setup_triangle(const std::array<const ClipVertex*, 3>& v,
                           const std::array<std::uint32_t, 3>& index, int width, int height, CullMode cull,
                           SetupTriangle& t) {
  std::array<std::int64_t, 3> X, Y;
  for (int k = 0; k < 3; ++k) {
    const glm::vec4& c = v[static_cast<std::size_t>(k)]->clip;
    const double iw = 1.0 / c.w;
    const double px = (c.x * iw * 0.5 + 0.5) * width, py = (c.y * iw * 0.5 + 0.5) * height;
    X[static_cast<std::size_t>(k)] = std::llround(px * kSubpixelScale);
    Y[static_cast<std::size_t>(k)] = std::llround(py * kSubpixelScale);
    t.z[static_cast<std::size_t>(k)] = static_cast<float>(c.z * iw * 0.5 + 0.5);
    t.inv_w[static_cast<std::size_t>(k)] = static_cast<float>(iw);
    t.vertex[static_cast<std::size_t>(k)] = index[static_cast<std::size_t>(k)];
  }
  std::int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (area2 == 0) return SetupResult::zero_area;
  if (area2 < 0) {
    if (cull == CullMode::back) return SetupResult::culled;
    std::swap(X[1], X[2]);
    std::swap(Y[1], Y[2]);
    std::swap(t.z[1], t.z[2]);
    std::swap(t.inv_w[1], t.inv_w[2]);
    std::swap(t.vertex[1], t.vertex[2]);
    area2 = -area2;
  }
  // Pixels whose square meets the bounding box (conservative for any sample position).
  const std::int64_t min_x = std::min({X[0], X[1], X[2]}), max_x = std::max({X[0], X[1], X[2]});
  const std::int64_t min_y = std::min({Y[0], Y[1], Y[2]}), max_y = std::max({Y[0], Y[1], Y[2]});
  t.x0 = static_cast<int>(std::max<std::int64_t>(0, floor_div(min_x, kSubpixelScale)));
  t.y0 = static_cast<int>(std::max<std::int64_t>(0, floor_div(min_y, kSubpixelScale)));
  t.x1 = static_cast<int>(std::min<std::int64_t>(width - 1, floor_div(max_x, kSubpixelScale)));
  t.y1 = static_cast<int>(std::min<std::int64_t>(height - 1, floor_div(max_y, kSubpixelScale)));
  if (t.x0 > t.x1 || t.y0 > t.y1) return SetupResult::no_pixels;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t j = (i + 1) % 3, k = (i + 2) % 3;  // edge i runs from vertex j to vertex k
    const std::int64_t A = Y[j] - Y[k], B = X[k] - X[j];
    const std::int64_t C = -(A * X[j] + B * Y[j]);
    // Top-left rule (y up, counter-clockwise): a left edge goes down (dy < 0), a top edge goes left.
    const bool top_left = A > 0 || (A == 0 && B < 0);
    const std::int64_t half = kSubpixelScale / 2;
    t.c[i] = A * half + B * half + C - (top_left ? 0 : 1);
    t.step_x[i] = A * kSubpixelScale;
    t.step_y[i] = B * kSubpixelScale;
    t.dx[i] = A;
    t.dy[i] = B;
  }
  t.inv_area2 = static_cast<float>(1.0 / static_cast<double>(area2));
  return SetupResult::drawn;
}

TileBins make_bins(int width, int height) {
  TileBins b;
  b.columns = (width + kTileSize - 1) / kTileSize;
  b.rows = (height + kTileSize - 1) / kTileSize;
  b.triangles.resize(static_cast<std::size_t>(b.columns) * b.rows);
  return b;
}

void bin_triangles(const std::vector<SetupTriangle>& triangles, TileBins& bins) {
  for (auto& bin : bins.triangles) bin.clear();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const SetupTriangle& t = triangles[i];
    for (int ty = t.y0 / kTileSize; ty <= t.y1 / kTileSize; ++ty)
      for (int tx = t.x0 / kTileSize; tx <= t.x1 / kTileSize; ++tx)
        bins.triangles[static_cast<std::size_t>(ty) * bins.columns + tx].push_back(
            static_cast<std::uint32_t>(i));
  }
}

RasterStats draw(const Scene& scene, const Camera& camera, Framebuffer& fb, const RasterOptions& options) {
  RasterStats stats;
  const int W = fb.width(), H = fb.height();
  const glm::vec2 guard = guard_band(W, H);
  std::vector<SetupTriangle> tris;
  TileBins bins = make_bins(W, H);
  for (const Object& object : scene.objects) {
    ++stats.objects;
    if (options.cull_view_volume) {
      const CullResult c = cull_sphere(transformed(bounding_sphere(object.mesh), object.model), camera,
                                       options.lens_cone_half_angle);
      if (c != CullResult::visible) {
        ++(c == CullResult::outside_frustum ? stats.objects_outside_frustum : stats.objects_outside_cone);
        stats.triangles_skipped += object.mesh.triangle_count();
        continue;
      }
    }
    std::vector<ClipVertex> verts = transform_vertices(object, camera, scene.lighting, options.shading);
    std::vector<unsigned> codes(verts.size());
    for (std::size_t i = 0; i < verts.size(); ++i) codes[i] = outcode(verts[i].clip, guard);
    tris.clear();
    tris.reserve(object.mesh.triangle_count() / 2 + 16);
    const auto count = [&stats](SetupResult r) {
      if (r == SetupResult::culled) ++stats.culled;
      if (r == SetupResult::zero_area) ++stats.zero_area;
      if (r == SetupResult::no_pixels) ++stats.no_pixels;
    };
    for (std::size_t f = 0; f + 2 < object.mesh.indices.size(); f += 3) {
      ++stats.triangles;
      const std::array<std::uint32_t, 3> idx{object.mesh.indices[f], object.mesh.indices[f + 1],
                                             object.mesh.indices[f + 2]};
      const unsigned c0 = codes[idx[0]], c1 = codes[idx[1]], c2 = codes[idx[2]];
      if (c0 & c1 & c2) {
        ++stats.outside;
        continue;
      }
      SetupTriangle t;
      if ((c0 | c1 | c2) == 0) {
        const SetupResult r =
            setup_triangle({&verts[idx[0]], &verts[idx[1]], &verts[idx[2]]}, idx, W, H, options.cull, t);
        if (r == SetupResult::drawn) tris.push_back(t);
        count(r);
        continue;
      }
      ++stats.clipped;
      std::array<ClipVertex, kMaxClipVertices> poly;
      const int n = clip_triangle({verts[idx[0]], verts[idx[1]], verts[idx[2]]}, guard, poly);
      if (n == 0) continue;
      const auto base = static_cast<std::uint32_t>(verts.size());
      // verts may reallocate here; setup_triangle below takes pointers after the push.
      for (int k = 0; k < n; ++k) verts.push_back(poly[static_cast<std::size_t>(k)]);
      for (int k = 1; k + 1 < n; ++k) {
        const std::array<std::uint32_t, 3> fan{base, base + std::uint32_t(k), base + std::uint32_t(k) + 1};
        const SetupResult r =
            setup_triangle({&verts[fan[0]], &verts[fan[1]], &verts[fan[2]]}, fan, W, H, options.cull, t);
        if (r == SetupResult::drawn) tris.push_back(t);
        count(r);
      }
    }
    stats.set_up += tris.size();
    bin_triangles(tris, bins);
    const detail::Shader shader{object.material, scene.lighting, glm::vec3(camera.position()),
                                options.shading, verts};
    // Traverse and shade: tiles are handed out in order from one counter to `threads` workers.
    const int tiles = bins.rows * bins.columns;
    std::atomic<int> next{0};
    const auto worker = [&](detail::TileCounts& counts) {
      for (int k = next++; k < tiles; k = next++) {
        const auto& bin = bins.triangles[static_cast<std::size_t>(k)];
        if (bin.empty()) continue;
        const int x0 = (k % bins.columns) * kTileSize, y0 = (k / bins.columns) * kTileSize;
        const int x1 = std::min(W, x0 + kTileSize) - 1, y1 = std::min(H, y0 + kTileSize) - 1;
        const detail::TileArgs args{tris, bin, x0, y0, x1, y1, shader, fb, options.cull_occluded};
        if (options.simd && detail::draw_tile_simd(fb.samples(), args, counts)) continue;
        if (fb.samples() == 1)
          detail::draw_tile_scalar<1>(args, counts);
        else
          detail::draw_tile_scalar<4>(args, counts);
      }
    };
    const int helpers = std::clamp(options.threads, 1, kMaxThreads) - 1;
    std::vector<detail::TileCounts> counts(static_cast<std::size_t>(helpers) + 1);
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(helpers));
    for (int i = 0; i < helpers; ++i)
      pool.emplace_back(worker, std::ref(counts[static_cast<std::size_t>(i) + 1]));
    worker(counts[0]);
    for (std::thread& th : pool) th.join();
    for (const detail::TileCounts& c : counts) {
      stats.fragments += c.fragments;
      stats.occluded_tile_triangles += c.occluded_tile_triangles;
      stats.occluded_quads += c.occluded_quads;
      stats.simd_tiles += c.simd_tiles;
    }
  }
  return stats;
}

ColorImage render_frame(const Scene& scene, const Camera& camera, int width, int height, int samples,
                        const RasterOptions& options) {
  Framebuffer fb(width, height, samples);
  fb.clear(scene.clear_color, 1.0f);
  draw(scene, camera, fb, options);
  return fb.resolve();
}

}  // namespace mtp::render
