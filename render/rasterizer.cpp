#include "render/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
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

namespace {

// The vertex stage over vertices [first, last) into out[first, last).
void transform_range(const Object& object, const Camera& camera, const Lighting& lighting,
                     ShadingFrequency shading, std::size_t first, std::size_t last, ClipVertex* out) {
  const glm::mat4 model(object.model);
  const glm::mat3 normal_matrix(glm::inverseTranspose(glm::dmat3(object.model)));
  const glm::mat4 clip_from_world(camera.clip_from_world());
  const glm::vec3 eye(camera.position());
  for (std::size_t i = first; i < last; ++i) {
    const Vertex& v = object.mesh.vertices[i];
    ClipVertex& o = out[i];
    const glm::vec4 world = model * glm::vec4(v.position, 1.0f);
    o.v.world = glm::vec3(world);
    o.v.normal = normal_matrix * v.normal;
    o.v.uv = v.uv;
    o.clip = clip_from_world * world;
    o.v.colour = shading == ShadingFrequency::per_vertex
                     ? shade(object.material, lighting, o.v.world, glm::normalize(o.v.normal), eye)
                     : glm::vec3(0.0f);
  }
}

// A vertex after the viewport transform, snapped: what setup needs of it.
struct ScreenVertex {
  std::int64_t X = 0, Y = 0;  // sub-pixel units
  float z = 0, inv_w = 0;     // window depth, 1/w
};

// std::llround exactly (half away from zero), without the library call: v - trunc(v) is exact.
std::int64_t round_half_away(double v) {
  const auto i = static_cast<std::int64_t>(v);
  const double f = v - static_cast<double>(i);
  // Branch-free: the fractions of a mesh's vertices are as good as random.
  return i + static_cast<std::int64_t>(f >= 0.5) - static_cast<std::int64_t>(f <= -0.5);
}

ScreenVertex snap(const glm::vec4& c, int width, int height) {
  const double iw = 1.0 / c.w;
  const double px = (c.x * iw * 0.5 + 0.5) * width, py = (c.y * iw * 0.5 + 0.5) * height;
  return {round_half_away(px * kSubpixelScale), round_half_away(py * kSubpixelScale),
          static_cast<float>(c.z * iw * 0.5 + 0.5), static_cast<float>(iw)};
}

// centre_bounds: the pixel bounds hold the pixels whose centre is in the triangle's bounding box (one
// sample per pixel), else those whose square meets it (any sample position).
SetupResult setup_snapped(const std::array<ScreenVertex, 3>& s, const std::array<std::uint32_t, 3>& index,
                          int width, int height, CullMode cull, bool centre_bounds, SetupTriangle& t);

}  // namespace

std::vector<ClipVertex> transform_vertices(const Object& object, const Camera& camera,
                                           const Lighting& lighting, ShadingFrequency shading) {
  std::vector<ClipVertex> out(object.mesh.vertices.size());
  transform_range(object, camera, lighting, shading, 0, out.size(), out.data());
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
  return setup_snapped(
      {snap(v[0]->clip, width, height), snap(v[1]->clip, width, height), snap(v[2]->clip, width, height)},
      index, width, height, cull, false, t);
}

