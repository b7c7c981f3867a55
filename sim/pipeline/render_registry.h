// render_registry.h: the image path's renderer by kind ([render] kind), and what it is asked to draw.
// Models: none (the analytic metric alone: nothing is drawn) or raster (render/rasterizer.h): each
// application frame drawn per eye at its render pose through the metric's eye projections and offsets, the
// compositor's warps applied to the pixels, the panel composed line by line and measured against ideal images
// (sim/pipeline/image_measure.h). One entry per kind, as the other registries (sim/core/stage_registry.h).
// The reference (ideal) images are drawn by the rasterizer or, with reference = "ray", the ray caster
// (render/ray_caster.h). Ignores: the lens pass, the ray caster as the frames' renderer, beam racing
// slices drawn into a front buffer (each slice is drawn whole).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "sim/core/enum_names.h"
#include "sim/core/parameters.h"

namespace mtp::sim {

enum class RenderKind { none, raster };

// What draws the ideal images of the reference bands ([render] reference).
enum class ReferenceKind { raster, ray };
inline constexpr EnumNames<ReferenceKind, 2> kReferenceKindNames{
    {{ReferenceKind::raster, "raster"}, {ReferenceKind::ray, "ray"}}};

// What the image path draws and measures ([render]).
struct RenderSpec {
  RenderKind kind = RenderKind::none;
  int msaa = 1;             // samples per pixel: 1 or 4
  int threads = 1;          // the rasterizer's threads (the image is the same for every count)
  int reference_bands = 8;  // ideal images per refresh, each for its band of lines (up to every line)
  ReferenceKind reference = ReferenceKind::raster;  // what draws the ideal images
  double near_m = 0.1, far_m = 100.0;               // the eye cameras' clip planes
  bool drawn() const { return kind != RenderKind::none; }
};

struct RenderEntry {
  RenderKind kind;
  std::string_view name;                   // [render] kind = "..."
  std::string_view meaning;                // one line
  std::span<const std::string_view> keys;  // the keys its table takes besides kind
};

// Every render kind, in the enum's order.
std::span<const RenderEntry> render_entries();
const RenderEntry& render_entry(RenderKind kind);
std::string to_string(RenderKind kind);

// A [render] table read: its kind ("none" when absent), then that kind's keys; a key of another kind is
// an error naming the kinds it applies to.
RenderSpec read_render(const Parameters& table);

}  // namespace mtp::sim
