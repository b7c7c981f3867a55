#include "sim/experiment.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <sstream>

#include "sim/config.h"
#include "sim/metrics/streaming_stats.h"
#include "sim/display_config.h"
#include "sim/results_dir.h"
#include "sim/tracker_config.h"

namespace mtp::sim {

namespace {
using config::Range;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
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

  const config::Table m = root.table("metrics");
  s.pixels_per_degree = m.get_double("pixels_per_degree", 15.0, Range{0.0, 1e4, true, false});
  s.metric_lines = static_cast<int>(m.get_int("lines", 32, Range::closed(0, 1e6)));
  s.rows_csv = m.get_bool("rows_csv", true);
  s.bands_csv = m.get_bool("bands_csv", true);

  const TimePoint end = TimePoint::origin() + s.duration;
  s.motion = read_motion(root, s.seed, end);
  const TrackerSettings tracker = read_tracker_settings(root);

  // Every key is checked before any trace is read: a misspelt key fails at once, not after a long load.
  doc->check_all_used();
  load_motion(s.motion);
  s.tracker = make_tracker(tracker, root, *s.motion.truth, s.seed, end);
  s.inputs.push_back(file);
  for (const auto& p : s.motion.inputs) s.inputs.push_back(p);
  s.config_as_read = doc->as_read();
  s.config_as_read["experiment"]["seed"] = s.seed;
  return s;
}

ExperimentResult run_experiment(const ExperimentSpec& spec) {
  const display::Panel panel(spec.panel);
  const tracking::MotionSource& truth = *spec.motion.truth;
  const tracking::MotionSource& tracker = spec.tracker ? *spec.tracker : truth;
  LoopConfig loop_config = spec.loop;
  if (spec.progress) loop_config.progress = [&spec](double done) { spec.progress("simulating", done); };
  const LoopResult loop = run_vwg_loop(panel, loop_config, tracker);

  ExperimentResult r;
  r.events = loop.events;
  r.presentation = loop.presentation;
  r.reference_line = panel.lines() / 2;

  // Lines measured per refresh: evenly spaced line centres, or all.
  const int n_lines = panel.lines();
  std::vector<int> lines;
  if (spec.metric_lines == 0 || spec.metric_lines >= n_lines) {
    for (int l = 0; l < n_lines; ++l) lines.push_back(l);
  } else {
    for (int i = 0; i < spec.metric_lines; ++i)
      lines.push_back(static_cast<int>((2 * std::int64_t{i} + 1) * n_lines / (2 * std::int64_t{spec.metric_lines})));
  }
  const int ref_line = r.reference_line;
  // Streaming accumulators: memory independent of the run's length (sim/metrics/streaming_stats.h).
  std::vector<StreamingStats> line_err(lines.size()), line_lat(lines.size());

  const TimePoint measure_from = TimePoint::origin() + spec.warmup;
  const double deg_to_px = spec.pixels_per_degree;
  // The band showing a line: bands are in line order, so a binary search (a refresh torn at every line
  // has as many bands as lines).
  auto band_of = [](const RefreshRecord& rr, int line) -> const ShownBand& {
    const auto it = std::upper_bound(rr.bands.begin(), rr.bands.end(), line,
                                     [](int l, const ShownBand& b) { return l < b.line_end; });
    return it != rr.bands.end() ? *it : rr.bands.back();
  };
  StreamingStats all_err, all_lat, all_app, all_wait, all_display;
  const std::size_t progress_step = std::max<std::size_t>(1, loop.refreshes.size() / 100);
  for (std::size_t k = 0; k < loop.refreshes.size(); ++k) {
    const RefreshRecord& rr = loop.refreshes[k];
    if (spec.progress && k % progress_step == 0)
      spec.progress("measuring", static_cast<double>(k) / static_cast<double>(loop.refreshes.size()));
    if (rr.vblank < measure_from) continue;
    if (spec.bands_csv)
      for (const ShownBand& b : rr.bands)
        r.bands.push_back({rr.refresh, b.line_begin, b.line_end, b.frame_id, b.pose_time, b.warped, b.stale});
    const ShownBand& ref = band_of(rr, ref_line);
    if (ref.frame_id < 0) continue;
    DisplayedFrame d;
    d.refresh = rr.refresh;
    d.frame_id = ref.frame_id;
    d.repeat = rr.repeat;
    d.vblank = rr.vblank;
    d.pose_time = ref.pose_time;
    d.photon_time = panel.photon_time(rr.refresh, ref_line);
    d.bands = static_cast<int>(rr.bands.size());
    d.tear_lines = static_cast<int>(rr.tear_lines.size());
    d.warped = ref.warped;
    d.stale = ref.stale;
    {
      const FrameRecord& fr = loop.frames[static_cast<std::size_t>(ref.frame_id)];
      if (fr.target_refresh >= 0) d.predicted_display = fr.predicted_display;
    }
    d.latency_ms = (d.photon_time - d.pose_time).millis();
    {
      const TimePoint present = loop.frames[static_cast<std::size_t>(ref.frame_id)].render_done;
      const TimePoint written = panel.line_write_time(rr.refresh, ref_line);
      const TimePoint app_end = std::max(present, d.pose_time);
      d.app_ms = (app_end - d.pose_time).millis();
      d.wait_ms = (written - app_end).millis();
      d.display_ms = (d.photon_time - written).millis();
    }
    d.error_deg = rad_to_deg(angle_between(ref.pose.orientation, truth.pose_at(d.photon_time).pose.orientation));
    d.error_px = d.error_deg * deg_to_px;
    all_err.add(d.error_px);
    all_lat.add(d.latency_ms);
    all_app.add(d.app_ms);
    all_wait.add(d.wait_ms);
    all_display.add(d.display_ms);
    r.frames.push_back(d);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const ShownBand& b = band_of(rr, lines[i]);
      if (b.frame_id < 0) continue;
      const TimePoint photon = panel.photon_time(rr.refresh, lines[i]);
      line_err[i].add(deg_to_px *
                            rad_to_deg(angle_between(b.pose.orientation, truth.pose_at(photon).pose.orientation)));
      line_lat[i].add((photon - b.pose_time).millis());
    }
  }
  if (spec.progress) spec.progress("measuring", 1.0);
  r.error_px = all_err.summary();
  r.latency_ms = all_lat.summary();
  r.app_ms = all_app.summary();
  r.wait_ms = all_wait.summary();
  r.display_ms = all_display.summary();
  for (std::size_t i = 0; i < lines.size(); ++i)
    r.lines.push_back({lines[i], panel.physical_index(lines[i]), display::to_string(panel.eye_of_line(lines[i])),
                       line_err[i].summary(), line_lat[i].summary()});
  return r;
}

