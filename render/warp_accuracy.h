// warp_accuracy.h: how far a warped frame is from the frame re-rendered at the target pose, the measures of
// issue 11's accuracy table.
//
// Models: the displacement of scene points through depth (the re-rendered frame's depth buffer names the
// scene point X each of its pixels q shows; the stale frame shows X where the rendered camera saw it, p =
// proj_rendered(X); a warp moves that content to W(p); the displacement is |W(p) − q| in target pixels);
// and an image difference (mean absolute RGB difference, PSNR over 255²). The warps: none (the stale
// image, W(p) = p), rotational (W(p) = H⁻¹·p, render/rotational_warp.h), positional (the rendered pixel
// containing p reprojected through its own depth, render/positional_warp.h, then rounded to the centre of
// the output pixel its one-pixel splat lands in, as the output image shows it: its displacement is then
// between pixel centres, 0, 1, √2, ... pixels). Points the rendered frame does not show (its depth at p
// differs from X's by more than kVisibleDepthTolerance: X hidden, or a sub-pixel sliver at a silhouette)
// have no image to warp and are left out: they are the positional warp's holes. Ignores: background pixels
// (no depth, no point; the rotational warp is exact for them), sub-pixel colour error.
#pragma once

#include <cstddef>
#include <vector>

#include "render/camera.h"
#include "render/image.h"

namespace mtp::render {

inline constexpr double kVisibleDepthTolerance = 0.01;  // relative view depth: the same surface

enum class WarpKind { none, rotational, positional };

struct Displacement {
  double mean_px = 0, p99_px = 0, max_px = 0;
  std::size_t points = 0;  // scene points measured
};

// Over the target frame's pixels with geometry (window depth < 1, and mask[i] where given).
Displacement scene_point_displacement(WarpKind warp, const DepthImage& rendered_depth, const Camera& rendered,
                                      const DepthImage& target_depth, const Camera& target,
                                      const std::vector<bool>* mask = nullptr);

// Pixels at least `margin` pixels from a depth edge: every view depth in the (2·margin + 1)² square
// around them is within `relative` of the pixel's (the background, window depth 1, only matches itself).
inline constexpr double kDepthEdgeRelative = 0.05;
std::vector<bool> away_from_depth_edges(const DepthImage& depth, double near, double far, int margin,
                                        double relative = kDepthEdgeRelative);

struct ImageDifference {
  double mean_abs = 0;  // per R, G, B channel, 0..255
  double psnr_db = 0;   // +inf for identical images
  std::size_t pixels = 0;
};
// Over the pixels where mask[i] (all without one); the images must have the same size.
ImageDifference image_difference(const ColorImage& a, const ColorImage& b,
                                 const std::vector<bool>* mask = nullptr);

}  // namespace mtp::render
