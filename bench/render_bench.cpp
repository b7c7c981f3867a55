// render_bench: frame times of the spec scene (scene-spec.md §6) with the software rasterizer beside
// Mesa's llvmpipe drawing the same scene in the same run (bench/llvmpipe/), and the ray caster's primary
// rays per second, each against a baseline measured in the same run:
//   frames: a plain clear + copy of the 1080×1200 framebuffer (what every frame costs at least), and
//           llvmpipe's median for the same configuration and thread count (target: ours ≤ ½ of it);
//   rays:   generating the same primary rays without tracing them; traced and shaded (the frame), and
//           traced only (closest hits, no shading).
// Configurations: 10k, 100k and 1M triangles × 1080×1200 and 2160×2160 × without and with 4× MSAA ×
// untextured and textured × 1 and 2 threads. llvmpipe reads LP_NUM_THREADS when its first context is
// made, so the bench re-runs itself (--llvmpipe-child) per configuration and thread count with
// LP_NUM_THREADS set, just before measuring ours, and reads the child's times from a pipe. LP_NUM_THREADS=n
// gives llvmpipe n rasterizer threads, beside the calling thread, which runs the vertex stage and setup; ours
// does everything on n threads. Both images are checked: coverage and mean colour against each other (±0.002,
// ±1) and against the spec's table where it has a row. Per configuration: 3 warm-up frames, then at least 7
// frames and min_seconds; median and min-max. Usage: render_bench [min_seconds [filter]]   (default 1.5;
// filter: a substring of the configuration names, e.g. "100k 1080x1200 1x untex")
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "frame_timing.h"
#include "render/rasterizer.h"
#include "render/ray_caster.h"
#include "render/scene.h"
#ifdef MTPSIM_HAVE_OSMESA
#include "llvmpipe/llvmpipe_frame.h"
#endif

using namespace mtp::render;

namespace {

using Clock = std::chrono::steady_clock;
using mtp::bench::print_load;
using mtp::bench::time_frames;
using mtp::bench::Timing;

constexpr double kTargetRatio = 0.5;  // ours / llvmpipe, at the same thread count
constexpr double kCoverageTolerance = 0.002, kMeanTolerance = 1.0;  // scene-spec.md §9
constexpr int kThreadCounts[] = {1, 2};

struct Config {
  int stacks;  // 50, 158, 500: 10k, 100k, 1M triangles
  int width, height;
  int samples;
  bool textured;
  std::string name() const {
    const char* tris = stacks == 50 ? "10k" : stacks == 158 ? "100k" : "1M";
    return std::string(tris) + " " + std::to_string(width) + "x" + std::to_string(height) + " " +
           std::to_string(samples) + "x " + (textured ? "tex" : "untex");
  }
};

std::vector<Config> configs() {
  std::vector<Config> out;
  for (const int stacks : {50, 158, 500})
    for (const auto& [w, h] : {std::pair{1080, 1200}, std::pair{2160, 2160}})
      for (const int samples : {1, 4})
        for (const bool textured : {false, true}) out.push_back({stacks, w, h, samples, textured});
  return out;
}

// scene-spec.md §9, the rows llvmpipe's harness measured.
struct SpecRow {
  int stacks, width, samples;
  bool textured;
  CheckValues v;
};
constexpr SpecRow kSpec[] = {{50, 1080, 1, false, {0.6971, 106.95, 72.27, 52.61}},
                             {50, 1080, 1, true, {0.6971, 72.19, 43.10, 35.15}},
                             {158, 1080, 1, false, {0.6980, 107.08, 72.34, 52.64}},
                             {158, 1080, 1, true, {0.6980, 72.27, 43.11, 35.14}},
                             {158, 1080, 4, false, {0.6990, 107.08, 72.34, 52.64}},
                             {500, 1080, 1, false, {0.6981, 107.09, 72.35, 52.64}},
                             {50, 2160, 1, false, {0.6274, 98.85, 67.64, 51.15}},
                             {158, 2160, 1, false, {0.6282, 98.97, 67.71, 51.18}},
                             {158, 2160, 1, true, {0.6282, 67.64, 41.40, 35.42}},
                             {500, 2160, 1, false, {0.6283, 98.98, 67.72, 51.18}}};

const CheckValues* spec_row(const Config& c) {
  for (const SpecRow& r : kSpec)
    if (r.stacks == c.stacks && r.width == c.width && r.samples == c.samples && r.textured == c.textured)
      return &r.v;
  return nullptr;
}

bool agree(const CheckValues& a, const CheckValues& b) {
  return std::abs(a.coverage - b.coverage) <= kCoverageTolerance &&
         std::abs(a.mean_r - b.mean_r) <= kMeanTolerance && std::abs(a.mean_g - b.mean_g) <= kMeanTolerance &&
         std::abs(a.mean_b - b.mean_b) <= kMeanTolerance;
}

const Scene& scene_for(int stacks, bool textured) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Scene>> cache;
  auto& s = cache[{stacks, textured}];
  if (!s) s = std::make_unique<Scene>(benchmark_scene(stacks, textured));
  return *s;
}

