#include "sim/pipeline/render_registry.h"

#include <vector>

#include "sim/core/stage_registry.h"

namespace mtp::sim {

namespace {

constexpr std::string_view kDrawnKeys[] = {"msaa",      "threads", "reference_bands",
                                           "reference", "near_m",  "far_m"};

const RenderEntry kEntries[] = {
    {RenderKind::none, "none", "nothing drawn: the analytic metric only", {}},
    {RenderKind::raster, "raster", "the tiled rasterizer draws each frame per eye", kDrawnKeys},
};

constexpr std::string_view kKindDoc =
    "the image path (sim/pipeline/image_measure.h): none: nothing drawn, the analytic metric only; raster: "
    "each frame drawn per eye by the rasterizer, warped and composed as the scanout reads it, and measured "
    "in the pixels shown against ideal images";

void read_drawn(const Parameters& t, RenderSpec& s) {
  s.msaa = static_cast<int>(t.get_int("msaa", s.msaa, Range::closed(1, 4), "samples per pixel: 1 or 4"));
  if (s.msaa != 1 && s.msaa != 4) t.fail("msaa", "must be 1 or 4, got " + std::to_string(s.msaa));
  s.threads = static_cast<int>(t.get_int("threads", s.threads, Range::closed(1, 64),
                                         "render threads (the images are the same for every count)"));
  s.reference_bands = static_cast<int>(
      t.get_int("reference_bands", s.reference_bands, Range::closed(1, 1e6),
                "ideal images per measured refresh, one per band of lines (more than the panel's lines: "
                "every line)"));
  s.reference =
      t.get_enum("reference", s.reference, kReferenceKindNames,
                 "what draws the reference bands' ideal images: raster (the rasterizer, at the "
                 "frames' msaa) or ray (the ray caster, one ray per pixel centre, render/ray_caster.h)");
  s.near_m = t.get_double("near_m", s.near_m, Range{0.0, 1e6, true, false}, "the eye cameras' near plane");
  s.far_m =
      t.get_double("far_m", s.far_m, Range{0.0, 1e9, true, false}, "the eye cameras' far plane; > near_m");
  if (!(s.far_m > s.near_m)) t.fail("far_m", "must be greater than near_m");
}

}  // namespace

std::span<const RenderEntry> render_entries() {
  return kEntries;
}

const RenderEntry& render_entry(RenderKind kind) {
  return entry_of(render_entries(), kind);
}

std::string to_string(RenderKind kind) {
  return std::string(render_entry(kind).name);
}

RenderSpec read_render(const Parameters& t) {
  const std::vector<std::string_view> names = entry_names(render_entries());
  const RenderEntry& e =
      entry_named(render_entries(), t.get_choice("kind", "none", names, kKindDoc), "render");
  reject_keys_of_other_kinds(t, render_entries(), e, "kind");
  RenderSpec s;
  s.kind = e.kind;
  if (!e.keys.empty()) {
    const auto when = t.applies_when(entry_condition(render_entries(), e, "kind"));
    read_drawn(t, s);
  }
  return s;
}

}  // namespace mtp::sim
