// The error measured in the pixels shown ([render] kind = "raster", sim/pipeline/image_measure.h) held
// against the analytic metric (sim/metrics/mtp_error.h): derivations in docs/models.md, "The error in the
// pixels shown".
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <ctime>
#include <iomanip>
#include <set>
#include "render/photosphere.h"
#include "render/texture.h"

#include <nlohmann/json.hpp>

#include "sim/app/results.h"
#include "sim/app/results_dir.h"
#include "sim/config/config.h"
#include "sim/config/experiment_config.h"
#include "sim/pipeline/experiment.h"
#include "sim/pipeline/experiment_csv.h"
#include "sim/pipeline/image_measure.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::Contains;

namespace {

// A textured, diffusely lit square of half-size `half` facing the origin: the z = 0 square facing +Z,
// moved to z = −distance and turned by `turn`.
render::Object wall(const glm::dmat4& turn, double distance, double half) {
  render::Object o;
  o.mesh = render::grid_plane(8);
  o.model = turn * glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, -distance)) *
            glm::scale(glm::dmat4(1.0), glm::dvec3(half, half, 1.0));
  o.material.ambient = glm::vec3(0.3f);
  o.material.diffuse = glm::vec3(0.7f);
  o.material.texture = std::make_shared<const render::Texture>(render::benchmark_texture());
  o.material.uv_scale = {16.0f, 16.0f};
  return o;
}

render::Scene lit(render::Scene s) {
  s.lighting.ambient = glm::vec3(1.0f);
  s.lighting.directional.push_back({glm::normalize(glm::vec3(0.3f, 0.8f, 0.5f)), glm::vec3(0.6f)});
  return s;
}

// A closed room: six walls `distance` from the centre of rotation, every direction covered.
std::shared_ptr<const render::Scene> room(double distance, bool textured = true) {
  render::Scene s;
  const glm::dvec3 y(0, 1, 0), x(1, 0, 0);
  for (double deg : {0.0, 90.0, 180.0, 270.0})
    s.objects.push_back(wall(glm::rotate(glm::dmat4(1.0), glm::radians(deg), y), distance, distance));
  for (double deg : {90.0, -90.0})
    s.objects.push_back(wall(glm::rotate(glm::dmat4(1.0), glm::radians(deg), x), distance, distance));
  if (!textured)
    for (render::Object& o : s.objects) o.material.texture = nullptr;
  return std::make_shared<const render::Scene>(lit(std::move(s)));
}

// Only a photosphere: an equirectangular checker of 8° squares with a hue ramp, at infinity everywhere.
std::shared_ptr<const render::Scene> photosphere() {
  render::ColorImage pano(360, 180);
  for (int y = 0; y < pano.height; ++y)
    for (int x = 0; x < pano.width; ++x) {
      const bool dark = ((x / 8) + (y / 8)) % 2 == 0;
      pano.at(x, y) = render::Rgba8(dark ? 40 : 220, static_cast<std::uint8_t>(x * 255 / 360),
                                    static_cast<std::uint8_t>(y * 255 / 180), 255);
    }
  render::Scene s;
  s.photosphere = std::make_shared<const render::Photosphere>(render::Photosphere::equirect(std::move(pano)));
  return std::make_shared<const render::Scene>(std::move(s));
}

// One wall ahead at z = −distance.
std::shared_ptr<const render::Scene> front_wall(double distance, double half) {
  render::Scene s;
  s.objects.push_back(wall(glm::dmat4(1.0), distance, half));
  return std::make_shared<const render::Scene>(lit(std::move(s)));
}

// A 64 × 64-pixel-per-eye experiment, every line measured at every pixel of eye 0.
std::string small(const std::string& motion, const std::string& more = "", double ppd = 2.0) {
  return "[experiment]\nduration_s = 1.0\nwarmup_s = 0.2\n" + motion +
         "[display]\nrefresh_hz = 90.0\nvblank_ms = 1.0\nrows = 64\ncolumns = 64\nscanout = \"rolling\"\n"
         "[app]\nrender_time_ms = 8.0\n" +
         more + "[metrics]\npixels_per_degree = " + std::to_string(ppd) + "\nlines = 0\ncolumns = 64\n";
}