bool selected(const Config& c, const char* filter) {
  return !filter || c.name().find(filter) != std::string::npos;
}

struct Measured {
  Timing t;
  CheckValues v;
};

#ifdef MTPSIM_HAVE_OSMESA
// The child: configuration `index` through llvmpipe: its renderer's name and one line of times.
int llvmpipe_child(double min_seconds, std::size_t index) {
  const std::vector<Config> all = configs();
  if (index >= all.size()) return 2;
  const Config& c = all[index];
  const Scene& scene = scene_for(c.stacks, c.textured);
  try {
    mtp::bench::LlvmpipeFrame gl(scene, benchmark_camera(c.width, c.height), c.width, c.height, c.samples);
    std::printf("LPR %s\n", mtp::bench::LlvmpipeFrame::renderer().c_str());
    const Timing t = time_frames([&] { gl.draw(); }, min_seconds);
    const CheckValues v = check_values(gl.image(), scene.clear_color);
    std::printf("LP %.6f %.6f %.6f %zu %.6f %.6f %.4f %.4f %.4f\n", t.median_ms, t.min_ms, t.max_ms, t.frames,
                t.cpu_median_ms, v.coverage, v.mean_r, v.mean_g, v.mean_b);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "llvmpipe: %s: %s\n", c.name().c_str(), e.what());
    return 1;
  }
  return 0;
}
#endif

// llvmpipe's times for configuration `index` at a thread count, from a child process (measured just
// before ours, so both see the machine's load of the same minute); nothing if it is not available.
std::optional<Measured> llvmpipe_times([[maybe_unused]] int threads, [[maybe_unused]] double min_seconds,
                                       [[maybe_unused]] std::size_t index) {
#ifdef MTPSIM_HAVE_OSMESA
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  char self[4096] = {};
  if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) return std::nullopt;
  const std::string cmd = std::string("'") + self + "' --llvmpipe-child " + std::to_string(min_seconds) +
                          " " + std::to_string(index);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return std::nullopt;
  std::optional<Measured> out;
  char line[512];
  static bool said = false;  // the renderer's name, once per run
  while (std::fgets(line, sizeof line, p)) {
    Measured m;
    std::size_t frames = 0;
    if (std::strncmp(line, "LPR ", 4) == 0 && !said) {
      std::printf("llvmpipe renderer: %s", line + 4);
      said = true;
    } else if (std::sscanf(line, "LP %lf %lf %lf %zu %lf %lf %lf %lf %lf", &m.t.median_ms, &m.t.min_ms,
                           &m.t.max_ms, &frames, &m.t.cpu_median_ms, &m.v.coverage, &m.v.mean_r, &m.v.mean_g,
                           &m.v.mean_b) == 9) {
      m.t.frames = frames;
      out = m;
    }
  }
  if (pclose(p) != 0) std::printf("llvmpipe: the child for %d threads failed (see stderr)\n", threads);
  return out;
#else
  return std::nullopt;
#endif
}

}  // namespace