nlohmann::json summary_json(const ExperimentSpec& spec, const ExperimentResult& r) {
  nlohmann::json j;
  j["program"] = "mtpsim";
  j["version"] = MTPSIM_VERSION;
  j["schema_version"] = kSummarySchemaVersion;
  j["experiment"] = spec.name;
  j["seed"] = spec.seed;
  j["config"] = spec.config_as_read;
  j["motion"] = spec.motion.report;
  j["measured_refreshes"] = r.frames.size();
  if (r.frames.empty()) j["no_statistics"] = why_nothing_measured(spec, r);
  j["presentation"] = to_json(r.presentation);
  j["reference_line"] = r.reference_line;
  j["error_px"] = to_json(r.error_px);
  j["latency_ms"] = to_json(r.latency_ms);
  j["latency_spans_ms"] = {{"app", to_json(r.app_ms)}, {"wait", to_json(r.wait_ms)}, {"display", to_json(r.display_ms)}};
  nlohmann::json rows = nlohmann::json::array();
  for (const LineStats& l : r.lines)
    rows.push_back({{"line", l.line},
                    {"physical", l.physical},
                    {"eye", l.eye},
                    {"error_px", to_json(l.error_px)},
                    {"latency_ms", to_json(l.latency_ms)}});
  j["rows"] = std::move(rows);
  j["events"] = r.events;
  return j;
}

std::string frames_csv(const ExperimentResult& r) {
  std::string out = "refresh,frame_id,repeat,bands,tear_lines,warped,stale,vblank_ns,pose_time_ns,photon_time_ns,"
      "predicted_display_ns,latency_ms,app_ms,wait_ms,display_ms,error_deg,error_px\n";
  char buf[256];
  for (const DisplayedFrame& d : r.frames) {
    std::snprintf(buf, sizeof buf,
                  "%" PRId64 ",%" PRId64 ",%d,%d,%d,%d,%d,%" PRId64 ",%" PRId64 ",%" PRId64 ",%s,%.6f,%.6f,%.6f,%.6f,%.9g,%.9g\n",
                  d.refresh, d.frame_id, d.repeat ? 1 : 0, d.bands, d.tear_lines, d.warped ? 1 : 0, d.stale ? 1 : 0,
                  d.vblank.ns_since_origin(), d.pose_time.ns_since_origin(), d.photon_time.ns_since_origin(),
                  d.predicted_display ? std::to_string(d.predicted_display->ns_since_origin()).c_str() : "",
                  d.latency_ms, d.app_ms, d.wait_ms, d.display_ms, d.error_deg, d.error_px);
    out += buf;
  }
  return out;
}

