// distortion_mesh.h: the lens correction through a grid of vertices, as GPU compositors apply it.
//
// Models: instead of evaluating the radial polynomial at every pixel (render/distortion_pass.h), a
// compositor lays a coarse mesh over the screen whose vertices carry, per colour channel, the rendered-
// image point the lens model (sim/core/lens_distortion.h) gives them, optionally followed by the
// timewarp homography (render/rotational_warp.h); between vertices the mapping is interpolated
// bilinearly over each cell (a GPU interpolates linearly over the two triangles of the cell; bilinear is
// the smooth choice over a quad), then the rendered image is sampled there as the per-pixel pass does
// (render/bilinear.h: three fetches, one per channel). The cost moves from per-pixel polynomials to
// per-vertex ones; the price is the interpolation error, which falls with the square of the cell size
// where the mapping is smooth and is largest at the rim, where the polynomial bends most. `max_error`
// measures it against the exact mapping. Ignores: the mesh's triangle rasterization (a pass over pixels
// with interpolated coordinates is what it computes), culling cells outside the lens's visible circle.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

#include "render/bilinear.h"
#include "render/image.h"
#include "sim/core/lens_distortion.h"

namespace mtp::render {

class DistortionMesh {
 public:
  // A grid over a width × height screen with vertices every `cell` pixels (cell >= 1) on pixel
  // boundaries, the last row and column at the image edge. `homography`, when given, maps the lens's
  // points (display pixels) on to rendered pixels (a fused timewarp); the vertex keeps the dehomogenised
  // point. Throws std::invalid_argument for a bad size or cell, or a lens that fails validation.
  DistortionMesh(int width, int height, int cell, const LensDistortion& lens,
                 const std::optional<glm::dmat3>& homography = std::nullopt);

  int width() const { return width_; }
  int height() const { return height_; }
  int cell() const { return cell_; }
  int vertex_count() const { return columns_ * rows_; }
  // The interpolated rendered point for screen pixel coordinates p (y up) in channel k.
  glm::dvec2 rendered_point(const glm::dvec2& p, int k) const;

 private:
  friend void mesh_distortion_pass(const ColorImage&, const DistortionMesh&, ColorImage&, Border);
  int width_, height_, cell_, columns_, rows_;
  // Per vertex (row-major, from the bottom), per channel: the rendered point.
  std::vector<std::array<glm::vec2, 3>> vertices_;
};

// The exact mapping a mesh interpolates: lens (then homography) at p for channel k.
glm::dvec2 exact_rendered_point(const LensDistortion& lens, const std::optional<glm::dmat3>& homography,
                                const glm::dvec2& p, int k);

// The largest distance (rendered pixels, over every pixel centre and channel) between the mesh's
// interpolated point and the exact mapping, and where it is.
struct MeshError {
  double max_px = 0, mean_px = 0;
  glm::dvec2 worst_pixel{0.0, 0.0};
};
MeshError max_error(const DistortionMesh& mesh, const LensDistortion& lens,
                    const std::optional<glm::dmat3>& homography = std::nullopt);

// dst(p)_k = channel k of src(mesh.rendered_point(p, k)), alpha 255, each pixel's point interpolated
// incrementally along its cell's row span. dst must be the mesh's size and not src.
void mesh_distortion_pass(const ColorImage& src, const DistortionMesh& mesh, ColorImage& dst, Border border);

}  // namespace mtp::render