int main(int argc, char** argv) {
#ifdef MTPSIM_HAVE_OSMESA
  if (argc > 1 && std::strcmp(argv[1], "--llvmpipe-child") == 0)
    return llvmpipe_child(argc > 2 ? std::atof(argv[2]) : 1.5,
                          argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 0);
#endif
  const double min_seconds = argc > 1 ? std::atof(argv[1]) : 1.5;
  const char* filter = argc > 2 ? argv[2] : nullptr;
  const int W = 1080, H = 1200;
  std::printf(
      "render_bench: the spec scene; ratio = our median / llvmpipe's median at the same thread count "
      "(target <= %.2f)\n\n",
      kTargetRatio);

  ColorImage out(W, H);
  {
    Framebuffer fb(W, H);
    const Rgba8 clear(26, 26, 38, 255);
    const Timing t = time_frames(
        [&] {
          fb.clear(clear, 1.0f);
          fb.resolve_into(out);
        },
        min_seconds);
    std::printf("baseline: clear + copy 1080x1200: median %.3f ms (min %.3f, max %.3f, %zu frames)\n\n",
                t.median_ms, t.min_ms, t.max_ms, t.frames);
  }
#ifndef MTPSIM_HAVE_OSMESA
  std::printf("llvmpipe: not available (built without OSMesa: install libosmesa6-dev)\n\n");
#endif

  std::printf("%-26s %3s %9s %17s %9s %17s %7s %6s %8s %8s %6s  %-30s %-30s %s\n", "configuration", "thr",
              "ours ms", "(min-max)", "llvm ms", "(min-max)", "ratio", "target", "ours cpu", "llvm cpu",
              "ratio", "ours: coverage, mean R G B", "llvmpipe: coverage, mean R G B",
              "same picture / llvmpipe = spec");
  const std::vector<Config> all = configs();
  std::size_t met = 0, compared = 0;
  print_load("at the start");
  for (const int threads : kThreadCounts) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Config& c = all[i];
      if (!selected(c, filter)) continue;
      const std::optional<Measured> lp = llvmpipe_times(threads, min_seconds, i);
      const Scene& scene = scene_for(c.stacks, c.textured);
      const Camera camera = benchmark_camera(c.width, c.height);
      Framebuffer fb(c.width, c.height, c.samples);
      ColorImage img(c.width, c.height);
      RasterOptions options;
      options.threads = threads;
      // As llvmpipe's frame: the MSAA resolve is timed; without MSAA the framebuffer is the image (llvmpipe
      // draws into OSMesa's buffer), so its copy out for the check values is not.
      const Timing t = time_frames(
          [&] {
            fb.clear(scene.clear_color, 1.0f);
            draw(scene, camera, fb, options);
            if (c.samples > 1) fb.resolve_into(img);
          },
          min_seconds);
      fb.resolve_into(img);
      const CheckValues v = check_values(img, scene.clear_color);
      std::printf("%-26s %3d %9.2f %8.2f-%-8.2f", c.name().c_str(), threads, t.median_ms, t.min_ms, t.max_ms);
      if (!lp) {
        std::printf(" %9s %17s %7s %6s %8.2f %8s %6s  %.4f %6.2f %6.2f %6.2f\n", "n/a", "", "", "",
                    t.cpu_median_ms, "", "", v.coverage, v.mean_r, v.mean_g, v.mean_b);
        continue;
      }
      const Measured& m = *lp;
      const double ratio = t.median_ms / m.t.median_ms;
      ++compared;
      met += ratio <= kTargetRatio;
      const CheckValues* spec = spec_row(c);
      std::printf(
          " %9.2f %8.2f-%-8.2f %7.3f %6s %8.2f %8.2f %6.3f  %.4f %6.2f %6.2f %6.2f    %.4f %6.2f %6.2f %6.2f "
          "   %s / "
          "%s\n",
          m.t.median_ms, m.t.min_ms, m.t.max_ms, ratio, ratio <= kTargetRatio ? "met" : "MISS",
          t.cpu_median_ms, m.t.cpu_median_ms, t.cpu_median_ms / m.t.cpu_median_ms, v.coverage, v.mean_r,
          v.mean_g, v.mean_b, m.v.coverage, m.v.mean_r, m.v.mean_g, m.v.mean_b, agree(v, m.v) ? "yes" : "NO",
          spec ? (agree(m.v, *spec) ? "yes" : "NO") : "-");
      std::fflush(stdout);
    }
  }
  print_load("at the end");
  if (compared)
    std::printf("\ntarget (ours <= %.2f x llvmpipe) met on %zu of %zu configurations\n", kTargetRatio, met,
                compared);
  else
    std::printf("\nllvmpipe: not available (no times came back)\n");

  if (filter && std::string("rays").find(filter) == std::string::npos) return 0;
  std::printf("\n%-34s %9s %12s %9s\n", "ray caster (one frame of primary rays)", "seconds", "rays/s",
              "ratio");
  const Camera camera = benchmark_camera(W, H);
  const Scene& scene = scene_for(158, false);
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
  const ColorImage ray_img = rc.render(camera);
  const double trace_s = std::chrono::duration<double>(Clock::now() - r0).count();
  // Trace only: the same rays' closest hits (RayCaster::hit_mask), no shading.
  const auto m0 = Clock::now();
  const std::vector<bool> mask = rc.hit_mask(camera);
  const double mask_s = std::chrono::duration<double>(Clock::now() - m0).count();
  const double hit_fraction = double(std::count(mask.begin(), mask.end(), true)) / rays;
  const CheckValues v = check_values(ray_img, scene.clear_color);
  std::printf("%-34s %9.3f %12.3g %9.2f\n", "generate rays (baseline)", gen_s, rays / gen_s, 1.0);
  std::printf("%-34s %9.3f %12.3g %9.2f  %.4f %.2f %.2f %.2f\n", "trace + shade 100k", trace_s,
              rays / trace_s, trace_s / gen_s, v.coverage, v.mean_r, v.mean_g, v.mean_b);
  std::printf("%-34s %9.3f %12.3g %9.2f  %.4f hit\n", "trace only (closest hits) 100k", mask_s, rays / mask_s,
              mask_s / gen_s, hit_fraction);
  std::printf("BVH build (100k, SAH, %zu nodes, depth %d): %.3f s   (checksum %.1f)\n", rc.bvh().node_count(),
              rc.bvh().depth(), build_s, sink);
}
