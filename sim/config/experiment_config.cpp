#include "sim/config/experiment_config.h"

#include <cmath>

#include "sim/config/config.h"
#include "sim/config/display_config.h"
#include "sim/config/motion_config.h"
#include "sim/config/tracker_config.h"

namespace mtp::sim {

namespace {
using config::Range;

void read_metric(const config::Table& m, ExperimentSpec& s) {
  MetricSpec& out = s.metric;
  out.lines = static_cast<int>(m.get_int("lines", 32, Range::closed(0, 1e6)));
  out.columns = static_cast<int>(m.get_int("columns", 1, Range::closed(1, 64)));
  s.frames_csv = m.get_bool("frames_csv", true);
  s.rows_csv = m.get_bool("rows_csv", true);
  s.bands_csv = m.get_bool("bands_csv", true);
  const bool sideways = s.panel.order == display::ScanoutOrder::left_to_right;
  const int width = sideways ? s.panel.columns / 2 : s.panel.columns;
  const int height = s.panel.rows;
  if (width < 1) m.fail("pixels_per_degree", "the panel has no column per eye");
  const char* const fov_keys[] = {"fov_left_deg", "fov_right_deg", "fov_up_deg", "fov_down_deg"};
  int given = 0;
  for (const char* k : fov_keys) given += m.has(k) ? 1 : 0;
  Fov fov;
  if (given > 0) {
    if (given < 4)
      for (const char* k : fov_keys)
        if (!m.has(k)) m.fail(k, "missing: give all four of fov_left_deg, fov_right_deg, fov_up_deg, fov_down_deg");
    if (m.has("pixels_per_degree"))
      m.fail("pixels_per_degree", "give either pixels_per_degree or the four fov_*_deg angles, not both");
    fov.angle_left = deg_to_rad(m.require_double("fov_left_deg", Range{-89.9, 89.9, false, false}));
    fov.angle_right = deg_to_rad(m.require_double("fov_right_deg", Range{-89.9, 89.9, false, false}));
    fov.angle_up = deg_to_rad(m.require_double("fov_up_deg", Range{-89.9, 89.9, false, false}));
    fov.angle_down = deg_to_rad(m.require_double("fov_down_deg", Range{-89.9, 89.9, false, false}));
    if (!(fov.angle_left < fov.angle_right)) m.fail("fov_right_deg", "must be greater than fov_left_deg");
    if (!(fov.angle_down < fov.angle_up)) m.fail("fov_up_deg", "must be greater than fov_down_deg");
  } else {
    const double ppd = m.get_double("pixels_per_degree", 15.0, Range{0.0, 1e4, true, false});
    // The centre density ppd: f = ppd · 180/π pixels per unit tangent, half the image either side.
    const double f = ppd * 180.0 / kPi;
    const double tx = std::atan(0.5 * width / f), ty = std::atan(0.5 * height / f);
    fov = {-tx, tx, ty, -ty};
  }
  const double ipd = m.get_double("ipd_mm", 0.0, Range::closed(0, 200)) * 1e-3;
  const double forward = m.get_double("neck_forward_mm", 0.0, Range::closed(-500, 500)) * 1e-3;
  const double up = m.get_double("neck_up_mm", 0.0, Range::closed(-500, 500)) * 1e-3;
  double depth = std::numeric_limits<double>::infinity();
  if (m.has("depth_m")) depth = m.require_double("depth_m", Range{0.0, 1e9, true, false});
  const Fov right{-fov.angle_right, -fov.angle_left, fov.angle_up, fov.angle_down};
  std::vector<metrics::EyeGeometry> eyes{{Projection(fov, width, height), Vec3(-ipd / 2, up, -forward)},
                                         {Projection(right, width, height), Vec3(ipd / 2, up, -forward)}};
  out.model = std::make_shared<const metrics::ErrorModel>(std::move(eyes), depth);
  out.pixels_per_degree = out.model->centre_pixels_per_degree();
  out.both_eyes = ipd > 0 || !(fov == right);
}

std::function<std::unique_ptr<RenderCost>(std::uint64_t)> read_render_cost(const config::Table& root, Duration mean,
                                                                           nlohmann::json& report) {
  const config::Table t = root.table("render_cost");
  const std::string kind = t.get_choice("kind", "fixed", {"fixed", "normal", "log_normal", "empirical"});
  auto only = [&](std::initializer_list<const char*> keys, const char* with) {
    for (const char* k : keys)
      if (t.has(k)) t.fail(k, std::string("applies only with kind = ") + with);
  };
  if (kind != "normal" && kind != "log_normal") only({"sd_ms", "min_ms"}, "\"normal\" or \"log_normal\"");
  if (kind != "empirical") only({"path", "column", "order"}, "\"empirical\"");
  std::function<std::unique_ptr<RenderCost>(std::uint64_t)> make;
  if (kind == "fixed") {
    make = [mean](std::uint64_t) { return std::make_unique<FixedRenderCost>(mean); };
  } else if (kind == "normal" || kind == "log_normal") {
    const Duration sd = Duration::from_seconds(t.require_double("sd_ms", Range::closed(0, 1e6)) * 1e-3);
    const Duration min = t.get_ms("min_ms", 1e-3, Range::closed(1e-3, 1e6));
    if (min >= mean) t.fail("min_ms", "must be below [app] render_time_ms (the mean)");
    const auto k = kind == "normal" ? RenderCostDistribution::normal : RenderCostDistribution::log_normal;
    make = [=](std::uint64_t seed) {
      return std::make_unique<RandomRenderCost>(k, mean, sd, min, RandomStream::for_component(seed, "render_cost"));
    };
  } else {
    const std::filesystem::path path = t.require_path("path");
    const std::string column = t.get_string("column", "");
    const bool sequence = t.get_choice("order", "shuffle", {"shuffle", "sequence"}) == "sequence";
    EmpiricalFrameTimes times;
    try {
      times = read_frame_times(path, column);
    } catch (const std::runtime_error& e) {
      t.fail("path", e.what());
    }
    auto shared = std::make_shared<const EmpiricalFrameTimes>(std::move(times));
    make = [shared, sequence](std::uint64_t seed) {
      return std::make_unique<EmpiricalRenderCost>(*shared, sequence, RandomStream::for_component(seed, "render_cost"));
    };
    report["render_cost_input"] = path.string();
  }
  report["render_cost"] = {{"kind", kind}, {"describe", make(0)->describe()}};
  return make;
}

std::function<std::unique_ptr<tracking::Predictor>()> read_predictor(const config::Table& root, nlohmann::json& report) {
  const config::Table t = root.table("predictor");
  const std::string kind = t.get_choice("kind", "none", {"none"});
  report["predictor"] = {{"kind", kind}, {"describe", tracking::HoldPredictor().describe()}};
  return [] { return std::make_unique<tracking::HoldPredictor>(); };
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
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos) return "holds a path separator";
  if (name.front() == '.') return "starts with '.'";
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return "holds a control character";
  if (name.size() > 200) return "is longer than 200 characters";
  return {};
}

ExperimentSpec load_experiment(const std::filesystem::path& file, std::optional<std::uint64_t> seed_override) {
  auto doc = config::Document::load(file);
  const config::Table root = doc->root();
  ExperimentSpec s;
  s.file = file;

  const config::Table e = root.table("experiment");
  s.name = e.get_string("name", file.stem().string());
  if (const std::string why = why_not_a_name(s.name); !why.empty())
    e.fail("name", "\"" + s.name + "\" " + why +
                       "; it names results/<name>, so it must be a plain name (use -o to choose another folder)");
  const double duration_s = e.get_double("duration_s", 10.0, Range{0.0, 1e7, true, false});
  s.duration = Duration::from_seconds(duration_s);
  const double warmup_s = e.get_double("warmup_s", 0.2, Range::non_negative());
  if (warmup_s >= duration_s) e.fail("warmup_s", "the warm-up must be shorter than duration_s");
  s.warmup = Duration::from_seconds(warmup_s);
  s.seed = static_cast<std::uint64_t>(e.get_int("seed", 1, Range::non_negative()));
  if (seed_override) s.seed = *seed_override;

  s.panel = read_panel_config(root.table("display"));

  const config::Table app = root.table("app");
  // At least 1 µs: a render time that rounds to 0 ns would let a non-blocking app present forever at
  // one instant.
  s.loop.render_time = app.get_ms("render_time_ms", 8.0, Range::closed(1e-3, 1e6));
  s.loop.image_count = static_cast<int>(app.get_int("image_count", 2, Range::closed(2, 16)));
  s.loop.end = TimePoint::origin() + s.duration;
  read_presentation_config(root, s.panel, s.loop);

  read_metric(root.table("metrics"), s);
  s.stages.render_cost = read_render_cost(root, s.loop.render_time, s.stages.report);
  s.stages.predictor = read_predictor(root, s.stages.report);
  if (const auto c = root.optional_table("compositor")) {
    const std::string w = c->get_choice("warp", "orientation", {"none", "orientation", "scanout_blend"});
    s.stages.warp = *parse_warp_kind(w);
  }
  if (s.loop.compositor.enabled) s.stages.report["warp"] = to_string(s.stages.warp);

  const TimePoint end = TimePoint::origin() + s.duration;
  s.motion = read_motion(root, s.seed, end);
  const TrackerSettings tracker = read_tracker_settings(root);

  // Every key is checked before any trace is read: a misspelt key fails at once, not after a long load.
  doc->check_all_used();
  s.motion.want_imu = tracker.kind == TrackerKind::trace_imu;
  load_motion(s.motion);
  s.stages.tracker = make_tracker_factory(tracker, root, *s.motion.truth, s.seed, &s.motion, &s.stages.record_live);
  s.stages.report["tracker"] = describe_tracker(tracker);
  s.stages.report["tracker"]["describe"] = s.stages.tracker(*s.motion.truth)->describe();
  s.inputs.push_back(file);
  if (s.stages.report.contains("render_cost_input")) {
    s.inputs.emplace_back(s.stages.report["render_cost_input"].get<std::string>());
    s.stages.report.erase("render_cost_input");
  }
  for (const auto& p : s.motion.inputs) s.inputs.push_back(p);
  if (tracker.kind == TrackerKind::capture) s.inputs.push_back(tracker.capture);
  s.config_as_read = doc->as_read();
  s.config_as_read["experiment"]["seed"] = s.seed;
  return s;
}


}  // namespace mtp::sim
