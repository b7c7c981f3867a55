// render_bench: frame times of the spec scene (scene-spec.md §6) with the software rasterizer, and the
// ray caster's primary rays per second, each against a baseline measured in the same run:
//   frames: a plain clear + copy of the 1080×1200 framebuffer (what every frame costs at least);
//   rays:   generating the same primary rays without tracing them.
// Per configuration: 3 warm-up frames, then at least 7 frames and 1.5 s; median and min-max.
// Usage: render_bench [min_seconds]   (default 1.5)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "render/rasterizer.h"
#include "render/ray_caster.h"
#include "render/scene.h"

using namespace mtp::render;

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double median_ms, min_ms, max_ms;
  std::size_t frames;
};

Timing time_frames(const std::function<void()>& frame, double min_seconds) {
  for (int i = 0; i < 3; ++i) frame();
  std::vector<double> ms;
  const auto start = Clock::now();
  while (ms.size() < 7 || std::chrono::duration<double>(Clock::now() - start).count() < min_seconds) {
    const auto t0 = Clock::now();
    frame();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.front(), ms.back(), ms.size()};
}

}  // namespace

int main(int argc, char** argv) {
  const double min_seconds = argc > 1 ? std::atof(argv[1]) : 1.5;
  const int W = 1080, H = 1200;
  const Camera camera = benchmark_camera(W, H);
  std::printf("render_bench: %dx%d, the spec scene; ratio = median / baseline median\n\n", W, H);
  std::printf("%-34s %9s %9s %9s %7s %9s  %s\n", "frame", "median ms", "min ms", "max ms", "frames", "ratio",
              "check values (coverage, mean R G B)");

  ColorImage out(W, H);
  double baseline = 0;
  {
    Framebuffer fb(W, H);
    const Rgba8 clear(26, 26, 38, 255);
    const Timing t = time_frames(
        [&] {
          fb.clear(clear, 1.0f);
          fb.resolve_into(out);
        },
        min_seconds);
    baseline = t.median_ms;
    std::printf("%-34s %9.3f %9.3f %9.3f %7zu %9.2f\n", "clear + copy (baseline)", t.median_ms, t.min_ms,
                t.max_ms, t.frames, 1.0);
  }
  struct Config {
    const char* name;
    int stacks;
    bool textured;
    int samples;
    int threads;  // tiles traversed and shaded on this many threads
  };
  const Config configs[] = {
      {"raster 10k", 50, false, 1, 1},           {"raster 10k textured", 50, true, 1, 1},
      {"raster 100k", 158, false, 1, 1},         {"raster 100k, 2 threads", 158, false, 1, 2},
      {"raster 100k textured", 158, true, 1, 1}, {"raster 100k textured, 2 threads", 158, true, 1, 2},
      {"raster 100k 4x MSAA", 158, false, 4, 1}, {"raster 100k 4x MSAA, 2 threads", 158, false, 4, 2}};
  for (const Config& c : configs) {
    const Scene scene = benchmark_scene(c.stacks, c.textured);
    Framebuffer fb(W, H, c.samples);
    RasterOptions options;
    options.threads = c.threads;
    const Timing t = time_frames(
        [&] {
          fb.clear(scene.clear_color, 1.0f);
          draw(scene, camera, fb, options);
          fb.resolve_into(out);
        },
        min_seconds);
    const CheckValues v = check_values(out, scene.clear_color);
    std::printf("%-34s %9.3f %9.3f %9.3f %7zu %9.2f  %.4f %.2f %.2f %.2f\n", c.name, t.median_ms, t.min_ms,
                t.max_ms, t.frames, t.median_ms / baseline, v.coverage, v.mean_r, v.mean_g, v.mean_b);
  }

  std::printf("\n%-34s %9s %12s %9s\n", "ray caster (one frame of primary rays)", "seconds", "rays/s",
              "ratio");
  const Scene scene = benchmark_scene(158, false);
  const auto b0 = Clock::now();
  const RayCaster rc(scene);
  const double build_s = std::chrono::duration<double>(Clock::now() - b0).count();
  const double rays = double(W) * H;
  // Baseline: the same rays, generated and summed (so they are not optimised away), not traced.
  double sink = 0;
  const auto g0 = Clock::now();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) sink += camera.ray_direction({x + 0.5, y + 0.5}).z;
  const double gen_s = std::chrono::duration<double>(Clock::now() - g0).count();
  const auto r0 = Clock::now();
  const ColorImage img = rc.render(camera);
  const double trace_s = std::chrono::duration<double>(Clock::now() - r0).count();
  const CheckValues v = check_values(img, scene.clear_color);
  std::printf("%-34s %9.3f %12.3g %9.2f\n", "generate rays (baseline)", gen_s, rays / gen_s, 1.0);
  std::printf("%-34s %9.3f %12.3g %9.2f  %.4f %.2f %.2f %.2f\n", "trace + shade 100k", trace_s,
              rays / trace_s, trace_s / gen_s, v.coverage, v.mean_r, v.mean_g, v.mean_b);
  std::printf("BVH build (100k, SAH, %zu nodes, depth %d): %.3f s   (checksum %.1f)\n", rc.bvh().node_count(),
              rc.bvh().depth(), build_s, sink);
}
