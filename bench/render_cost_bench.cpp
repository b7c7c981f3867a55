// render_cost_bench: measures the rasterizer's frame time over a sweep of the spec scene and fits the
// render-time cost model (render/cost_model.h) to it, as the pipeline's raster_model render cost reads it.
//
// Sweep: the spec's UV sphere of 10k and 100k triangles (and 1M with --with-1m) × 1080×1200 and
// 2160×2160 × without and with 4× MSAA × untextured and textured × 1 and 2 threads × the eye at 1.5
// (the spec's), 2, 3 and 6 from the sphere's centre along +Z (covered pixels vary apart from triangles:
// about 70 %, 29 %, 11 % and 2.5 % of the 1080×1200 image; the whole sphere stays in view, so nothing is
// clipped: nearer eyes clip the sphere at the guard band, a path this model does not cover). A frame is timed
// as render_bench times it (scene-spec.md §6: clear, draw, MSAA resolve; median of at least 7 frames after 3
// warm-up ones and at least min_seconds); its features are the rasterizer's own counters (RasterStats). The
// model is fitted (by relative error, render/cost_model.h) on every configuration except those with the eye
// at 3 (held out: their residuals say how it predicts coverage it was not fitted to), and the residual table
// lists both. Baseline in the same run: a plain clear + copy of each resolution, which the model's constant
// and per-pixel terms should come close to. Usage: render_cost_bench [--force] [--with-1m] [--min-seconds S]
// [model.json]
//   model.json (default render_cost_model.json in the current folder) is written; an existing file is
//   refused unless --force (the bench never overwrites what it did not write).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "frame_timing.h"
#include "render/cost_model.h"
#include "render/rasterizer.h"
#include "render/scene.h"

using namespace mtp::render;
using mtp::bench::time_frames;

namespace {

constexpr double kDefaultMinSeconds = 0.3;
constexpr double kHeldOutDistance = 3.0;
constexpr double kDistances[] = {1.5, 2.0, 3.0, 6.0};
constexpr int kThreadCounts[] = {1, 2};

struct Config {
  int stacks;
  int width, height;
  int samples;
  bool textured;
  int threads;
  double distance;
  std::string name() const {
    const char* tris = stacks == 50 ? "10k" : stacks == 158 ? "100k" : "1M";
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s %dx%d %dx %s %dt d%.1f", tris, width, height, samples,
                  textured ? "tex" : "untex", threads, distance);
    return buf;
  }
};

const Scene& scene_for(int stacks, bool textured) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Scene>> cache;
  auto& s = cache[{stacks, textured}];
  if (!s) s = std::make_unique<Scene>(benchmark_scene(stacks, textured));
  return *s;
}