namespace {

SetupResult setup_snapped(const std::array<ScreenVertex, 3>& s, const std::array<std::uint32_t, 3>& index,
                          int width, int height, CullMode cull, bool centre_bounds, SetupTriangle& t) {
  std::array<std::int64_t, 3> X{s[0].X, s[1].X, s[2].X}, Y{s[0].Y, s[1].Y, s[2].Y};
  for (std::size_t k = 0; k < 3; ++k) {
    t.z[k] = s[k].z;
    t.inv_w[k] = s[k].inv_w;
    t.vertex[k] = index[k];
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
  const std::int64_t min_x = std::min({X[0], X[1], X[2]}), max_x = std::max({X[0], X[1], X[2]});
  const std::int64_t min_y = std::min({Y[0], Y[1], Y[2]}), max_y = std::max({Y[0], Y[1], Y[2]});
  if (centre_bounds) {
    // Pixels whose centre lies in the bounding box: all a single sample per pixel can cover.
    constexpr std::int64_t half = kSubpixelScale / 2;
    t.x0 = static_cast<int>(std::max<std::int64_t>(0, -floor_div(half - min_x, kSubpixelScale)));
    t.y0 = static_cast<int>(std::max<std::int64_t>(0, -floor_div(half - min_y, kSubpixelScale)));
    t.x1 = static_cast<int>(std::min<std::int64_t>(width - 1, floor_div(max_x - half, kSubpixelScale)));
    t.y1 = static_cast<int>(std::min<std::int64_t>(height - 1, floor_div(max_y - half, kSubpixelScale)));
  } else {
    // Pixels whose square meets the bounding box (conservative for any sample position).
    t.x0 = static_cast<int>(std::max<std::int64_t>(0, floor_div(min_x, kSubpixelScale)));
    t.y0 = static_cast<int>(std::max<std::int64_t>(0, floor_div(min_y, kSubpixelScale)));
    t.x1 = static_cast<int>(std::min<std::int64_t>(width - 1, floor_div(max_x, kSubpixelScale)));
    t.y1 = static_cast<int>(std::min<std::int64_t>(height - 1, floor_div(max_y, kSubpixelScale)));
  }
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

}  // namespace

TileBins make_bins(int width, int height) {
  TileBins b;
  b.columns = (width + kTileSize - 1) / kTileSize;
  b.rows = (height + kTileSize - 1) / kTileSize;
  b.triangles.resize(static_cast<std::size_t>(b.columns) * b.rows);
  return b;
}

namespace {

void bin_range(const SetupTriangle* triangles, std::size_t n, TileBins& bins) {
  for (auto& bin : bins.triangles) bin.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const SetupTriangle& t = triangles[i];
    const int tx0 = t.x0 / kTileSize, tx1 = t.x1 / kTileSize, ty0 = t.y0 / kTileSize, ty1 = t.y1 / kTileSize;
    const bool one_tile = tx0 == tx1 && ty0 == ty1;  // its bounds are inside the tile: nothing to reject
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        if (!one_tile && rect_outside(t, std::max(t.x0, tx * kTileSize), std::max(t.y0, ty * kTileSize),
                                      std::min(t.x1, tx * kTileSize + kTileSize - 1),
                                      std::min(t.y1, ty * kTileSize + kTileSize - 1)))
          continue;
        bins.triangles[static_cast<std::size_t>(ty) * bins.columns + tx].push_back(
            static_cast<std::uint32_t>(i));
      }
  }
}

}  // namespace

void bin_triangles(const std::vector<SetupTriangle>& triangles, TileBins& bins) {
  bin_range(triangles.data(), triangles.size(), bins);
}

namespace {

// Runs body(k) for k in [0, n) on n threads, body(0) on the caller's.
template <class Body>
void on_threads(int n, Body&& body) {
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int k = 1; k < n; ++k) pool.emplace_back([&body, k] { body(k); });
  body(0);
  for (std::thread& th : pool) th.join();
}

// One thread's share of an object's triangles, set up and binned, in submission order.
struct Chunk {
  // tris[0, count) are this draw's; the vector only grows, so its triangles are not value-initialised
  // (zeroed) again every frame, which was a tenth of the 1M-triangle frame.
  std::vector<SetupTriangle> tris;
  std::size_t count = 0;
  TileBins bins;
  RasterStats stats;  // its setup counts
};

// Memory kept between draws on the same thread, so a frame does not fault in fresh pages.
struct Scratch {
  std::vector<ClipVertex> verts;
  std::vector<unsigned> codes;
  std::vector<ScreenVertex> screen;
  std::vector<Chunk> chunks;
};

}  // namespace