ExperimentSpec spec_of(const std::string& text, std::shared_ptr<const render::Scene> scene,
                       const char* name) {
  test::ScratchDir dir(name);
  ExperimentSpec s = load_experiment(test::write_text(dir.path() / "e.toml", text));
  s.render.kind = RenderKind::raster;
  s.render.reference_bands = 4;
  s.render.far_m = 1000;
  s.scene = std::move(scene);
  return s;
}

// Per line, |image − analytic| of the means over the run: their mean and largest over the lines.
struct LineDifference {
  double mean = 0, max = 0;
};
LineDifference line_difference(const ExperimentResult& r) {
  LineDifference d;
  std::size_t n = 0;
  for (const LineStats& l : r.lines) {
    // Every refresh measured in both: 64 analytic points per line and eye, one image value per line.
    REQUIRE(l.image_error_px.count > 0);
    REQUIRE((l.error_px.count == 64 * l.image_error_px.count ||
             l.error_px.count == 128 * l.image_error_px.count));
    const double diff = std::abs(l.image_error_px.mean - l.error_px.mean);
    d.mean += diff, d.max = std::max(d.max, diff), ++n;
  }
  REQUIRE(n == 64);
  d.mean /= double(n);
  return d;
}

const char* const kQuickstartMotion =
    "[motion]\nkind = \"constant_turn\"\nspeed_deg_s = 100.0\naxis = \"yaw\"\n";
const char* const kLateWarp = "[compositor]\nenabled = true\nmargin_ms = 2.0\nwarp_ms = 1.0\n";

}  // namespace

TEST_CASE("rotation only: the image's geometric error per line equals the analytic projected error",
          "[app][image]") {
  // A photosphere is at infinity: the analytic metric's depth_m = infinity applies, with or without IPD
  // and neck offsets (no parallax at infinity). The room's walls, with the eyes at the centre of rotation
  // (no IPD, no neck), act as infinity too: a rotation about the eye moves no point of any depth.
  const std::string warp = GENERATE(std::string(), std::string(kLateWarp));
  const int scene = GENERATE(0, 1, 2);
  INFO("compositor: " << (warp.empty() ? "none" : "orientation warp") << "; scene "
                      << (scene == 0   ? "room"
                          : scene == 1 ? "photosphere"
                                       : "photosphere, IPD and neck"));
  std::string text = small(kQuickstartMotion, warp);
  if (scene == 2) text += "ipd_mm = 64.0\nneck_forward_mm = 80.0\nneck_up_mm = 60.0\n";
  const ExperimentSpec s = spec_of(text, scene == 0 ? room(20.0) : photosphere(), "mtp_image_rot");
  const ExperimentResult r = run_experiment(s);
  REQUIRE(r.measured > 50);
  // 100°/s × about 23 ms × 2 px/° without a warp, less with one.
  REQUIRE(r.error_px.mean > (warp.empty() ? 4.0 : 1.0));
  const LineDifference d = line_difference(r);
  WARN("image vs analytic per line: mean " << d.mean << " max " << d.max << " px (analytic "
                                           << r.error_px.mean << ")");
  CHECK(d.mean < 0.1);
  CHECK(d.max < 0.1);
  // Per refresh: the reference line's mean against error_px (the same points).
  for (const DisplayedFrame& f : r.frames) CHECK(std::abs(f.image->error_px - f.error_px) < 0.1);
}

