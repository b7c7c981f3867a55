// distortion_pass.h: the per-pixel lens-distortion correction with chromatic aberration, alone and fused
// with the rotational timewarp, over RGBA8 images.
//
// Models: scene-spec.md §7's compositor passes. Distortion: for output pixel centre p (y up), d = p − c,
// r² = |d|²/R0², and per channel k the rendered image is sampled at q_k = c + d·(1 + c1_k r² + c2_k r⁴
// + c3_k r⁶) (sim/core/lens_distortion.h: the forward model, no inverse needed), taking channel k of the
// bilinear fetch: three fetches per pixel, alpha 255. Fused: per channel the distorted point goes
// through the timewarp homography (render/rotational_warp.h), s_k = H·(q_k, 1), sampled at s_k/s_k.z:
// three homographies and three fetches per pixel, as a GPU compositor does in one pass. Written as
// H·(q_k, 1) = H·(c, 1) + scale_k·H·(d, 0), with H·(d, 0) stepped along the row, so each channel costs a
// multiply-add per component and one reciprocal. Outside the rendered image: the border policy of
// render/bilinear.h; points behind the rendered eye and the huge radii at a lens rim read the border.
// Ignores: distortion meshes (issue 11 part 4), filtering wider than bilinear at the compressed periphery.
#pragma once

#include <glm/mat3x3.hpp>

#include "render/bilinear.h"
#include "render/image.h"
#include "sim/core/lens_distortion.h"

namespace mtp::render {

// dst(p)_k = channel k of src(lens.rendered_from_screen(p, k)) for k = R, G, B; alpha 255. dst must not
// be src.
void distortion_pass(const ColorImage& src, const LensDistortion& lens, ColorImage& dst, Border border,
                     Kernel kernel = Kernel::simd);

// dst(p)_k = channel k of src(H·(lens.rendered_from_screen(p, k), 1)); the lens acts in display pixels
// and H maps them to rendered pixels (rotational_warp.h). dst must not be src.
void fused_timewarp_distortion_pass(const ColorImage& src, const glm::dmat3& H, const LensDistortion& lens,
                                    ColorImage& dst, Border border, Kernel kernel = Kernel::simd);

}  // namespace mtp::render