namespace {

// The cull stage: whether the object lies outside the view volume (or the lens cone), counted in stats.
bool culled_whole(const Object& object, const Camera& camera, const RasterOptions& options,
                  RasterStats& stats) {
  if (!options.cull_view_volume) return false;
  const CullResult c = cull_sphere(transformed(bounding_sphere(object.mesh), object.model), camera,
                                   options.lens_cone_half_angle);
  if (c == CullResult::visible) return false;
  ++(c == CullResult::outside_frustum ? stats.objects_outside_frustum : stats.objects_outside_cone);
  stats.triangles_skipped += object.mesh.triangle_count();
  return true;
}

// The frame a draw's stages share.
struct Target {
  const Camera& camera;
  const Lighting& lighting;
  const RasterOptions& options;
  int width, height, samples, threads;
  glm::vec2 guard;
};

// The vertex stage, outcodes and snapping into sc, vertices split evenly over the threads. Returns
// whether any vertex lies outside the guard band.
bool vertex_stage(const Object& object, const Target& to, Scratch& sc) {
  const std::size_t nv = object.mesh.vertices.size();
  sc.verts.resize(nv);
  sc.codes.resize(nv);
  sc.screen.resize(nv);
  std::atomic<bool> any_clipped{false};
  const int threads = to.threads;
  on_threads(threads, [&](int k) {
    const std::size_t first = nv * std::size_t(k) / std::size_t(threads),
                      last = nv * std::size_t(k + 1) / std::size_t(threads);
    transform_range(object, to.camera, to.lighting, to.options.shading, first, last, sc.verts.data());
    bool clipped = false;
    for (std::size_t i = first; i < last; ++i) {
      sc.codes[i] = outcode(sc.verts[i].clip, to.guard);
      if (sc.codes[i] == 0)
        sc.screen[i] = snap(sc.verts[i].clip, to.width, to.height);
      else
        clipped = true;
    }
    if (clipped) any_clipped = true;
  });
  return any_clipped;
}

// The setup and bin stages of triangles [first, last) into chunk: trivially rejected, set up from their
// snapped vertices, or clipped (appending the polygon's vertices to sc.verts) and set up as a fan.
void setup_and_bin_chunk(const Object& object, const Target& to, std::size_t first, std::size_t last,
                         Scratch& sc, Chunk& chunk) {
  std::vector<ClipVertex>& verts = sc.verts;
  const int W = to.width, H = to.height;
  const CullMode cull = to.options.cull;
  chunk.count = 0;
  const auto slot = [&chunk]() -> SetupTriangle& {
    if (chunk.count == chunk.tris.size()) chunk.tris.emplace_back();
    return chunk.tris[chunk.count];
  };
  chunk.stats = RasterStats{};
  RasterStats& st = chunk.stats;
  const auto count = [&st](SetupResult r) {
    if (r == SetupResult::culled) ++st.culled;
    if (r == SetupResult::zero_area) ++st.zero_area;
    if (r == SetupResult::no_pixels) ++st.no_pixels;
  };
  const std::vector<std::uint32_t>& indices = object.mesh.indices;
  for (std::size_t tri = first; tri < last; ++tri) {
    const std::size_t f = 3 * tri;
    ++st.triangles;
    const std::array<std::uint32_t, 3> idx{indices[f], indices[f + 1], indices[f + 2]};
    const unsigned c0 = sc.codes[idx[0]], c1 = sc.codes[idx[1]], c2 = sc.codes[idx[2]];
    if (c0 & c1 & c2) {
      ++st.outside;
      continue;
    }
    if ((c0 | c1 | c2) == 0) {
      // Set up in the next slot, kept if drawn.
      const SetupResult r = setup_snapped({sc.screen[idx[0]], sc.screen[idx[1]], sc.screen[idx[2]]}, idx, W,
                                          H, cull, to.samples == 1, slot());
      if (r == SetupResult::drawn) ++chunk.count;
      count(r);
      continue;
    }
    SetupTriangle t;
    ++st.clipped;
    std::array<ClipVertex, kMaxClipVertices> poly;
    const int n = clip_triangle({verts[idx[0]], verts[idx[1]], verts[idx[2]]}, to.guard, poly);
    if (n == 0) continue;
    const auto base = static_cast<std::uint32_t>(verts.size());
    // verts may reallocate here; setup_triangle below takes pointers after the push.
    for (int j = 0; j < n; ++j) verts.push_back(poly[static_cast<std::size_t>(j)]);
    for (int j = 1; j + 1 < n; ++j) {
      const std::array<std::uint32_t, 3> fan{base, base + std::uint32_t(j), base + std::uint32_t(j) + 1};
      const SetupResult r =
          setup_triangle({&verts[fan[0]], &verts[fan[1]], &verts[fan[2]]}, fan, W, H, cull, t);
      if (r == SetupResult::drawn) {
        slot() = t;
        ++chunk.count;
      }
      count(r);
    }
  }
  if (chunk.bins.columns != (W + kTileSize - 1) / kTileSize ||
      chunk.bins.rows != (H + kTileSize - 1) / kTileSize)
    chunk.bins = make_bins(W, H);
  bin_range(chunk.tris.data(), chunk.count, chunk.bins);
}

// The setup and bin stages, triangles split into consecutive chunks (one per thread, or one when any
// vertex is outside the guard band: clipping appends vertices). Returns the number of chunks.
int setup_and_bin_stage(const Object& object, const Target& to, bool any_clipped, Scratch& sc) {
  const int chunks = any_clipped ? 1 : to.threads;
  if (sc.chunks.size() < std::size_t(chunks)) sc.chunks.resize(std::size_t(chunks));
  const std::size_t nt = object.mesh.triangle_count();
  on_threads(chunks, [&](int k) {
    const std::size_t first = nt * std::size_t(k) / std::size_t(chunks),
                      last = nt * std::size_t(k + 1) / std::size_t(chunks);
    setup_and_bin_chunk(object, to, first, last, sc, sc.chunks[std::size_t(k)]);
  });
  return chunks;
}

void add_setup_counts(const std::vector<Chunk>& chunks, int n, RasterStats& stats) {
  for (int k = 0; k < n; ++k) {
    const RasterStats& st = chunks[std::size_t(k)].stats;
    stats.triangles += st.triangles;
    stats.outside += st.outside;
    stats.clipped += st.clipped;
    stats.culled += st.culled;
    stats.zero_area += st.zero_area;
    stats.no_pixels += st.no_pixels;
    stats.set_up += chunks[std::size_t(k)].count;
  }
}

// The traverse and shade stages: tiles are handed out in order from one counter to `threads` workers; a
// tile draws the chunks' triangles in chunk order, so in submission order. refresh: the blocks' depth
// bounds are refreshed for the objects that follow. Returns each worker's counts.
std::vector<detail::TileCounts> traverse_stage(const detail::Shader& shader, const Target& to,
                                               const std::vector<Chunk>& chunks, int n_chunks, bool refresh,
                                               Framebuffer& fb) {
  const RasterOptions& options = to.options;
  const TileBins& layout = chunks[0].bins;
  const int tiles = layout.rows * layout.columns;
  std::atomic<int> next{0};
  std::vector<detail::TileCounts> counts(static_cast<std::size_t>(to.threads));
  on_threads(to.threads, [&](int worker) {
    detail::TileCounts& c = counts[static_cast<std::size_t>(worker)];
    for (int k = next++; k < tiles; k = next++) {
      const int x0 = (k % layout.columns) * kTileSize, y0 = (k / layout.columns) * kTileSize;
      const int x1 = std::min(to.width, x0 + kTileSize) - 1, y1 = std::min(to.height, y0 + kTileSize) - 1;
      for (int ch = 0; ch < n_chunks; ++ch) {
        const Chunk& chunk = chunks[std::size_t(ch)];
        const auto& bin = chunk.bins.triangles[static_cast<std::size_t>(k)];
        if (bin.empty()) continue;
        const detail::TileArgs args{chunk.tris,
                                    bin,
                                    x0,
                                    y0,
                                    x1,
                                    y1,
                                    shader,
                                    fb,
                                    options.cull_occluded,
                                    options.cull_occluded && refresh};
        if (options.simd && detail::draw_tile_simd(to.samples, args, c)) continue;
        if (to.samples == 1)
          detail::draw_tile_scalar<1>(args, c);
        else
          detail::draw_tile_scalar<4>(args, c);
      }
    }
  });
  return counts;
}

void add_tile_counts(const std::vector<detail::TileCounts>& counts, RasterStats& stats) {
  for (const detail::TileCounts& c : counts) {
    stats.fragments += c.fragments;
    stats.occluded_tile_triangles += c.occluded_tile_triangles;
    stats.occluded_quads += c.occluded_quads;
    stats.simd_tiles += c.simd_tiles;
  }
}

// The photosphere behind what was drawn: consecutive bands of rows, one per thread.
std::size_t photosphere_stage(const Photosphere& photosphere, const Target& to, Framebuffer& fb) {
  std::vector<std::size_t> filled(static_cast<std::size_t>(to.threads));
  on_threads(to.threads, [&](int k) {
    filled[static_cast<std::size_t>(k)] = draw_photosphere(
        photosphere, to.camera, fb, fb.height() * k / to.threads, fb.height() * (k + 1) / to.threads);
  });
  std::size_t sum = 0;
  for (const std::size_t n : filled) sum += n;
  return sum;
}

}  // namespace