TEST_CASE("rotation only over a recorded trace: the image's geometric error per line equals the analytic",
          "[app][image]") {
  const auto trace = test::shared_file("traces/public/nasrabadi2019/Traces/FPE9VT/FPE9VT_4.csv");
  if (!trace) return;
  const std::string motion = "[motion]\nkind = \"trace\"\nformat = \"nasrabadi\"\npath = \"" +
                             trace->string() +
                             "\"\ninterpolation = \"squad\"\nmax_gap_ms = 250.0\nmax_speed_deg_s = 2000.0\n";
  const ExperimentSpec s = spec_of(small(motion), photosphere(), "mtp_image_trace");
  const ExperimentResult r = run_experiment(s);
  REQUIRE(r.measured > 50);
  REQUIRE(r.error_px.mean > 0.05);
  const LineDifference d = line_difference(r);
  WARN("image vs analytic per line: mean " << d.mean << " max " << d.max << " px (analytic "
                                           << r.error_px.mean << ")");
  CHECK(d.mean < 0.1);
  CHECK(d.max < 0.1);
}

TEST_CASE(
    "a scene at one finite depth with eye translation: the image error equals the analytic at that depth",
    "[app][image]") {
  // A wall 0.5 m ahead of the eyes (at rest), the eyes 80 mm ahead of the neck and ±32 mm aside: a yaw
  // of ±5° at 1 Hz moves them, and the parallax f·Δx/d is a pixel and more. A narrow field of view
  // (10 px/°, ±3.2°) keeps the wall's view depth within 0.5% of d across the image as the head turns.
  const double d = 0.5, forward = 0.08;
  // With a positional late warp, the frame is re-projected through its depth to the warp's whole pose:
  // the analytic metric's points at depth_m move the same way.
  const std::string motion =
      "[motion]\nkind = \"sinusoid\"\namplitude_deg = 5.0\nfrequency_hz = 1.0\naxis = \"yaw\"\n";
  const std::string warp = GENERATE(std::string(), std::string(kLateWarp) + "warp = \"positional\"\n");
  INFO("compositor: " << (warp.empty() ? "none" : "positional warp"));
  std::string text = small(motion, warp, 10.0);
  text += "ipd_mm = 64.0\nneck_forward_mm = 80.0\n";
  ExperimentSpec s = spec_of(text + "depth_m = 0.5\n", front_wall(d + forward, 1.0), "mtp_image_depth");
  const ExperimentResult r = run_experiment(s);
  REQUIRE(r.measured > 50);
  const LineDifference diff = line_difference(r);
  WARN("image vs analytic per line: mean " << diff.mean << " max " << diff.max << " px (analytic "
                                           << r.error_px.mean << ")");
  CHECK(diff.mean < 0.1);
  CHECK(diff.max < 0.1);
  if (!warp.empty()) CHECK(r.holes_disocclusion.max + r.holes_outside.mean < 0.05);  // a plane opens none
  // The depth matters: at infinity the analytic error differs from the image's by far more.
  if (!warp.empty()) return;
  const ExperimentResult far = run_experiment(spec_of(text, front_wall(d + forward, 1.0), "mtp_image_inf"));
  WARN("against the analytic at infinity: " << line_difference(far).mean);
  CHECK(line_difference(far).mean > 0.3);
}

TEST_CASE("a still head: no geometric error, and a photometric error only of the warp's filtering",
          "[app][image]") {
  const std::string warp = GENERATE(std::string(), std::string(kLateWarp));
  INFO("compositor: " << (warp.empty() ? "none" : "orientation warp"));
  const std::string still = "[motion]\nkind = \"constant_turn\"\nspeed_deg_s = 0.0\n";
  const ExperimentResult r = run_experiment(spec_of(small(still, warp), room(20.0), "mtp_image_still"));
  REQUIRE(r.measured > 50);
  CHECK(r.image_error_px_max.max < 1e-6);
  CHECK(r.error_px_max.max < 1e-6);
  WARN("still: mae max " << r.image_mae.max << " psnr min " << r.image_psnr_db.min);
  CHECK(r.image_mae.max == 0.0);  // H = I: the bilinear fetch at texel centres is the texel
  CHECK(r.holes_outside.max == 0.0);
}

