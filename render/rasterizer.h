// rasterizer.h: a tiled software rasterizer that draws a Scene the way a GPU does.
//
// Models: OpenGL's fixed-function pipeline in named stages, each a function (vertex, clip, setup, bin,
// traverse, shade): integer edge functions with the top-left fill rule, perspective-correct interpolation,
// 1 or 4 samples per pixel, and culling of whole objects, back faces and occluded blocks (RasterStats).
// Ignores: blending, stencil, scissor, centroid sampling, polygon offset, lines and points.
// Source: the book's eq. 7.8 to 7.13; Giesen, "Triangle rasterization in practice" (2013); Pineda 1988;
// docs/models.md, "Inside test, barycentrics and perspective-correct interpolation".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/scene.h"

namespace mtp::render {

constexpr int kSubpixelBits = 8;  // vertex positions snap to 1/256 pixel
constexpr std::int64_t kSubpixelScale = 1 << kSubpixelBits;
constexpr int kTileSize = 64;              // pixels per tile side
constexpr int kMaxThreads = 64;            // RasterOptions::threads is clamped to [1, this]
constexpr double kGuardBandPixels = 4096;  // triangles within this margin are not clipped
constexpr int kMaxClipVertices = 9;        // a triangle clipped by 6 planes

enum class CullMode { none, back };
enum class ShadingFrequency { per_pixel, per_vertex };

struct RasterOptions {
  CullMode cull = CullMode::back;
  ShadingFrequency shading = ShadingFrequency::per_pixel;
  // Threads for the vertex, setup and bin stages (consecutive chunks of vertices and triangles) and for
  // traversing and shading tiles (tiles write disjoint pixels, and each tile draws its triangles in
  // submission order, chunk after chunk, so the image is the same for every count). 1: the caller's.
  // Buffers for the stages stay allocated between draws, per calling thread.
  int threads = 1;
  // Whole objects outside the view volume are skipped before any vertex work (render/culling.h); with
  // a lens cone half-angle (radians), also those outside that cone about the view axis.
  bool cull_view_volume = true;
  std::optional<double> lens_cone_half_angle;
  // Occlusion culling: a triangle whose nearest depth lies behind the farthest depth of every 8×8 block
  // it touches in a tile is skipped there (and, on the SIMD path, each such 4×2 quad of a drawn one);
  // the blocks' bounds are refreshed after each object but the last, so objects are culled by those
  // drawn before them. The image is the same either way (render/raster_tile.h).
  bool cull_occluded = true;
  // Traverse and shade with SIMD (Google Highway, the CPU's best target of 8 float lanes or more; the
  // scalar path where there is none). Both give the same image bit for bit.
  bool simd = true;
};

// What the stages did, counted over a draw.
struct RasterStats {
  std::size_t objects = 0;                  // submitted
  std::size_t objects_outside_frustum = 0;  // skipped whole by the view-volume test
  std::size_t objects_outside_cone = 0;     // skipped whole by the lens cone test
  std::size_t triangles_skipped = 0;        // the triangles of the skipped objects: work saved
  std::size_t triangles = 0;                // submitted (of the objects drawn)
  std::size_t outside = 0;                  // rejected: entirely outside a clip plane
  std::size_t clipped = 0;                  // cut by a clip plane
  std::size_t culled = 0;                   // back faces
  std::size_t zero_area = 0;                // no area after snapping
  std::size_t no_pixels = 0;  // inside the guard band but off the viewport, or between pixel centres
  std::size_t set_up = 0;     // reached the bins
  std::size_t fragments = 0;  // pixels shaded
  // Occlusion culling's saved work: (triangle, tile) pairs skipped whole, and 4×2 pixel quads of the
  // triangles drawn skipped because their block was behind (SIMD path).
  std::size_t occluded_tile_triangles = 0;
  std::size_t occluded_quads = 0;
  std::size_t simd_tiles = 0;          // tiles drawn on the SIMD path (0 where the CPU has no 8-lane target)
  std::size_t photosphere_pixels = 0;  // pixels (some sample at the far plane) given the scene's photosphere
};

// Per-vertex values interpolated over a triangle.
struct Varyings {
  glm::vec3 world{0.0f};
  glm::vec3 normal{0.0f};
  glm::vec2 uv{0.0f};
  glm::vec3 colour{0.0f};  // per-vertex shading only
};

struct ClipVertex {
  glm::vec4 clip{0.0f};
  Varyings v;
};

// --- vertex stage: model, normal and clip transforms (and, with per-vertex shading, the colour).
std::vector<ClipVertex> transform_vertices(const Object& object, const Camera& camera,
                                           const Lighting& lighting, ShadingFrequency shading);

// --- clip stage: Sutherland–Hodgman in homogeneous clip space against the near and far planes and a
// guard band kGuardBandPixels beyond the viewport (x and y are never clipped inside it).
// Bit i set: the vertex is outside plane i (near, far, and the guard band's left, right, bottom, top).
unsigned outcode(const glm::vec4& clip, const glm::vec2& guard);
// The guard band as |x| <= guard.x · w, |y| <= guard.y · w for a width × height viewport.
glm::vec2 guard_band(int width, int height);
// Clips a triangle; writes the polygon (0 or 3..kMaxClipVertices vertices, same winding) and returns
// its vertex count.
int clip_triangle(const std::array<ClipVertex, 3>& in, const glm::vec2& guard,
                  std::array<ClipVertex, kMaxClipVertices>& out);

// --- setup stage: viewport transform, snapping to kSubpixelBits of sub-pixel precision, back-face
// culling, zero-area rejection, integer edge functions with the top-left fill rule.
struct SetupTriangle {
  // Edge i (opposite vertex i) at the centre of pixel (x, y): e_i = c[i] + x·step_x[i] + y·step_y[i],
  // in sub-pixel² units, with the top-left rule's bias folded into c: covered when all e_i >= 0.
  // dx[i], dy[i] are the steps per sub-pixel unit (for sample offsets).
  std::array<std::int64_t, 3> c{}, step_x{}, step_y{}, dx{}, dy{};
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;   // inclusive pixel bounds, within the viewport
  float inv_area2 = 0;                    // 1 / (twice the area), sub-pixel² units
  std::array<float, 3> z{}, inv_w{};      // window depth and 1/w per vertex
  std::array<std::uint32_t, 3> vertex{};  // indices of the three vertices' varyings
};
enum class SetupResult { drawn, culled, zero_area, no_pixels };
// Sets up a triangle whose vertices all lie inside the guard band (w > 0).
SetupResult setup_triangle(const std::array<const ClipVertex*, 3>& v,
                           const std::array<std::uint32_t, 3>& index, int width, int height, CullMode cull,
                           SetupTriangle& out);

// Whether no sample of the pixels [x0, x1] × [y0, y1] (inclusive) can be covered by t: some edge is
// negative over the whole rectangle. Edges are linear, so an edge's largest value is at the corner its
// steps point to; kSampleMargin widens that by the most any sample offset (half a pixel in x and in y)
// adds. Conservative: a rectangle it rejects has no covered sample, for 1 or 4 samples per pixel.
inline bool rect_outside(const SetupTriangle& t, int x0, int y0, int x1, int y1) {
  constexpr std::int64_t kSampleMargin = kSubpixelScale / 2;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::int64_t x = t.step_x[i] > 0 ? x1 : x0, y = t.step_y[i] > 0 ? y1 : y0;
    const std::int64_t margin =
        ((t.dx[i] < 0 ? -t.dx[i] : t.dx[i]) + (t.dy[i] < 0 ? -t.dy[i] : t.dy[i])) * kSampleMargin;
    if (t.c[i] + x * t.step_x[i] + y * t.step_y[i] + margin < 0) return true;
  }
  return false;
}