RasterStats draw(const Scene& scene, const Camera& camera, Framebuffer& fb, const RasterOptions& options) {
  RasterStats stats;
  const Target to{camera,
                  scene.lighting,
                  options,
                  fb.width(),
                  fb.height(),
                  fb.samples(),
                  std::clamp(options.threads, 1, kMaxThreads),
                  guard_band(fb.width(), fb.height())};
  // The caller thread's scratch, passed on by reference: in the stages' worker lambdas, `scratch`
  // itself would name each helper thread's own.
  thread_local Scratch scratch;
  Scratch& sc = scratch;
  for (const Object& object : scene.objects) {
    const bool more_objects = &object != &scene.objects.back();  // the occludees of this one's blocks
    ++stats.objects;
    if (culled_whole(object, camera, options, stats)) continue;
    const bool any_clipped = vertex_stage(object, to, sc);
    const int chunks = setup_and_bin_stage(object, to, any_clipped, sc);
    add_setup_counts(sc.chunks, chunks, stats);
    const detail::Shader shader{object.material, scene.lighting, glm::vec3(camera.position()),
                                options.shading, sc.verts};
    add_tile_counts(traverse_stage(shader, to, sc.chunks, chunks, more_objects, fb), stats);
  }
  if (scene.photosphere) stats.photosphere_pixels = photosphere_stage(*scene.photosphere, to, fb);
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
