// simplify_bench: the book's "simplify the virtual world" (§7.4) as a measured curve: the spec's 100k
// sphere (and the 1M one with --with-1m) simplified by meshoptimizer (render/simplify.h) to a fraction of
// its triangles, then drawn as the spec scene (1080×1200, untextured, no MSAA, 1 thread): fraction kept →
// triangles → ms per frame (timed as render_bench times it) → mean absolute pixel difference against the
// full mesh's image (R, G, B, 0..255) and the share of pixels differing by more than kDiffersBy. Baseline
// in the same run: the full mesh (fraction 1), whose difference is 0 by construction.
// Usage: simplify_bench [--force] [--with-1m] [--min-seconds S] [curve.csv]
//   curve.csv (default simplify_curve.csv in the current folder) is written; an existing file is refused
//   unless --force.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "frame_timing.h"
#include "render/rasterizer.h"
#include "render/scene.h"
#include "render/simplify.h"

using namespace mtp::render;

namespace {
constexpr double kFractions[] = {1.0, 0.5, 0.25, 0.1, 0.05, 0.01};
constexpr double kNoErrorBound = 1.0;  // the sphere's radius: the triangle count alone stops the collapses
constexpr int kDiffersBy = 8;          // a pixel "differs" above this in R, G or B
constexpr int kWidth = 1080, kHeight = 1200;
}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto args =
      mtp::bench::parse_sweep_args(argc, argv, "simplify_bench", "simplify_curve.csv", 0.5, exit_code);
  if (!args) return exit_code;
  const bool with_1m = args->with_1m;
  const double min_seconds = args->min_seconds;
  const std::filesystem::path& out = args->out;
  std::ofstream csv(out);
  csv << "mesh,fraction,triangles,error,ms,cpu_ms,mean_abs_diff,share_differing,set_up,fragments\n";
  std::printf("simplify_bench: %dx%d, untextured, no MSAA, 1 thread; differing = any channel by > %d\n",
              kWidth, kHeight, kDiffersBy);
  mtp::bench::print_load("at the start");
  std::printf("%-6s %8s %10s %10s %9s %9s %14s %10s %8s %9s %10s\n", "mesh", "fraction", "triangles", "error",
              "ms", "cpu ms", "mean |diff|", "differing", "set up", "fragments", "simd tiles");
  std::vector<int> stacks{158};
  if (with_1m) stacks.push_back(500);
  const Camera camera = benchmark_camera(kWidth, kHeight);
  for (const int st : stacks) {
    const char* name = st == 158 ? "100k" : "1M";
    Scene scene = benchmark_scene(st, false);
    const Mesh full = scene.objects.at(0).mesh;
    ColorImage reference;
    for (const double fraction : kFractions) {
      const Simplified s = simplify(full, fraction, kNoErrorBound);
      scene.objects[0].mesh = s.mesh;
      Framebuffer fb(kWidth, kHeight);
      RasterStats stats;
      const auto t = mtp::bench::time_frames(
          [&] {
            fb.clear(scene.clear_color, 1.0f);
            stats = draw(scene, camera, fb);
          },
          min_seconds);
      const ColorImage img = fb.resolve();
      if (fraction == 1.0) reference = img;
      const double mad = mean_abs_difference(img, reference);
      const double share =
          double(count_differing(img, reference, kDiffersBy)) / (double(kWidth) * double(kHeight));
      std::printf("%-6s %8.2f %10zu %10.3g %9.3f %9.3f %14.4f %9.3f%% %8zu %9zu %10zu\n", name, fraction,
                  s.mesh.triangle_count(), s.error, t.median_ms, t.cpu_median_ms, mad, 100.0 * share,
                  stats.set_up, stats.fragments, stats.simd_tiles);
      std::fflush(stdout);
      csv << name << "," << fraction << "," << s.mesh.triangle_count() << "," << s.error << "," << t.median_ms
          << "," << t.cpu_median_ms << "," << mad << "," << share << "," << stats.set_up << ","
          << stats.fragments << "\n";
    }
  }
  mtp::bench::print_load("at the end");
  std::printf("wrote %s\n", out.string().c_str());
}