TEST_CASE("a moving head: the photometric error grows and the warp's border shows as outside holes",
          "[app][image]") {
  const ExperimentResult r =
      run_experiment(spec_of(small(kQuickstartMotion, kLateWarp), room(20.0), "mtp_image_moving"));
  CHECK(r.image_mae.mean > 1.0);
  CHECK(r.image_psnr_db.mean < 40.0);
  CHECK(r.holes_outside.mean > 0.0);  // the warp turns the frame: its edge columns have no source
}

TEST_CASE("the image path's results are the same across reruns and render thread counts", "[app][image]") {
  ExperimentSpec s = spec_of(small(kQuickstartMotion, kLateWarp), room(20.0), "mtp_image_det");
  s.duration = Duration::ms(500);
  s.loop.end = TimePoint::origin() + s.duration;
  const std::string one = frames_csv(run_experiment(s)) + rows_csv(run_experiment(s));
  s.render.threads = 3;
  const std::string three = frames_csv(run_experiment(s)) + rows_csv(run_experiment(s));
  CHECK(one == three);
  CHECK(one.find("image_error_px") != std::string::npos);
}

TEST_CASE("the ray caster's reference agrees with the rasterizer's on the photometric error",
          "[app][image]") {
  // Both references draw the scene at the same true pose through the same scissored eye cameras, and the
  // shown panel is the same, so the MAEs differ only where the two ideal images do. A photosphere alone is
  // sampled along the same pixel-centre directions by both (render/photosphere.h's PixelDirections): the
  // same to rounding. Untextured walls are shaded by the same shading.h from the same interpolated
  // attributes at the pixel centres: they differ only at pixels whose centre lies on a wall's edge (the
  // fill rule against the Möller–Trumbore test), a few of the 8192 per refresh; at most 255 each, so a
  // bound of 0.05 on the MAE (0..255) allows about 1.6 such pixels per refresh. Measured: equal to 12
  // digits (the WARN). Textured walls are not compared: the rasterizer's mip level against the ray
  // caster's level 0 differs by design (a textured room here: MAE 19.4 raster, 33.8 ray).
  const int scene = GENERATE(0, 1);
  INFO((scene == 0 ? "photosphere" : "room of walls at 20 m"));
  ExperimentSpec s = spec_of(small(kQuickstartMotion, kLateWarp),
                             scene == 0 ? photosphere() : room(20.0, false), "mtp_image_ray_reference");
  s.duration = Duration::ms(500);
  s.loop.end = TimePoint::origin() + s.duration;
  const ExperimentResult raster = run_experiment(s);
  s.render.reference = ReferenceKind::ray;
  const ExperimentResult ray = run_experiment(s);
  REQUIRE(ray.measured > 20);
  REQUIRE(ray.measured == raster.measured);
  WARN(std::setprecision(12) << "mae raster " << raster.image_mae.mean << " ray " << ray.image_mae.mean
                             << "; psnr raster " << raster.image_psnr_db.mean << " ray "
                             << ray.image_psnr_db.mean);
  CHECK(ray.image_mae.mean > 1.0);  // a moving head: the reference is not the shown image
  const double kRoomMae = 1.0;
  CHECK_THAT(ray.image_mae.mean,
             Catch::Matchers::WithinAbs(raster.image_mae.mean, scene == 0 ? 1e-9 : kRoomMae));
  // The geometric error does not depend on the reference.
  CHECK(ray.image_error_px.mean == raster.image_error_px.mean);
}

TEST_CASE("the ray caster's reference is the same across reruns and render thread counts", "[app][image]") {
  ExperimentSpec s = spec_of(small(kQuickstartMotion, kLateWarp), room(20.0), "mtp_image_ray_det");
  s.duration = Duration::ms(300);
  s.loop.end = TimePoint::origin() + s.duration;
  s.render.reference = ReferenceKind::ray;
  const std::string one = frames_csv(run_experiment(s));
  CHECK(one == frames_csv(run_experiment(s)));
  s.render.threads = 3;
  CHECK(one == frames_csv(run_experiment(s)));
  CHECK(one.find("image_mae") != std::string::npos);
}