std::string rows_csv(const ExperimentResult& r) {
  std::string out =
      "line,physical,eye,count,error_px_mean,error_px_p50,error_px_p95,error_px_p99,error_px_max,latency_ms_mean,latency_ms_max\n";
  char buf[256];
  for (const LineStats& l : r.lines) {
    if (l.error_px.count == 0) {  // no statistics, not zeros
      std::snprintf(buf, sizeof buf, "%d,%d,%s,0,,,,,,,\n", l.line, l.physical, l.eye.c_str());
      out += buf;
      continue;
    }
    std::snprintf(buf, sizeof buf, "%d,%d,%s,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.6f\n", l.line, l.physical,
                  l.eye.c_str(), l.error_px.count,
                  l.error_px.mean, l.error_px.p50, l.error_px.p95, l.error_px.p99, l.error_px.max, l.latency_ms.mean,
                  l.latency_ms.max);
    out += buf;
  }
  return out;
}

std::string bands_csv(const ExperimentResult& r) {
  std::string out = "refresh,line_begin,line_end,frame_id,pose_time_ns,warped,stale\n";
  char buf[160];
  for (const BandRow& b : r.bands) {
    std::snprintf(buf, sizeof buf, "%" PRId64 ",%d,%d,%" PRId64 ",%s,%d,%d\n", b.refresh, b.line_begin, b.line_end,
                  b.frame_id, b.frame_id >= 0 ? std::to_string(b.pose_time.ns_since_origin()).c_str() : "",
                  b.warped ? 1 : 0, b.stale ? 1 : 0);
    out += buf;
  }
  return out;
}

void write_results(const ExperimentSpec& spec, const ExperimentResult& r, ResultsDir& out) {
  out.write("frames.csv", frames_csv(r));
  if (spec.rows_csv) out.write("rows.csv", rows_csv(r));
  if (spec.bands_csv) out.write("bands.csv", bands_csv(r));
  // Last, listing every file: summary.json is the marker that lets a later run replace this folder.
  nlohmann::json summary = summary_json(spec, r);
  std::vector<std::string> files = out.written();
  files.push_back("summary.json");
  summary["files"] = files;
  out.write("summary.json", summary.dump(2) + "\n");
  out.commit();
}

void write_results(const ExperimentSpec& spec, const ExperimentResult& r, const std::filesystem::path& dir) {
  ResultsDir out(dir, spec.inputs);
  write_results(spec, r, out);
}

std::string why_nothing_measured(const ExperimentSpec& spec, const ExperimentResult& r) {
  if (!r.frames.empty()) return {};
  const display::PresentationStats& ps = r.presentation.stats;
  const std::string run = "the run lasts " + fmt("%g s", spec.duration.seconds()) + " with a warm-up of " +
                          fmt("%g s", spec.warmup.seconds());
  if (ps.frames_shown == 0)
    return "no frame reached the display: " + run + ", and the application's render time is " +
           fmt("%g ms", spec.loop.render_time.millis()) + " (" + std::to_string(ps.frames_presented) +
           " frames presented, none shown)";
  return "no refresh after the warm-up showed a frame on the reference line: " + run;
}

std::string result_table(const ExperimentSpec& spec, const ExperimentResult& r) {
  std::ostringstream o;
  o << "mtpsim " << MTPSIM_VERSION << "  experiment '" << spec.name << "'  seed " << spec.seed << "\n";
  o << "  motion: " << spec.motion.report.value("source", std::string("?")) << "\n";
  const display::PresentationStats& ps = r.presentation.stats;
  o << "  display: " << display::describe(spec.panel) << "; " << spec.pixels_per_degree << " px/deg\n";
  o << "  pipeline: " << r.presentation.arrangement << ", present " << r.presentation.present_mode << ", render "
    << spec.loop.render_time.millis() << " ms, " << spec.loop.image_count << " images\n";
  o << "  measured refreshes: " << r.frames.size() << "  (app frames " << ps.frames_presented << ", shown "
    << ps.frames_shown << ", dropped " << ps.frames_dropped << ", repeated refreshes " << ps.repeated_refreshes
    << ", torn " << ps.torn_refreshes << ")\n";
  o << "                    mean       p50       p95       p99       max\n";
  if (r.frames.empty()) {
    o << "  no statistics: " << why_nothing_measured(spec, r) << "\n";
    return o.str();
  }
  auto row = [&](const char* label, const Distribution& d) {
    o << label << fmt("%10.3f", d.mean) << fmt("%10.3f", d.p50) << fmt("%10.3f", d.p95) << fmt("%10.3f", d.p99)
      << fmt("%10.3f", d.max) << "\n";
  };
  row("  latency [ms]  ", r.latency_ms);
  row("    app [ms]    ", r.app_ms);
  row("    wait [ms]   ", r.wait_ms);
  row("    display [ms]", r.display_ms);
  row("  MTP error [px]", r.error_px);
  return o.str();
}

}  // namespace mtp::sim
