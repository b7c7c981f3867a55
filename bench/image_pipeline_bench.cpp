// image_pipeline_bench: what the image path ([render] kind = "raster") costs against the analytic run.
//
// The quickstart's motion (a 100 °/s yaw turn, 90 Hz rolling panel, 8 ms frames) with the benchmark scene
// (scene-spec.md: the textured UV sphere of 158 stacks, 99 856 triangles, 1.5 m ahead of the head at
// rest) in front of a photosphere, at width × height per eye (the quickstart's field of view, 2 × 32.2°
// across at 1080 × 1200), `bands` reference bands per refresh. It runs the same experiment with kind none
// and with kind raster, and, in the same process, draws both eyes once at the poses of the run's
// refreshes: it prints simulated seconds per wall second of each run, the wall time per measured refresh
// of the image path beside the cost of drawing both eyes once (the target: at most 3×), and the
// process's peak RSS (run it at 10 and at 100 simulated seconds to compare; target within 1.1×).
// Usage: image_pipeline_bench [width=1080] [height=1200] [seconds=1] [bands=8] [threads=1]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "render/photosphere.h"
#include "render/rasterizer.h"
#include "sim/config/experiment_config.h"
#include "sim/pipeline/experiment.h"

using namespace mtp;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::shared_ptr<const render::Scene> bench_scene() {
  render::Scene s = render::benchmark_scene(158, true);
  for (render::Object& o : s.objects)
    o.model = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, -1.5)) * o.model;
  render::ColorImage pano(512, 256);
  for (int y = 0; y < pano.height; ++y)
    for (int x = 0; x < pano.width; ++x)
      pano.at(x, y) =
          ((x / 16 + y / 16) % 2) ? render::Rgba8(200, 200, 210, 255) : render::Rgba8(60, 70, 90, 255);
  s.photosphere = std::make_shared<const render::Photosphere>(render::Photosphere::equirect(std::move(pano)));
  return std::make_shared<const render::Scene>(std::move(s));
}

std::filesystem::path write_config(int width, int height, double seconds) {
  const double ppd = 15.0 * width / 1080.0;  // the quickstart's field of view at this resolution
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "image_pipeline_bench.toml";
  std::ofstream(file) << "[experiment]\nduration_s = " << seconds
                      << "\nwarmup_s = 0.2\n[motion]\nkind = \"constant_turn\"\nspeed_deg_s = 100.0\naxis = "
                         "\"yaw\"\n[display]\nrefresh_hz = 90.0\nvblank_ms = 1.0\nrows = "
                      << height << "\ncolumns = " << width
                      << "\nscanout = \"rolling\"\npixel_switch_ms = 0.1\n[app]\nrender_time_ms = 8.0\n"
                         "[metrics]\nlines = 32\npixels_per_degree = "
                      << ppd << "\n";
  return file;
}

}  // namespace

int main(int argc, char** argv) {
  const int width = argc > 1 ? std::atoi(argv[1]) : 1080, height = argc > 2 ? std::atoi(argv[2]) : 1200;
  const double seconds = argc > 3 ? std::atof(argv[3]) : 1.0;
  const int bands = argc > 4 ? std::atoi(argv[4]) : 8, threads = argc > 5 ? std::atoi(argv[5]) : 1;
  sim::ExperimentSpec spec = sim::load_experiment(write_config(width, height, seconds));
  double t0 = now_s();
  const sim::ExperimentResult none = sim::run_experiment(spec);
  const double none_s = now_s() - t0;

  spec.scene = bench_scene();
  spec.render.kind = sim::RenderKind::raster;
  spec.render.reference_bands = bands;
  spec.render.threads = threads;
  t0 = now_s();
  const sim::ExperimentResult image = sim::run_experiment(spec);
  const double image_s = now_s() - t0;

  // Both eyes drawn once, at the shown frames' poses (the sphere in and out of view as in the run).
  render::RasterOptions options;
  options.threads = threads;
  double draw_s = 0;
  int draws = 0;
  for (std::size_t i = 0; i < image.frames.size(); i += 4, ++draws) {
    const TimePoint t = image.frames[i].pose_time;
    const Pose head = spec.motion.truth->pose_at(t).pose;
    const double d0 = now_s();
    for (const metrics::EyeGeometry& e : spec.metric.model->eyes()) {
      const render::Camera c = render::eye_camera(head, e.offset, e.projection, 0.1, 100.0);
      const render::ColorImage img = render::render_frame(*spec.scene, c, width, height, 1, options);
      if (img.pixels.empty()) return 1;
    }
    draw_s += now_s() - d0;
  }
  const double both_eyes_s = draw_s / draws;
  const double per_refresh_s = (image_s - none_s) / double(image.measured);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("image_pipeline_bench: %d x %d per eye, %.0f simulated s, %d reference bands, %d thread(s)\n",
              width, height, seconds, bands, threads);
  std::printf("  kind none:    %8.3f s wall, %10.1f simulated s per wall s\n", none_s, seconds / none_s);
  std::printf(
      "  kind raster:  %8.3f s wall, %10.3f simulated s per wall s, %lld refreshes measured, %llu "
      "frames drawn\n",
      image_s, seconds / image_s, static_cast<long long>(image.measured),
      static_cast<unsigned long long>(image.frames_drawn));
  std::printf("  per measured refresh: %.2f ms; both eyes drawn once: %.2f ms; ratio %.2f (target <= 3)\n",
              per_refresh_s * 1e3, both_eyes_s * 1e3, per_refresh_s / both_eyes_s);
  std::printf("  geometric error %.3f px mean (analytic %.3f px), photometric MAE %.2f, PSNR %.1f dB\n",
              image.image_error_px.mean, image.error_px.mean, image.image_mae.mean, image.image_psnr_db.mean);
  std::printf("  peak RSS %ld kB, frames held at most %zu\n", ru.ru_maxrss, image.frames_kept_max);
  return 0;
}