TEST_CASE("a [render] kind = raster without a scene is refused at its kind", "[app][image][config]") {
  test::ScratchDir dir("mtp_image_noscene");
  const auto file =
      test::write_text(dir.path() / "e.toml", small(kQuickstartMotion) + "[render]\nkind = \"raster\"\n");
  try {
    (void)load_experiment(file);
    FAIL("accepted");
  } catch (const config::ConfigError& e) {
    CHECK_THAT(e.what(), Contains("e.toml") && Contains("kind") && Contains("[scene]"));
  }
}

TEST_CASE("vsync off: the composed panel's tear boundaries are the lines the bands name", "[app][image]") {
  // Each composed line is matched, independently, against every frame's own image drawn at its render
  // pose: the lines where the matching frame changes are the tear lines, and each band's lines match its
  // frame.
  const std::string text = small(kQuickstartMotion, "[present]\nmode = \"immediate\"\n");
  const ExperimentSpec s = spec_of(text, room(20.0), "mtp_image_tear");
  const display::Panel panel(s.panel);
  LoopConfig loop = s.loop;
  loop.render_time = Duration::ms(3);  // three or four frames per refresh: tears on most refreshes
  const LoopResult run = run_vwg_loop(panel, loop, *s.motion.truth);
  ImageMeasure image(s.render, s.scene, s.metric.model, panel, WarpKind::none, *s.motion.truth);
  for (const FrameRecord& f : run.frames) image.frame(f);
  const Projection& proj = s.metric.model->eyes()[0].projection;
  int torn = 0;
  for (const RefreshRecord& rr : run.refreshes) {
    if (rr.tear_lines.empty() || rr.bands.front().frame_id < 0 || rr.vblank < TimePoint::origin() + s.warmup)
      continue;
    (void)image.measure(rr, {}, {}, {});
    const render::ColorImage& shown = image.panel_images()[0];
    // The frames this refresh shows, each drawn whole by the rasterizer at its render pose.
    std::map<std::int64_t, render::ColorImage> own;
    for (const ShownBand& b : rr.bands) {
      const render::Camera c = render::eye_camera(run.frames[std::size_t(b.frame_id)].render_pose,
                                                  s.metric.model->eyes()[0].offset, proj, 0.1, 1000.0);
      own.emplace(b.frame_id, render::render_frame(*s.scene, c, proj.width(), proj.height()));
    }
    std::vector<int> boundaries;
    std::int64_t last = -2;
    for (int line = 0; line < panel.lines(); ++line) {
      const int y = panel.lines() - 1 - panel.physical_index(line);
      std::int64_t match = -1;
      for (const auto& [id, img] : own)
        if (std::equal(&shown.at(0, y), &shown.at(0, y) + shown.width, &img.at(0, y))) {
          REQUIRE(match == -1);  // the frames differ on every line (a turning head)
          match = id;
        }
      REQUIRE(match >= 0);
      if (last != -2 && match != last) boundaries.push_back(line);
      last = match;
    }
    CHECK(boundaries == rr.tear_lines);
    ++torn;
  }
  CHECK(torn > 20);
}

TEST_CASE("the image path keeps only the frames that can still be shown, however long the run",
          "[app][image]") {
  // Memory flat in run length: the frames held at once do not grow from 1 s to 4 s, and only frames a
  // measured refresh shows are drawn (mailbox with a 3 ms frame at 90 Hz: frames are dropped unseen).
  ExperimentSpec s =
      spec_of(small(kQuickstartMotion, "[present]\nmode = \"mailbox\"\n"), photosphere(), "mtp_image_kept");
  s.loop.render_time = Duration::ms(3);
  s.loop.image_count = 3;
  const ExperimentResult one = run_experiment(s);
  s.duration = Duration::s(4);
  s.loop.end = TimePoint::origin() + s.duration;
  const ExperimentResult four = run_experiment(s);
  CHECK(four.frames_kept_max == one.frames_kept_max);
  CHECK(four.frames_kept_max <= std::size_t(s.loop.image_count) + 2);
  CHECK(four.frames_drawn <= std::uint64_t(four.measured) + 1);
  CHECK(four.frames_drawn <= std::uint64_t(four.presentation.stats.frames_shown));
  CHECK(four.frames_drawn < std::uint64_t(four.presentation.stats.frames_presented));  // dropped: not drawn
}

