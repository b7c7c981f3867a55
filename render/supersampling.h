// supersampling.h: antialiasing by rendering more pixels than are shown (SSAA).
//
// Models: LaValle §7.2's supersampling: the frame is rendered at `factor`× the resolution in x and y
// through the same frustum (so factor² samples per shown pixel on an ordered grid, each shaded), then
// box-filtered down, each output channel the rounded mean of its factor × factor block. Compare MSAA
// (framebuffer.h, rasterizer.h), which shades once per pixel and keeps coverage and depth per sample.
// Ignores: rotated or jittered sample grids, wider reconstruction filters.
#pragma once

#include "render/camera.h"
#include "render/image.h"
#include "render/rasterizer.h"
#include "render/scene.h"

namespace mtp::render {

// The box-filtered image, width and height divided by factor (which must divide both).
ColorImage downsample(const ColorImage& image, int factor);
// The frame of `camera` (its projection's size) rendered at factor× and downsampled.
ColorImage render_supersampled(const Scene& scene, const Camera& camera, int factor,
                               const RasterOptions& options = {});

}  // namespace mtp::render