struct Row {
  Config c;
  CostSample sample;
  bool held_out;
};

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto args = mtp::bench::parse_sweep_args(argc, argv, "render_cost_bench", "render_cost_model.json",
                                                 kDefaultMinSeconds, exit_code);
  if (!args) return exit_code;
  const bool with_1m = args->with_1m;
  const double min_seconds = args->min_seconds;
  const std::filesystem::path& out = args->out;

  std::printf("render_cost_bench: frame times of the spec scene and the cost model fitted to them\n");
  mtp::bench::print_load("at the start");
  for (const auto& [w, h] : {std::pair{1080, 1200}, std::pair{2160, 2160}}) {
    Framebuffer fb(w, h);
    ColorImage img(w, h);
    const auto t = time_frames(
        [&] {
          fb.clear(Rgba8(26, 26, 38, 255), 1.0f);
          fb.resolve_into(img);
        },
        min_seconds);
    std::printf("baseline: clear + copy %dx%d: median %.3f ms\n", w, h, t.median_ms);
  }

  std::vector<int> stacks{50, 158};
  if (with_1m) stacks.push_back(500);
  std::vector<Row> rows;
  std::printf("\n%-34s %9s %9s %10s %12s %9s\n", "configuration", "ms", "cpu ms", "triangles", "set up",
              "fragments");
  for (const int threads : kThreadCounts)
    for (const int st : stacks)
      for (const auto& [w, h] : {std::pair{1080, 1200}, std::pair{2160, 2160}})
        for (const int samples : {1, 4})
          for (const bool textured : {false, true})
            for (const double d : kDistances) {
              const Config c{st, w, h, samples, textured, threads, d};
              const Scene& scene = scene_for(st, textured);
              Camera camera = benchmark_camera(w, h);
              camera.world_from_eye[3] = glm::dvec4(0.0, 0.0, d, 1.0);
              Framebuffer fb(w, h, samples);
              ColorImage img(w, h);
              RasterOptions options;
              options.threads = threads;
              RasterStats stats;
              const auto t = time_frames(
                  [&] {
                    fb.clear(scene.clear_color, 1.0f);
                    stats = draw(scene, camera, fb, options);
                    if (samples > 1) fb.resolve_into(img);
                  },
                  min_seconds);
              FrameFeatures f;
              f.triangles = double(stats.triangles);
              f.visible_triangles = double(stats.set_up);
              f.pixels = double(w) * h;
              f.fragments = double(stats.fragments);
              f.samples = samples;
              f.textured = textured;
              f.threads = threads;
              rows.push_back({c, {f, t.median_ms}, d == kHeldOutDistance});
              std::printf("%-34s %9.3f %9.3f %10zu %12zu %9zu\n", c.name().c_str(), t.median_ms,
                          t.cpu_median_ms, stats.triangles, stats.set_up, stats.fragments);
              std::fflush(stdout);
            }
  mtp::bench::print_load("at the end");

  std::vector<CostSample> fit_set, held;
  for (const Row& r : rows) (r.held_out ? held : fit_set).push_back(r.sample);
  CostModel model = fit_cost_model(fit_set);
  char source[256];
  std::snprintf(
      source, sizeof source,
      "bench/render_cost_bench (%zu configurations fitted, %zu held out: the eye at %.1f), median of "
      ">= 7 frames and >= %.2f s each",
      fit_set.size(), held.size(), kHeldOutDistance, min_seconds);
  model.source = source;

  std::printf("\ncoefficients (ms per unit)\n%-26s", "term");
  for (const ThreadCost& t : model.by_threads)
    std::printf(" %14s", (std::to_string(t.threads) + " thread(s)").c_str());
  std::printf("\n");
  for (std::size_t k = 0; k < kCostTermCount; ++k) {
    std::printf("%-26s", std::string(kCostTermNames[k]).c_str());
    for (const ThreadCost& t : model.by_threads) std::printf(" %14.6g", t.coefficients[k]);
    std::printf("\n");
  }
  std::printf("\n%-34s %9s %9s %8s %s\n", "configuration", "measured", "predicted", "error %", "set");
  for (const Row& r : rows) {
    const double p = model.predict(r.sample.features);
    std::printf("%-34s %9.3f %9.3f %+8.1f %s\n", r.c.name().c_str(), r.sample.ms, p,
                100.0 * (p - r.sample.ms) / r.sample.ms, r.held_out ? "held out" : "fit");
  }
  std::printf("\n%-10s %-9s %8s %9s %11s %9s %9s %8s\n", "threads", "set", "samples", "rms ms", "max abs ms",
              "rms rel %", "max rel %", "R^2");
  for (const ThreadCost& t : model.by_threads) {
    std::vector<CostSample> h;
    for (const CostSample& s : held)
      if (s.features.threads == t.threads) h.push_back(s);
    const CostResiduals hr = cost_residuals(model, h);
    for (const auto& [set, r] : {std::pair{"fit", t.fit}, std::pair{"held out", hr}})
      std::printf("%-10d %-9s %8zu %9.3f %11.3f %9.1f %9.1f %8.4f\n", t.threads, set, r.samples, r.rms_ms,
                  r.max_abs_ms, 100.0 * r.rms_relative, 100.0 * r.max_relative, r.r_squared);
  }
  write_cost_model(out, model);
  std::printf("\nwrote %s\n", out.string().c_str());
}