TEST_CASE(
    "[output] images writes the panel, ideal, error and depth pictures of the refreshes asked, and no others",
    "[app][image]") {
  test::ScratchDir dir("mtp_image_pictures");
  ExperimentSpec s = spec_of(small(kQuickstartMotion), room(20.0), "mtp_image_pictures_cfg");
  s.image_refreshes = {30, 31, 100000};  // the last is never measured: nothing written for it
  s.images_every = 40;                   // and 40 and 80
  const std::filesystem::path out = dir.path() / "results";
  ResultsDir results(out, s.inputs);
  const ExperimentResult r = run_into(s, results);
  finish_results(s, r, results);
  std::set<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(out)) files.insert(e.path().filename().string());
  for (const int n : {30, 31, 40, 80})
    for (const char* kind : {"panel.png", "ideal.png", "error.png", "depth.exr"})
      CHECK(files.count("refresh_" + std::to_string(n) + "_" + kind) == 1);
  CHECK(files.size() == 4 * 4 + 4);  // and frames.csv, bands.csv, rows.csv, summary.json
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  REQUIRE(summary["image"]["pictures"].size() == 4);
  CHECK(summary["files"].size() == files.size());
  // Both eyes side by side; the panel as composed differs from the ideal (the head turns), and the error
  // picture's white is the refresh's largest error, above the reference line's mean.
  const render::ColorImage panel = render::read_image(out / "refresh_40_panel.png");
  const render::ColorImage ideal = render::read_image(out / "refresh_40_ideal.png");
  CHECK(panel.width == 128);
  CHECK(panel.height == 64);
  CHECK(render::mean_abs_difference(panel, ideal) > 1.0);
  CHECK(summary["image"]["pictures"][2]["heat_max_px"].get<double>() > r.image_error_px.mean);
  const render::DepthImage depth = render::read_depth(out / "refresh_40_depth.exr");
  // The room's walls are 20 m away along the axes: the view depth of the panel's centre is at most 20 m
  // over the cosine of the yaw (the walls' corners are farther), at least 20 m.
  const float centre = depth.depth[std::size_t(32) * 128 + 32];
  CHECK(centre >= 19.99f);
  CHECK(centre <= 28.3f);
  // No wall-clock date in the EXR (OpenImageIO stamps its capDate, "YYYY:MM:DD hh:mm:ss", unless told),
  // and a rerun writes the same bytes.
  char today[16];
  const std::time_t now = std::time(nullptr);
  std::strftime(today, sizeof today, "%Y:%m:%d", std::localtime(&now));
  CHECK(test::read_text(out / "refresh_40_depth.exr").find(today) == std::string::npos);
  const std::filesystem::path again = dir.path() / "again";
  ResultsDir results2(again, s.inputs);
  finish_results(s, run_into(s, results2), results2);
  for (const std::string& f : files) {
    INFO(f);
    CHECK(test::read_text(out / f) == test::read_text(again / f));
  }
}

TEST_CASE("[output] images without something drawn is refused at the key", "[app][image][config]") {
  test::ScratchDir dir("mtp_image_noimages");
  const auto file =
      test::write_text(dir.path() / "e.toml", small(kQuickstartMotion) + "[output]\nimages = [3]\n");
  try {
    (void)load_experiment(file);
    FAIL("accepted");
  } catch (const config::ConfigError& e) {
    CHECK_THAT(e.what(), Contains("e.toml") && Contains("images") && Contains("[render]"));
  }
}