// --- bin stage: each triangle into the kTileSize × kTileSize tiles its bounds touch, less those it
// trivially rejects (rect_outside), so a large or thin triangle is not binned where it has no pixel. Tiles
// are independent after binning, so threads draw them.
struct TileBins {
  int columns = 0, rows = 0;
  std::vector<std::vector<std::uint32_t>> triangles;  // per tile (row-major), in submission order
};
TileBins make_bins(int width, int height);
void bin_triangles(const std::vector<SetupTriangle>& triangles, TileBins& bins);

// --- traverse stage: the pixels of one tile, edge functions stepped incrementally, 1 or 4 samples (the
// SIMD path also rejects whole kDepthBlockSize² blocks with rect_outside for triangles whose edge values
// need its double lanes: the large ones). Shading follows per fragment (raster_tile.h): world position,
// normal and uv interpolated perspective-correctly (eq. 7.13: value/w and 1/w, then divided), then
// shading.h; textures take their level of detail per 2×2 pixel quad (even x and y at its corner) from the
// uv differences between its pixel centres, as GPUs do. Per-vertex (Gouraud) shading evaluates eq. 7.6 at
// the vertices, without textures or maps, and interpolates the colour.
// Calls fragment(x, y, e, mask) for every pixel of the tile rectangle [tx0, tx1] × [ty0, ty1] (inclusive)
// where at least one of the Samples samples (1 or 4, kSamplePositions*) is covered; e holds the edge
// values at the pixel centre, bit s of mask says sample s is covered.
template <int Samples, class Fragment>
void traverse(const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, Fragment&& fragment) {
  const int x0 = t.x0 > tx0 ? t.x0 : tx0, x1 = t.x1 < tx1 ? t.x1 : tx1;
  const int y0 = t.y0 > ty0 ? t.y0 : ty0, y1 = t.y1 < ty1 ? t.y1 : ty1;
  if (x0 > x1 || y0 > y1) return;
  std::array<std::int64_t, 3> row;
  for (int i = 0; i < 3; ++i) row[i] = t.c[i] + x0 * t.step_x[i] + y0 * t.step_y[i];
  // Sample offsets from the pixel centre in sub-pixel units (exact: multiples of 1/8 pixel).
  constexpr auto offset = [](float p) { return static_cast<std::int64_t>((p - 0.5f) * kSubpixelScale); };
  for (int y = y0; y <= y1; ++y) {
    std::array<std::int64_t, 3> e = row;
    for (int x = x0; x <= x1; ++x) {
      unsigned mask = 0;
      if constexpr (Samples == 1) {
        mask = (e[0] | e[1] | e[2]) >= 0 ? 1u : 0u;
      } else {
        static_assert(Samples == 4, "1 or 4 samples");
        for (int s = 0; s < 4; ++s) {
          const std::int64_t ox = offset(kSamplePositions4[static_cast<std::size_t>(s)].x);
          const std::int64_t oy = offset(kSamplePositions4[static_cast<std::size_t>(s)].y);
          const std::int64_t s0 = e[0] + ox * t.dx[0] + oy * t.dy[0];
          const std::int64_t s1 = e[1] + ox * t.dx[1] + oy * t.dy[1];
          const std::int64_t s2 = e[2] + ox * t.dx[2] + oy * t.dy[2];
          if ((s0 | s1 | s2) >= 0) mask |= 1u << s;
        }
      }
      if (mask) fragment(x, y, e, mask);
      for (int i = 0; i < 3; ++i) e[i] += t.step_x[i];
    }
    for (int i = 0; i < 3; ++i) row[i] += t.step_y[i];
  }
}

// --- the whole pipeline
// Draws every object of the scene into fb (not cleared first). Pixel (x, y) has its centre at
// (x + 0.5, y + 0.5), y up; depth is NDC z mapped to [0, 1], tested LESS and written; counter-clockwise
// triangles are front faces. With 4× MSAA, coverage and depth are per sample and a pixel is shaded once
// per triangle at its centre. Then, with a photosphere, every sample still at depth >= 1 (nothing drawn
// there) takes it along its pixel centre's direction (draw_photosphere, rows split over the threads).
RasterStats draw(const Scene& scene, const Camera& camera, Framebuffer& fb,
                 const RasterOptions& options = {});
// Clears to the scene's clear colour and depth 1, draws, resolves: one frame.
ColorImage render_frame(const Scene& scene, const Camera& camera, int width, int height, int samples = 1,
                        const RasterOptions& options = {});

}  // namespace mtp::render
