// photosphere_bench: what a photosphere (render/photosphere.h) adds to a frame, against the frame without
// it, measured in the same run: the spec scene (scene-spec.md, 100k triangles, untextured) at 1080×1200 drawn
// by render_frame with the clear colour behind it, then with an equirectangular (2048×1024) and a cube map
// (6 × 512²) photosphere; and the photosphere alone (no objects: every pixel sampled). 1 and 2 threads.
// Per configuration: 3 warm-up frames, then at least 7 frames and min_seconds; median and min-max.
// Usage: photosphere_bench [min_seconds]   (default 1)
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "frame_timing.h"
#include "render/photosphere.h"
#include "render/rasterizer.h"
#include "render/scene.h"

using namespace mtp::render;

namespace {

// A smooth panorama (its colour follows the direction), so the sample is not a cache-friendly constant.
ColorImage gradient(int width, int height) {
  ColorImage img(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      img.at(x, y) = Rgba8(static_cast<std::uint8_t>(255 * x / width),
                           static_cast<std::uint8_t>(255 * y / height), 128, 255);
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const double min_seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  constexpr int kWidth = 1080, kHeight = 1200;
  const Camera cam = benchmark_camera(kWidth, kHeight);
  const Scene plain = benchmark_scene(158, false);
  std::array<ColorImage, 6> faces;
  for (auto& f : faces) f = gradient(512, 512);
  const auto equirect = std::make_shared<const Photosphere>(Photosphere::equirect(gradient(2048, 1024)));
  const auto cube = std::make_shared<const Photosphere>(Photosphere::cube(faces));
  mtp::bench::print_load("before");
  std::printf("%-34s %8s %8s %8s %8s\n", "configuration (1080x1200)", "threads", "median", "min", "max");
  for (const int threads : {1, 2}) {
    RasterOptions options;
    options.threads = threads;
    double base = 0;
    for (const auto& [name, objects, sphere] :
         {std::tuple{"100k, clear colour", true, std::shared_ptr<const Photosphere>()},
          std::tuple{"100k, equirect 2048x1024", true, equirect},
          std::tuple{"100k, cube 6x512^2", true, cube},
          std::tuple{"no objects, equirect 2048x1024", false, equirect},
          std::tuple{"no objects, cube 6x512^2", false, cube}}) {
      Scene s = objects ? plain : Scene{};
      s.photosphere = sphere;
      const auto t =
          mtp::bench::time_frames([&] { render_frame(s, cam, kWidth, kHeight, 1, options); }, min_seconds);
      if (base == 0) base = t.median_ms;
      std::printf("%-34s %8d %6.2f ms %6.2f ms %6.2f ms  (%.2fx the clear-colour frame)\n", name, threads,
                  t.median_ms, t.min_ms, t.max_ms, t.median_ms / base);
    }
  }
  mtp::bench::print_load("after");
  return 0;
}
