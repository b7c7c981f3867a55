#include "sim/config/experiment_config.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include <glm/geometric.hpp>

#include "sim/config/config.h"
#include "sim/config/display_config.h"
#include "sim/config/motion_config.h"
#include "sim/config/scene_config.h"
#include "sim/config/sweep_config.h"
#include "sim/config/tracker_config.h"
#include "sim/core/lens_distortion.h"
#include "sim/pipeline/render_cost_registry.h"
#include "sim/pipeline/render_registry.h"
#include "sim/pipeline/warp_registry.h"
#include "tracking/predictor_registry.h"

namespace mtp::sim {

namespace {
using config::Range;

// The left eye's field of view: the four fov_*_deg angles, or a symmetric one from pixels_per_degree over
// the eye's `width` x `height` pixels.
Fov read_fov(const config::Table& m, double def_ppd, int width, int height) {
  const char* const fov_keys[] = {"fov_left_deg", "fov_right_deg", "fov_up_deg", "fov_down_deg"};
  int given = 0;
  for (const char* k : fov_keys) given += m.has(k) ? 1 : 0;
  Fov fov;
  if (given > 0) {
    if (given < 4)
      for (const char* k : fov_keys)
        if (!m.has(k))
          m.fail(k, "missing: give all four of fov_left_deg, fov_right_deg, fov_up_deg, fov_down_deg");
    if (m.has("pixels_per_degree"))
      m.fail("pixels_per_degree", "give either pixels_per_degree or the four fov_*_deg angles, not both");
    const auto when = m.applies_when("all four fov_*_deg, instead of pixels_per_degree");
    const Range angle{-89.9, 89.9, false, false};
    fov.angle_left = deg_to_rad(*m.optional_double(
        "fov_left_deg", angle, "the left eye's XrFovf angleLeft (negative); the right eye mirrors the left"));
    fov.angle_right = deg_to_rad(*m.optional_double("fov_right_deg", angle, "the left eye's angleRight"));
    fov.angle_up = deg_to_rad(*m.optional_double("fov_up_deg", angle, "the left eye's angleUp"));
    fov.angle_down =
        deg_to_rad(*m.optional_double("fov_down_deg", angle, "the left eye's angleDown (negative)"));
    if (!(fov.angle_left < fov.angle_right)) m.fail("fov_right_deg", "must be greater than fov_left_deg");
    if (!(fov.angle_down < fov.angle_up)) m.fail("fov_up_deg", "must be greater than fov_down_deg");
  } else {
    const double ppd = m.get_double(
        "pixels_per_degree", def_ppd,
        Range{0.0, 1e4, true, false}.described_as(
            "in (m, 10000], m = max(eye width, rows) / 2 * (pi/180) / tan(89.9 deg): 0.0183 for 1080 x 1200"),
        "centre pixels per degree; defines a symmetric FOV over the eye's resolution, within 89.9 degrees "
        "of the view axis as fov_*_deg");
    // The centre density ppd: f = ppd · 180/π pixels per unit tangent, half the image either side. The
    // FOV's edges atan(half / f) stay within fov_*_deg's 89.9° for ppd above `least`.
    const double least = 0.5 * std::max(width, height) * (kPi / 180.0) / std::tan(deg_to_rad(89.9));
    if (!(ppd > least)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "value %.10g is out of range: must be in (%.4g, 10000] for the eye's %d x %d pixels (a "
                    "smaller value puts the FOV's edges 89.9 degrees or more from the view axis, fov_*_deg's "
                    "limit)",
                    ppd, least, width, height);
      m.fail("pixels_per_degree", buf);
    }
    const double f = ppd * 180.0 / kPi;
    const double tx = std::atan(0.5 * width / f), ty = std::atan(0.5 * height / f);
    fov = {-tx, tx, ty, -ty};
  }
  return fov;
}

// Each eye's lens from lens_coefficients and lens_centre_offset_px (the right eye's centre mirrored in x);
// none without coefficients.
std::array<std::optional<LensDistortion>, 2> read_lenses(const config::Table& m, int width, int height) {
  const std::vector<double> lens_c = m.get_doubles(
      "lens_coefficients", {}, 0, Range{-10, 10, true, true},
      "the radial lens model r_d = r_u + c1 r_u^3 + c2 r_u^5 + c3 r_u^7 between panel and rendered image, "
      "[c1], [c1, c2] or [c1, c2, c3], r = 1 at the eye image's corners (sim/core/lens_distortion.h); "
      "errors are then in panel pixels. [] = no lens");
  if (lens_c.size() > 3) m.fail("lens_coefficients", "give at most three coefficients (c1, c2, c3)");
  const std::vector<double> lens_offset =
      m.get_doubles("lens_centre_offset_px", {0, 0}, 2, Range::any(),
                    "the left eye's lens centre from its image centre, pixels (x right, y up); the right "
                    "eye's mirrors x");
  if (lens_c.empty() && m.has("lens_centre_offset_px"))
    m.fail("lens_centre_offset_px", "applies only with lens_coefficients");
  std::array<std::optional<LensDistortion>, 2> lenses;
  if (!lens_c.empty()) {
    RadialPolynomial f;
    f.c1 = lens_c[0];
    f.c2 = lens_c.size() > 1 ? lens_c[1] : 0.0;
    f.c3 = lens_c.size() > 2 ? lens_c[2] : 0.0;
    for (int e = 0; e < 2; ++e) {
      LensDistortion lens;
      lens.centre =
          glm::dvec2(0.5 * width + (e == 0 ? 1 : -1) * lens_offset[0], 0.5 * height + lens_offset[1]);
      lens.r0 = 0.5 * std::sqrt(double(width) * width + double(height) * height);
      lens.channels = {f, f, f};
      // The farthest image corner from the (offset) centre: the model must be invertible out to it.
      for (const double cx : {0.0, double(width)})
        for (const double cy : {0.0, double(height)})
          lens.r_max = std::max(lens.r_max, glm::length(glm::dvec2(cx, cy) - lens.centre) / lens.r0);
      try {
        require_monotonic(f, lens.r_max, "lens_coefficients");
      } catch (const LensFoldError& err) {
        m.fail("lens_coefficients", err.what());
      }
      lenses[static_cast<std::size_t>(e)] = lens;
    }
  }
  return lenses;
}

void read_metric(const config::Table& m, ExperimentSpec& s) {
  const ExperimentSpec d;
  const MetricSpec& def = d.metric;
  MetricSpec& out = s.metric;
  out.lines =
      static_cast<int>(m.get_int("lines", def.lines, Range::closed(0, 1e6),
                                 "scanout lines measured per refresh (evenly spaced; 0 = every line)"));
  out.columns = static_cast<int>(m.get_int("columns", def.columns, Range::closed(1, 64),
                                           "points measured per line (evenly spaced across it)"));
  s.frames_csv = m.get_bool("frames_csv", d.frames_csv, "write frames.csv (streamed as the run goes)");
  s.rows_csv = m.get_bool("rows_csv", d.rows_csv, "write rows.csv");
  s.bands_csv =
      m.get_bool("bands_csv", d.bands_csv,
                 "write bands.csv (every band of lines of every refresh and the frame it shows; streamed)");
  const bool sideways = s.panel.order == display::ScanoutOrder::left_to_right;
  const int width = sideways ? s.panel.columns / 2 : s.panel.columns;
  const int height = s.panel.rows;
  if (width < 1) m.fail("pixels_per_degree", "the panel has no column per eye");
  const Fov fov = read_fov(m, def.pixels_per_degree, width, height);
  const double ipd = m.get_double("ipd_mm", 0.0, Range::closed(0, 200),
                                  "interpupillary distance (eyes at ±ipd/2 from the centre of rotation)") *
                     1e-3;
  const double forward = m.get_double("neck_forward_mm", 0.0, Range::closed(-500, 500),
                                      "the eyes' offset forward from the centre of rotation") *
                         1e-3;
  const double up = m.get_double("neck_up_mm", 0.0, Range::closed(-500, 500),
                                 "the eyes' offset up from the centre of rotation") *
                    1e-3;
  const double depth = m.optional_double("depth_m", Range{0.0, 1e9, true, false},
                                         "depth of the scene points measured; none: infinitely far (a finite "
                                         "depth makes eye translation count)")
                           .value_or(std::numeric_limits<double>::infinity());
  const auto lenses = read_lenses(m, width, height);
  const Fov right{-fov.angle_right, -fov.angle_left, fov.angle_up, fov.angle_down};
  std::vector<metrics::EyeGeometry> eyes{{Projection(fov, width, height), Vec3(-ipd / 2, up, -forward), {}},
                                         {Projection(right, width, height), Vec3(ipd / 2, up, -forward), {}}};
  for (std::size_t e = 0; e < 2; ++e) eyes[e].lens = lenses[e];
  out.model = std::make_shared<const metrics::ErrorModel>(std::move(eyes), depth);
  out.pixels_per_degree = out.model->centre_pixels_per_degree();
  out.both_eyes = ipd > 0 || !(fov == right);
}

// [render_cost] read through its registry (the file a kind names is read by load_experiment, later).
RenderCostReading read_render_cost_table(const config::Table& root, Duration mean,
                                         const display::PanelConfig& panel) {
  const config::Table t = root.table("render_cost");
  const RenderCostEntry& e = read_render_cost_kind(t);
  if (e.kind == RenderCostKind::raster_model && root.table("app").has("render_time_ms"))
    root.table("app").fail("render_time_ms",
                           "does not apply with [render_cost] kind = \"raster_model\" (the model predicts "
                           "the render time)");
  const bool sideways = panel.order == display::ScanoutOrder::left_to_right;
  const double eye_pixels = double(sideways ? panel.columns / 2 : panel.columns) * double(panel.rows);
  return read_render_cost(e, t, {mean, eye_pixels});
}

// [render] through its registry, and what the image path cannot draw yet refused at its kind.
void read_render_table(const config::Table& root, ExperimentSpec& s) {
  const auto table = root.optional_table("render");
  if (!table) return;  // kind none, and nothing of [render] in the config as read
  const config::Table& t = *table;
  s.render = read_render(t);
  if (!s.render.drawn()) return;
  const std::string kind = "[render] kind = \"" + to_string(s.render.kind) + "\" ";
  if (s.panel.order == display::ScanoutOrder::left_to_right)
    t.fail("kind", kind + "needs a panel scanned by rows ([display] order)");
  if (s.loop.compositor.enabled && s.stages.warp == WarpKind::nearest_viewpoint)
    t.fail("kind", kind + "does not draw [compositor] warp = \"nearest_viewpoint\"'s viewpoints");
  for (const metrics::EyeGeometry& e : s.metric.model->eyes())
    if (e.lens) t.fail("kind", kind + "does not model the lens yet ([metrics] lens_coefficients)");
  s.stages.report["render"] = {
      {"kind", to_string(s.render.kind)},
      {"msaa", s.render.msaa},
      {"threads", s.render.threads},
      {"reference_bands", s.render.reference_bands},
      {"stages", {"draw", "warp", "compose", "geometric_error", "reference", "photometric_error"}}};
}

// [output]: the refreshes whose pictures are written, only where something is drawn.
void read_output_table(const config::Table& root, ExperimentSpec& s) {
  const auto table = root.optional_table("output");
  if (!table) return;
  const config::Table& t = *table;
  const std::vector<double> images = t.get_doubles(
      "images", {}, 0, Range::closed(0, 9.2e18),
      "refresh indices whose pictures are written (panel, ideal and error PNGs, depth EXR); needs "
      "[render] kind = \"raster\"");
  for (double v : images) {
    if (v != std::floor(v)) t.fail("images", "refresh indices are whole numbers, got " + std::to_string(v));
    s.image_refreshes.push_back(static_cast<std::int64_t>(v));
  }
  s.images_every = t.get_int("images_every", 0, Range::non_negative(),
                             "also every measured refresh whose index is a multiple of this (0: none)");
  if ((!images.empty() || s.images_every > 0) && !s.render.drawn())
    t.fail(images.empty() ? "images_every" : "images",
           "pictures need something drawn: [render] kind = \"raster\"");
}

// Every table of the document read and checked (unknown keys included); no other file is read yet.
struct ReadTables {
  ExperimentSpec spec;
  MotionLoading motion;  // its setup moves into spec.motion once loaded
  RenderCostReading render_cost;
  TrackerSettings tracker;
  std::optional<SceneReading> scene;  // its files are read by load_experiment
};

ReadTables read_tables(config::Document& doc, const std::filesystem::path& file,
                       std::optional<std::uint64_t> seed_override) {
  ReadTables r;
  ExperimentSpec& s = r.spec;
  const ExperimentSpec def;
  const config::Table root = doc.root();
  s.file = file;
  config::consume_sweep(doc);  // a sweep's file runs as its base point: [sweep] is checked, not recorded

  const config::Table e = root.table("experiment");
  s.name = e.get_string(
      "name", file.stem().string(),
      "names the results folder, `results/<name>`; a plain name (no `/`, `\\`, `..` or leading `.`)");
  if (const std::string why = why_not_a_name(s.name); !why.empty())
    e.fail("name",
           "\"" + s.name + "\" " + why +
               "; it names results/<name>, so it must be a plain name (use -o to choose another folder)");
  const double duration_s =
      e.get_double("duration_s", def.duration.seconds(), Range{0.0, 1e7, true, false}, "the simulated span");
  s.duration = Duration::from_seconds(duration_s);
  const double warmup_s =
      e.get_double("warmup_s", def.warmup.seconds(), Range::non_negative().described_as(">= 0, < duration_s"),
                   "refreshes before this are not measured");
  if (warmup_s >= duration_s) e.fail("warmup_s", "the warm-up must be shorter than duration_s");
  s.warmup = Duration::from_seconds(warmup_s);
  s.seed =
      static_cast<std::uint64_t>(e.get_int("seed", static_cast<std::int64_t>(def.seed), Range::non_negative(),
                                           "seeds every random stream (--seed overrides it)"));
  if (seed_override) s.seed = *seed_override;

  s.panel = read_panel_config(root.table("display"));

  const config::Table app = root.table("app");
  // At least 1 µs: a render time that rounds to 0 ns would let a non-blocking app present forever at
  // one instant.
  s.loop.render_time = app.get_ms("render_time_ms", def.loop.render_time.millis(), Range::closed(1e-3, 1e6),
                                  "the render cost's mean per frame");
  s.loop.image_count = static_cast<int>(app.get_int("image_count", def.loop.image_count, Range::closed(2, 16),
                                                    "swapchain images: 2 double, 3 triple buffering"));
  s.loop.end = TimePoint::origin() + s.duration;
  read_presentation_config(root, s.panel, s.loop);

  read_metric(root.table("metrics"), s);
  r.render_cost = read_render_cost_table(root, s.loop.render_time, s.panel);
  const tracking::ChosenPredictor predictor = tracking::read_predictor(root.table("predictor"));
  s.stages.predictor = predictor.setup.make;
  s.stages.report["predictor"] = {{"kind", to_string(predictor.kind)},
                                  {"describe", predictor.setup.make()->describe()}};
  if (const auto c = root.optional_table("compositor")) {
    const ChosenWarp warp = read_warp(*c, def.stages.warp);
    s.stages.warp = warp.kind;
    s.stages.viewpoints = warp.viewpoints;
    s.loop.views_per_frame = warp.viewpoints.count;
  }
  if (s.loop.compositor.enabled) s.stages.report["warp"] = to_string(s.stages.warp);
  read_render_table(root, s);
  read_output_table(root, s);

  const TimePoint end = TimePoint::origin() + s.duration;
  r.motion = read_motion(root, s.seed, end);
  r.tracker = read_tracker_settings(root, end);
  // Only the IMU kinds report a gyro; without one, rate = "gyro" would hold every report (horizon 0).
  const TrackerKind tk = r.tracker.kind;
  if (predictor.setup.needs_gyro && !tracker_entry(tk).reports_gyro)
    root.table("predictor")
        .fail("rate", "\"gyro\" needs a tracker that reports a gyro ([tracker] kind = " +
                          tracker_names([](const TrackerEntry& k) { return k.reports_gyro; }) +
                          "); [tracker] kind = \"" + to_string(tk) +
                          "\" has none: use rate = \"auto\" or \"reports\"");
  r.scene = read_scene(root);

  // Every key is checked before any trace is read: a misspelt key fails at once, not after a long load.
  doc.check_all_used();
  return r;
}

}  // namespace

