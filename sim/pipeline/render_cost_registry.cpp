#include "sim/pipeline/render_cost_registry.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "sim/core/enum_names.h"
#include "sim/core/random.h"
#include "sim/core/stage_registry.h"

namespace mtp::sim {

namespace {

RandomStream stream_for(std::uint64_t seed) {
  return RandomStream::for_component(seed, "render_cost");
}

// A reading with no file to read: `make` is the factory.
RenderCostReading made(RenderCostFactory make) {
  RenderCostReading r;
  r.load = [make = std::move(make)](const Parameters&) { return make; };
  return r;
}

RenderCostReading read_fixed(const Parameters&, const RenderCostContext& c) {
  return made([mean = c.mean](std::uint64_t) { return std::make_unique<FixedRenderCost>(mean); });
}

constexpr std::string_view kRandomKeys[] = {"sd_ms", "min_ms"};

RenderCostReading read_random(const Parameters& t, const RenderCostContext& c, RenderCostDistribution k) {
  const Duration sd = Duration::from_seconds(
      t.require_double("sd_ms", Range::closed(0, 1e6), "standard deviation of the render time, ms") * 1e-3);
  const Duration min = t.get_ms("min_ms", kMinRenderTime.millis(), Range::closed(1e-3, 1e6),
                                "draws below are redrawn (truncation); < [app] render_time_ms");
  if (min >= c.mean) t.fail("min_ms", "must be below [app] render_time_ms (the mean)");
  return made([k, mean = c.mean, sd, min](std::uint64_t seed) {
    return std::make_unique<RandomRenderCost>(k, mean, sd, min, stream_for(seed));
  });
}

constexpr std::string_view kMixtureKeys[] = {"body_sd_ms", "long_share", "long_ms", "long_sd_ms"};

// The long frames' share, mean and σ, and the body's σ; the body's mean follows from [app] render_time_ms.
RenderCostReading read_mixture(const Parameters& t, const RenderCostContext& c) {
  RenderTimeMixture m;
  m.mean = c.mean;
  m.body_sd = t.get_ms("body_sd_ms", 0.0, Range::closed(0, 1e6), "σ of the body's render times");
  m.long_share = t.get_double("long_share", 0.0, Range::half_open(0, 1), "the share of frames that are long");
  m.long_mean = t.get_ms("long_ms", c.mean.millis(), Range::closed(1e-3, 1e6),
                         "the long frames' mean render time; the body's mean is then ([app] render_time_ms "
                         "- long_share × long_ms) / (1 - long_share)");
  m.long_sd = t.get_ms("long_sd_ms", 0.0, Range::closed(0, 1e6), "σ of the long frames' render times");
  if (m.body_mean() < kMinRenderTime)
    t.fail("long_ms",
           "leaves the body a mean of " + to_string(m.body_mean()) +
               " ((render_time_ms - long_share × long_ms) / (1 - long_share)); it must be at least "
               "0.001 ms");
  return made([m](std::uint64_t seed) { return std::make_unique<MixtureRenderCost>(m, stream_for(seed)); });
}

constexpr std::string_view kEmpiricalKeys[] = {"path", "column", "order"};
constexpr EnumNames<bool, 2> kFrameOrderNames{{{false, "shuffle"}, {true, "sequence"}}};

RenderCostReading read_empirical(const Parameters& t, const RenderCostContext&) {
  RenderCostReading r;
  r.input = t.require_path("path",
                           "frame times in ms, one per line, or a CSV with a header; relative to "
                           "this file's folder");
  const std::string column = t.get_string("column", "", "the header's column; \"\" = a file of bare numbers");
  const bool sequence = t.get_enum("order", false, kFrameOrderNames,
                                   "shuffle: draw with replacement; sequence: replay in order, cycling");
  r.load = [path = r.input, column, sequence](const Parameters& table) -> RenderCostFactory {
    EmpiricalFrameTimes times;
    try {
      times = read_frame_times(path, column);
    } catch (const std::runtime_error& e) {
      table.fail("path", e.what());
    }
    auto shared = std::make_shared<const EmpiricalFrameTimes>(std::move(times));
    return [shared, sequence](std::uint64_t seed) {
      return std::make_unique<EmpiricalRenderCost>(*shared, sequence, stream_for(seed));
    };
  };
  return r;
}

constexpr std::string_view kRasterModelKeys[] = {"path",  "triangles", "visible_fraction", "covered_fraction",
                                                 "msaa",  "textured",  "threads",          "images",
                                                 "jitter"};

// The scene's defaults: 1 thread, no MSAA, untextured, 2 images; half the triangles visible (a convex mesh
// seen from afar, its back faces culled); no jitter.
RenderCostReading read_raster_model(const Parameters& t, const RenderCostContext& c) {
  const RasterCostScene def;
  RenderCostReading r;
  r.input = t.require_path("path",
                           "the cost model's coefficients (JSON, as bench/render_cost_bench writes them); "
                           "relative to this file's folder");
  RasterCostScene scene;
  render::FrameFeatures& f = scene.eye;
  f.pixels = c.eye_pixels;
  f.triangles =
      double(t.require_int("triangles", Range::closed(1, 1e9), "triangles submitted per eye image"));
  const double visible = t.get_double("visible_fraction", 0.5, Range::closed(0, 1),
                                      "the share of the triangles that survive culling and reach the "
                                      "bins: at most half for a convex mesh (back faces culled); a "
                                      "sphere of radius r seen from d: about (1 - r/d)/2");
  f.visible_triangles = visible * f.triangles;
  const double covered = t.require_double("covered_fraction", Range::closed(0, 1),
                                          "the share of an eye's pixels ([display] columns (half of them "
                                          "for a sideways panel) × rows) the scene covers");
  f.fragments = covered * f.pixels;
  f.samples =
      t.get_bool("msaa", def.eye.samples > 1, "4× MSAA (coverage and depth per sample, resolved)") ? 4 : 1;
  f.textured = t.get_bool("textured", def.eye.textured, "textured (trilinear) shading");
  f.threads = static_cast<int>(t.get_int("threads", def.eye.threads, Range::closed(1, 1024),
                                         "rasterizer threads (the model must have been fitted for them)"));
  scene.images = static_cast<int>(t.get_int("images", def.images, Range::closed(1, 2),
                                            "images drawn per frame: 2, one per eye; 1, one shared"));
  const double jitter =
      t.get_double("jitter", 0, Range::closed(0, 2),
                   "σ of the logarithm of a per-frame log-normal factor of mean 1 (0: every "
                   "frame takes the prediction)");
  r.load = [path = r.input, scene, jitter](const Parameters& table) -> RenderCostFactory {
    std::shared_ptr<const render::CostModel> model;
    try {
      model = std::make_shared<const render::CostModel>(render::read_cost_model(path));
      RasterModelRenderCost(model, scene, jitter, RandomStream(0));  // fails now, not per seed
    } catch (const std::exception& e) {
      table.fail("path", e.what());
    }
    return [model, scene, jitter, name = path.filename().string()](std::uint64_t seed) {
      return std::make_unique<RasterModelRenderCost>(model, scene, jitter, stream_for(seed), name);
    };
  };
  return r;
}

// One entry per kind, in the enum's order.
const RenderCostEntry kEntries[] = {
    {RenderCostKind::fixed, "fixed", "[app] render_time_ms, every frame", {}, read_fixed},
    {RenderCostKind::normal, "normal", "a truncated normal distribution of mean [app] render_time_ms",
     kRandomKeys,
     [](const Parameters& t, const RenderCostContext& c) {
       return read_random(t, c, RenderCostDistribution::normal);
     }},
    {RenderCostKind::log_normal, "log_normal",
     "a truncated log-normal distribution of mean [app] render_time_ms", kRandomKeys,
     [](const Parameters& t, const RenderCostContext& c) {
       return read_random(t, c, RenderCostDistribution::log_normal);
     }},
    {RenderCostKind::mixture, "mixture",
     "a normal body and a share of long frames (two normals) of mean [app] render_time_ms", kMixtureKeys,
     read_mixture},
    {RenderCostKind::empirical, "empirical", "measured frame times, drawn or replayed", kEmpiricalKeys,
     read_empirical},
    {RenderCostKind::raster_model, "raster_model", "a rasterizer cost model's prediction for a scene",
     kRasterModelKeys, read_raster_model},
};

// The [render_cost] kind key's meaning.
constexpr std::string_view kKindDoc =
    "the render time of each frame (sim/pipeline/render_cost.h): fixed at [app] "
    "render_time_ms, drawn from a normal or log-normal distribution with that mean or a "
    "mixture of a normal body and long frames, or drawn from (or replayed in) measured frame times, or "
    "predicted by a rasterizer cost "
    "model (render/cost_model.h) for a scene, drawing nothing";

}  // namespace

std::span<const RenderCostEntry> render_cost_entries() {
  return kEntries;
}

const RenderCostEntry& render_cost_entry(RenderCostKind kind) {
  return entry_of(render_cost_entries(), kind);
}

const RenderCostEntry& render_cost_entry(std::string_view name) {
  return entry_named(render_cost_entries(), name, "render cost kind");
}

std::string to_string(RenderCostKind kind) {
  return std::string(render_cost_entry(kind).name);
}

const RenderCostEntry& read_render_cost_kind(const Parameters& t) {
  const std::vector<std::string_view> names = entry_names(render_cost_entries());
  const RenderCostEntry& e = render_cost_entry(t.get_choice("kind", "fixed", names, kKindDoc));
  reject_keys_of_other_kinds(t, render_cost_entries(), e, "kind");
  return e;
}

RenderCostReading read_render_cost(const RenderCostEntry& e, const Parameters& t,
                                   const RenderCostContext& c) {
  RenderCostReading r;
  if (e.keys.empty()) {
    r = e.create(t, c);
  } else {
    const auto when = t.applies_when(entry_condition(render_cost_entries(), e, "kind"));
    r = e.create(t, c);
  }
  r.kind = e.kind;
  return r;
}

}  // namespace mtp::sim