std::optional<std::uint64_t> parse_seed(const std::string& text) {
  if (text.empty() || text.size() > 19) return std::nullopt;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > static_cast<std::uint64_t>(INT64_MAX)) return std::nullopt;
  return v;
}

std::string seed_range_text() {
  return "a seed is a decimal integer in [0, " + std::to_string(INT64_MAX) + "]";
}

std::string why_not_a_name(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name == "." || name == "..") return "is a folder reference";
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos)
    return "holds a path separator";
  if (name.front() == '.') return "starts with '.'";
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return "holds a control character";
  if (name.size() > 200) return "is longer than 200 characters";
  return {};
}

void read_all_tables(config::Document& doc) {
  read_tables(doc, doc.file(), std::nullopt);
}

std::unique_ptr<config::Document> load_document(const std::filesystem::path& file,
                                                const Overrides& overrides) {
  auto doc = config::Document::load(file);
  if (overrides.sweep_point) config::apply_sweep_point(*doc, *overrides.sweep_point);
  for (const std::string& arg : overrides.sets) doc->set(arg);
  return doc;
}

ExperimentSpec load_experiment(const std::filesystem::path& file, std::optional<std::uint64_t> seed_override,
                               const Overrides& overrides) {
  return load_experiment_document(load_document(file, overrides), file, seed_override);
}

ExperimentSpec load_experiment_text(std::string_view text, const std::filesystem::path& as_file,
                                    std::optional<std::uint64_t> seed_override) {
  return load_experiment_document(config::Document::parse(text, as_file), as_file, seed_override);
}

ExperimentSpec load_experiment_document(std::unique_ptr<config::Document> doc,
                                        const std::filesystem::path& file,
                                        std::optional<std::uint64_t> seed_override) {
  ReadTables r = read_tables(*doc, file, seed_override);
  ExperimentSpec& s = r.spec;
  const config::Table root = doc->root();
  s.stages.render_cost = r.render_cost.load(root.table("render_cost"));
  s.stages.report["render_cost"] = {{"kind", to_string(r.render_cost.kind)},
                                    {"describe", s.stages.render_cost(0)->describe()}};
  r.motion.want_imu = r.tracker.kind == TrackerKind::trace_imu;
  load_motion(r.motion);
  s.motion = std::move(r.motion.setup);
  nlohmann::json capture_stats;
  s.stages.tracker = make_tracker_factory(r.tracker, root, *s.motion.truth, s.seed, &r.motion,
                                          &s.stages.record_live, &capture_stats);
  s.stages.report["tracker"] = describe_tracker(r.tracker);
  if (!capture_stats.is_null()) s.stages.report["tracker"]["capture_stats"] = capture_stats;
  const auto instance = s.stages.tracker(*s.motion.truth);
  s.stages.report["tracker"]["describe"] = instance->describe();
  s.stages.report["tracker"].update(describe_tracker_instance(*instance));
  s.inputs.push_back(file);
  if (!r.render_cost.input.empty()) s.inputs.push_back(r.render_cost.input);
  // The model's prediction is the render time the reports name (the pacer asks the stage's mean).
  if (r.render_cost.kind == RenderCostKind::raster_model)
    s.loop.render_time = s.stages.render_cost(s.seed)->mean();
  for (const auto& p : s.motion.inputs) s.inputs.push_back(p);
  if (r.tracker.kind == TrackerKind::capture) s.inputs.push_back(r.tracker.capture);
  if (r.scene) {
    s.scene = r.scene->load();
    for (const auto& p : r.scene->inputs) s.inputs.push_back(p);
  }
  if (s.render.drawn() && !s.scene)
    root.optional_table("render")->fail(
        "kind", "[render] kind = \"" + to_string(s.render.kind) +
                    "\" needs a scene to draw ([scene]); the experiment declares none");
  s.config_as_read = doc->as_read();
  s.config_as_read["experiment"]["seed"] = s.seed;
  return std::move(s);
}

}  // namespace mtp::sim
