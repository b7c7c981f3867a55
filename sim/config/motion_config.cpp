#include "sim/config/motion_config.h"

#include <array>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "tracking/motion_registry.h"
#include "tracking/traces/pose_history.h"
#include "tracking/traces/trace_error.h"
#include "tracking/traces/trace_formats.h"
#include "tracking/traces/trace_generic.h"
#include "tracking/traces/trace_up_axis.h"

namespace mtp::sim {

using config::Range;
using config::Table;
using tracking::OnProblem;

namespace {

// An on_* key: an error, or the check's own repair (named `repair`: drop, normalize, fix, hold).
OnProblem on(const Table& m, const char* key, OnProblem def, std::string_view repair, std::string_view doc) {
  const EnumNames<OnProblem, 2> names{{{OnProblem::error, "error"}, {OnProblem::repair, repair}}};
  return m.get_enum(key, def, names, doc);
}

tracking::ValidationPolicy read_policy(const Table& m) {
  const tracking::ValidationPolicy d;
  tracking::ValidationPolicy p;
  p.non_finite =
      on(m, "on_non_finite", d.non_finite, "drop", "rows with NaN or infinity: an error, or dropped");
  p.time_backwards = on(m, "on_time_backwards", d.time_backwards, "drop", "rows whose time goes backwards");
  p.time_repeat =
      on(m, "on_time_repeat", d.time_repeat, "drop", "rows repeating the previous time (the first is kept)");
  p.non_unit = on(m, "on_non_unit", d.non_unit, "normalize", "quaternions with | |q| − 1 | > unit_tolerance");
  p.unit_tolerance = m.get_double("unit_tolerance", d.unit_tolerance, Range{0.0, 1.0, true, true},
                                  "how far |q| may be from 1");
  p.sign_flip = on(m, "on_sign_flip", d.sign_flip, "fix", "q·q_prev < 0 (fix: negated to continue)");
  p.max_gap = m.get_ms("max_gap_ms", d.max_gap.millis(), Range::non_negative(),
                       "longest interval between samples; 0 = no check");
  p.gap = on(m, "on_gap", d.gap, "hold", "a longer interval (hold: keep, hold the pose across the gap)");
  p.max_speed_deg_s = m.get_double("max_speed_deg_s", d.max_speed_deg_s, Range::non_negative(),
                                   "implausible angular speed (over max(dt, 5 ms)); 0 = no check");
  p.max_speed_m_s = m.get_double("max_speed_m_s", d.max_speed_m_s, Range::non_negative(),
                                 "implausible linear speed; 0 = no check");
  p.jump = on(m, "on_jump", d.jump, "hold", "a faster step (hold: keep, hold the pose across the jump)");
  return p;
}

// The config's mapping of the file's axes onto ours, on world and head alike; nullopt where it gives none
// (the reader then turns its format's stated world frame into ours, the head's axes as the file has them).
std::optional<tracking::AxisMap> read_axes(const Table& m) {
  const std::string s =
      m.get_string("axes", "",
                   "our x,y,z from the file's axes on world and head alike, e.g. \"x,z,-y\"; "
                   "\"\": the format's own world turned into ours (libsurvive and euroc are "
                   "z up: turned; the head's axes as written)");
  if (s.empty()) return std::nullopt;
  try {
    return tracking::AxisMap::parse_list(s);
  } catch (const std::invalid_argument& e) {
    m.fail("axes", e.what());
  }
}

using GenericFormat = tracking::GenericFormat;

// A column name (header name, JSON key or "$N"), checked where the key names it.
std::string read_column(const Table& g, const GenericFormat& f, const char* key, std::string_view def,
                        std::string_view doc, bool optional = false) {
  std::string c = g.get_string(key, def, doc);
  if (optional && c.empty()) return c;
  try {
    tracking::check_column(c, f.layout);
  } catch (const std::invalid_argument& e) {
    g.fail(key, e.what());
  }
  if (f.layout == GenericFormat::Layout::delimited && !f.header && c.front() != '$')
    g.fail(key, "column '" + c +
                    "' is a header name, but header = false: name columns as $N (N the 1-based field)");
  return c;
}

char read_delimiter(const Table& g, char def) {
  const std::string dl = g.get_string("delimiter", std::string(1, def),
                                      "one character; \"whitespace\" for runs of blanks; \"tab\"");
  if (dl == "whitespace") return ' ';
  if (dl == "tab" || dl == "\t") return '\t';
  if (dl.size() == 1 && dl != "\"" && dl != "\n" && dl != "\r") return dl[0];
  g.fail("delimiter", "must be one character, \"whitespace\" or \"tab\"");
}

// How the orientation is written: a quaternion's four columns (named, or consecutive from
// quat_start_column), or three Euler angles with their order, unit and signs.
void read_rotation(const Table& g, GenericFormat& f) {
  using F = GenericFormat;
  static constexpr EnumNames<F::Rotation, 2> kRotationNames{
      {{F::Rotation::quaternion, "quaternion"}, {F::Rotation::euler, "euler"}}};
  static constexpr EnumNames<bool, 2> kAngleUnitNames{{{true, "deg"}, {false, "rad"}}};
  static constexpr EnumNames<bool, 2> kQuatOrderNames{{{true, "wxyz"}, {false, "xyzw"}}};
  const F d;
  f.rotation = g.get_enum("rotation", d.rotation, kRotationNames, "how the orientation is written");
  if (f.rotation == F::Rotation::quaternion && g.has("quat_order")) {
    // Four consecutive fields in a given order: the usual way to describe a headerless file.
    const auto when = g.applies_when("rotation = \"quaternion\", instead of the q*_column keys");
    for (const char* k : {"qw_column", "qx_column", "qy_column", "qz_column"})
      if (g.has(k)) g.fail(k, "give either quat_order with quat_start_column, or the four q*_column keys");
    const bool w_first = g.require_enum("quat_order", kQuatOrderNames,
                                        "the quaternion as four consecutive fields in this order");
    const auto start = g.get_int("quat_start_column", 2, Range::closed(1, 1e6 - 3),
                                 "the first of the four fields (1-based)");  // to $1000000
    auto col = [&](std::int64_t k) { return "$" + std::to_string(start + k); };
    f.quat_columns = w_first ? std::array<std::string, 4>{col(0), col(1), col(2), col(3)}
                             : std::array<std::string, 4>{col(3), col(0), col(1), col(2)};
  } else if (f.rotation == F::Rotation::quaternion) {
    const auto when = g.applies_when("rotation = \"quaternion\"");
    f.quat_columns = {
        read_column(g, f, "qw_column", d.quat_columns[0], "the quaternion's w column (in any file order)"),
        read_column(g, f, "qx_column", d.quat_columns[1], "its x column"),
        read_column(g, f, "qy_column", d.quat_columns[2], "its y column"),
        read_column(g, f, "qz_column", d.quat_columns[3], "its z column")};
  } else {
    const auto when = g.applies_when("rotation = \"euler\"");
    f.euler_columns = {
        read_column(g, f, "rx_column", d.euler_columns[0], "the Euler angle about the file's x axis"),
        read_column(g, f, "ry_column", d.euler_columns[1], "about its y axis"),
        read_column(g, f, "rz_column", d.euler_columns[2], "about its z axis")};
    f.euler_order = g.get_string("euler_order", d.euler_order, "q = R_first·R_second·R_third (intrinsic)");
    f.degrees = g.get_enum("angle_unit", d.degrees, kAngleUnitNames, "the angles' unit");
    f.wrapped = g.get_bool("wrapped", d.wrapped, "angles lie within ±360 deg; false: unwrapped angles");
    const auto s = g.get_doubles("euler_signs", {d.euler_signs.begin(), d.euler_signs.end()}, 3,
                                 Range::closed(-1, 1), "±1 for rx, ry, rz (sign conventions)");
    f.euler_signs = {s[0], s[1], s[2]};
  }
}

GenericFormat read_generic_format(const Table& m) {
  using F = GenericFormat;
  static constexpr EnumNames<F::Layout, 2> kLayoutNames{
      {{F::Layout::delimited, "delimited"}, {F::Layout::json, "json"}}};
  static constexpr EnumNames<std::int64_t, 4> kTimeUnitNames{
      {{1'000'000'000, "s"}, {1'000'000, "ms"}, {1'000, "us"}, {1, "ns"}}};
  static constexpr EnumNames<F::TimeOrigin, 2> kTimeOriginNames{
      {{F::TimeOrigin::as_written, "as_written"}, {F::TimeOrigin::first_sample, "first_sample"}}};
  static constexpr EnumNames<bool, 2> kExtraFieldNames{{{false, "error"}, {true, "ignore"}}};
  const F d;
  const Table g = m.table("generic");
  F f;
  f.layout = g.get_enum("layout", d.layout, kLayoutNames,
                        "delimited text, or json (an array, records_key's array, or JSON Lines)");
  f.delimiter = read_delimiter(g, d.delimiter);
  f.skip_lines = static_cast<int>(
      g.get_int("skip_lines", d.skip_lines, Range::closed(0, 1e6), "lines before the header (or the data)"));
  f.header = g.get_bool("header", d.header, "the first line names the columns");
  f.comment = g.get_string("comment", d.comment, "prefix of lines to skip; \"\" for none");
  f.ignore_extra_fields = g.get_enum("extra_fields", d.ignore_extra_fields, kExtraFieldNames,
                                     "rows with more (or fewer) fields than the header (or, without one, the "
                                     "first row)");
  f.records_key = g.get_string("records_key", d.records_key,
                               "json: key (dotted) of the array of records; a number picks an array element, "
                               "counting from 0 (\"runs.0.samples\": the first run's samples)");
  f.time_column = read_column(g, f, "time_column", d.time_column,
                              "a header name, \"$N\" (1-based field, N <= 1e6), or a JSON key");
  f.time_unit_ns = g.get_enum("time_unit", d.time_unit_ns, kTimeUnitNames, "the time column's unit");
  f.time_origin = g.get_enum("time_origin", d.time_origin, kTimeOriginNames,
                             "as written, or first_sample: the first kept sample at 0");
  read_rotation(g, f);
  f.position_columns = {
      read_column(g, f, "px_column", d.position_columns[0], "position x column (all three or none)", true),
      read_column(g, f, "py_column", d.position_columns[1], "position y column", true),
      read_column(g, f, "pz_column", d.position_columns[2], "position z column", true)};
  f.position_scale =
      g.get_double("position_scale", d.position_scale, Range::positive(), "to metres (0.001 for mm)");
  f.axes = read_axes(m).value_or(tracking::AxisMap{});
  try {
    tracking::check_format(f);
  } catch (const std::invalid_argument& e) {
    g.fail("", e.what());
  }
  return f;
}

// Every key of a trace's [motion] table.
struct TraceKeys {
  tracking::TraceFormat format = tracking::TraceFormat::nasrabadi;
  std::filesystem::path path;
  // The path as the config wrote it (relative to the config's folder), so that results do not depend
  // on where the run was started from.
  std::string path_as_written;
  tracking::PoseHistoryOptions history;
  double start_s = 0;
  std::optional<double> end_s;
  bool hold_short = false;
  tracking::TraceReadOptions read;              // the policy and the format's own options
  std::optional<tracking::AxisMap> world_axes;  // a z-up format's [motion] axes, if given
};

// The keys of the format itself (format = "libsurvive": device; the z-up formats: axes; generic: the
// [motion.generic] table, axes included).
void read_format_keys(const Table& m, TraceKeys& k) {
  const auto when = m.applies_when("format = \"" + std::string(tracking::to_string(k.format)) + "\"");
  switch (k.format) {
    case tracking::TraceFormat::libsurvive:
      k.read.libsurvive.device = m.get_string("device", k.read.libsurvive.device,
                                              "the device's codename; \"\" = the only one with data");
      k.world_axes = k.read.libsurvive.world_axes = read_axes(m);
      break;
    case tracking::TraceFormat::euroc:
      k.world_axes = k.read.euroc.world_axes = read_axes(m);
      break;
    case tracking::TraceFormat::generic:
      k.read.generic = read_generic_format(m);
      break;
    case tracking::TraceFormat::nasrabadi:
    case tracking::TraceFormat::mtpsim:
      break;
  }
}

// The [motion] format key's meaning: the registry's formats, listed.
std::string format_key_meaning() {
  std::string s = "the trace's file format (tracking/traces/): ";
  const auto formats = tracking::trace_formats();
  for (std::size_t i = 0; i < formats.size(); ++i)
    s += std::string(i == 0                    ? ""
                     : i + 1 == formats.size() ? ", or "
                                               : ", ") +
         std::string(formats[i].meaning);
  return s;
}

TraceKeys read_trace_keys(const Table& m) {
  TraceKeys k;
  k.format = m.require_enum("format", tracking::trace_format_names(), format_key_meaning());
  k.path = m.require_path("path",
                          "the file (euroc: or its mav0 folder), relative to this file's folder; gzip is "
                          "recognised by content");
  const tracking::PoseHistoryOptions d;
  k.history.interpolation = m.get_enum("interpolation", d.interpolation, tracking::kInterpolationNames,
                                       "between samples: slerp, or squad (smooth)");
  k.history.extrapolation = m.get_enum("extrapolation", d.extrapolation, tracking::kExtrapolationNames,
                                       "beyond the last sample: hold, or continue at constant velocity");
  k.start_s = m.get_double("start_s", 0.0, Range::non_negative(),
                           "trace time (s after its first sample) put at run t = 0");
  k.hold_short = m.get_enum("on_too_short", false, kOnTooShortNames,
                            "the trace ends before the run does: an error, or hold its last pose");
  k.read.policy = read_policy(m);
  k.end_s = m.optional_double(
      "end_s", Range::positive().described_as("> start_s"),
      "trace time (s after its first sample) after which nothing is used, checked or kept (trims the trace)");
  if (k.end_s) {
    if (*k.end_s <= k.start_s) m.fail("end_s", "must be after start_s");
    k.read.policy.window_end = Duration::from_seconds(*k.end_s);
  }
  read_format_keys(m, k);
  k.path_as_written = m.as_written("path");
  return k;
}

// The file, read by its format's reader; its problems at the path key.
tracking::TraceRecording read_recording(const Table& m, const TraceKeys& k, bool want_imu) {
  tracking::TraceReadOptions o = k.read;
  o.want_imu = want_imu;
  try {
    return tracking::trace_format(k.format).read(k.path, o);
  } catch (const tracking::TraceError& e) {
    m.fail("path", e.what());
  }
}

// Checks the trace can be replayed from start_s, and shifts it so that trace time first + start_s is run
// time 0; returns the shift.
Duration place_in_run(const Table& m, const TraceKeys& k, tracking::PoseTrace& trace) {
  // A trace of one sample has no motion to replay (a lone JSON object, a single row): say so at the
  // trace, not as a start_s problem.
  if (trace.samples.size() < 2)
    m.fail("path", k.path.string() + ": the trace holds " +
                       (trace.samples.empty() ? std::string("no samples") : "a single sample") +
                       ", too few to replay (at least 2)");
  // Heads turn mostly about the vertical: a rotation that does not fit our up (after axes) is a warning.
  if (const std::string w = tracking::up_axis_warning(trace, tracking::estimate_up_axis(trace)); !w.empty())
    trace.report.notes.push_back(w);
  // Run time 0 is trace time first + start_s; validation kept nothing after end_s.
  const TimePoint first = trace.samples.front().t, last = trace.samples.back().t;
  // Compared as seconds first: a start_s beyond the 64-bit ns range (1e10) cannot become a Duration.
  if (k.start_s >= (last - first).seconds())
    m.fail("start_s", "starts at or after the trace's end (" + to_string(last - first) + " long)");
  const Duration start = Duration::from_seconds(k.start_s);
  if (first + start >= last)
    m.fail("start_s", "starts at or after the trace's end (" + to_string(last - first) + " long)");
  const Duration shift = TimePoint::origin() - (first + start);
  tracking::shift_time(trace, shift);
  return shift;
}

// The recording's IMU stream, on the poses' time base, for a tracker that replays it; in the report.
void attach_imu(const Table& m, const TraceKeys& k, const tracking::TraceRecording& rec, Duration shift,
                MotionLoading& out) {
  const tracking::TraceFormatEntry& f = tracking::trace_format(k.format);
  if (!rec.imu || rec.imu->samples.empty())
    m.fail("path", k.path.string() + ": [tracker] kind = \"trace_imu\" replays the trace's IMU stream, and " +
                       (f.carries_imu ? std::string("this trace has no IMU samples")
                                      : "format \"" + std::string(f.name) +
                                            "\" has none (libsurvive i lines, EuRoC imu0)"));
  auto imu = std::make_shared<tracking::RecordedImu>();
  imu->samples.reserve(rec.imu->samples.size());
  for (std::size_t i = 0; i < rec.imu->samples.size(); ++i) {
    const auto& x = rec.imu->samples[i];
    tracking::ImuSample s;
    s.sample_time = s.arrival_time = x.t + shift;
    s.gyro_rad_s = x.gyro_rad_s;
    s.accel_m_s2 = x.accel_m_s2;
    s.gyro_saturated = rec.imu->gyro_saturated[i] != 0;
    s.sequence = i;
    imu->samples.push_back(s);
  }
  imu->gyro_saturated = rec.imu->gyro_saturated_count;
  imu->source = rec.imu->source;
  // The IMU's vectors follow the head frame the poses describe (TraceFrame::body).
  out.axes = tracking::TraceFrame(k.world_axes, tracking::world_in_ours(f.world)).body();
  out.setup.report["imu_samples"] = imu->samples.size();
  out.setup.report["imu_gyro_saturated"] = imu->gyro_saturated;
  out.imu = std::move(imu);
  if (const auto& c = rec.imu_clock)
    out.setup.report["imu_clock"] = {{"method", c->method},
                                     {"drift_ppm", c->drift_ppm},
                                     {"wander_ms_max", c->wander_ms_max},
                                     {"residual_ms_mean", c->residual_ms_mean},
                                     {"residual_ms_min", c->residual_ms_min},
                                     {"residual_ms_max", c->residual_ms_max},
                                     {"windows", c->windows}};
}

// What summary.json's motion.* says of a trace (beside the IMU's part).
void report_trace(const TraceKeys& k, const tracking::TraceRecording& rec,
                  const tracking::PoseHistory& history, Duration span, Duration shift, Duration held,
                  nlohmann::json& report) {
  const tracking::TraceFormatEntry& f = tracking::trace_format(k.format);
  report["source"] = history.describe();
  report["kind"] = "trace";
  report["format"] = std::string(f.name);
  if (f.world == tracking::TraceWorld::z_up)
    report["frame"] = tracking::TraceFrame(k.world_axes, tracking::world_in_ours(f.world)).describe();
  report["file"] = k.path_as_written;
  if (!rec.device.empty()) report["device"] = rec.device;
  if (!rec.skipped_lines.empty()) {
    nlohmann::json skipped;  // libsurvive: lines of other types, and the IMU stream, not used as ground truth
    for (const auto& [type, n] : rec.skipped_lines) skipped[type] = n;
    report["skipped_lines"] = skipped;
  }
  report["samples"] = rec.poses.samples.size();
  report["interpolation"] = tracking::to_string(k.history.interpolation);
  report["trace_span_s"] = span.seconds();
  report["start_s"] = k.start_s;
  if (k.end_s) report["end_s"] = *k.end_s;
  report["time_shift_ns"] = shift.count_ns();
  report["held_after_end_s"] = held.seconds();
  report["validation"] = to_json(rec.poses.report);
}

// Reads the trace file of `k`, checks it covers the run (to `end`), and fills `out`'s report and IMU.
std::unique_ptr<tracking::PoseHistory> load_trace_file(const Table& m, const TraceKeys& k, TimePoint end,
                                                       MotionLoading& out) {
  tracking::TraceRecording rec = read_recording(m, k, out.want_imu);
  tracking::PoseTrace& trace = rec.poses;
  const Duration shift = place_in_run(m, k, trace);
  if (out.want_imu) attach_imu(m, k, rec, shift, out);
  const Duration covered = trace.samples.back().t - TimePoint::origin();
  const Duration wanted = end - TimePoint::origin();
  if (covered < wanted && !k.hold_short)
    m.fail(k.end_s ? "end_s" : "path", k.path.string() + ": the trace covers " + to_string(covered) +
                                           " from start_s" + (k.end_s ? " to end_s" : "") +
                                           ", the run lasts " + to_string(wanted) +
                                           " (shorten the run, or on_too_short = \"hold\")");
  auto history = std::make_unique<tracking::PoseHistory>(trace, k.history);
  report_trace(k, rec, *history, trace.samples.back().t - trace.samples.front().t, shift,
               covered < wanted ? wanted - covered : Duration::zero(), out.setup.report);
  return history;
}

// Reads every key of a trace's [motion] table; the file itself is read by the returned loading's load().
MotionLoading read_trace(const Table& m, TimePoint end) {
  const auto when_trace = m.applies_when("kind = \"trace\"");
  const TraceKeys k = read_trace_keys(m);
  MotionLoading loading;
  loading.format = k.format;
  loading.setup.inputs.push_back(k.path);
  loading.load = [m, k, end](MotionLoading& out) { return load_trace_file(m, k, end, out); };
  return loading;
}

}  // namespace

nlohmann::json to_json(const tracking::ValidationReport& r) {
  nlohmann::json j;
  j["rows_read"] = r.rows_read;
  j["rows_after_window"] = r.rows_after_window;
  j["rows_kept"] = r.rows_kept;
  j["dropped_non_finite"] = r.dropped_non_finite;
  j["dropped_time_backwards"] = r.dropped_time_backwards;
  j["dropped_time_repeat"] = r.dropped_time_repeat;
  j["renormalized"] = r.renormalized;
  j["max_norm_error"] = r.max_norm_error;
  j["sign_flips_fixed"] = r.sign_flips_fixed;
  j["gaps_held"] = r.gaps;
  j["jumps_held"] = r.jumps;
  j["repairs"] = r.repairs();
  j["longest_interval_ms"] = r.longest_interval.millis();
  j["peak_speed_deg_s"] = r.peak_speed_deg_s;
  j["notes"] = r.notes;
  j["summary"] = tracking::summarize(r);
  return j;
}

namespace {

// A TOML basic string: backslashes and quotes escaped, control characters as \uXXXX.
std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (const unsigned char c : s) {
    if (c == '\\' || c == '"') {
      q += '\\';
      q += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      q += buf;
    } else {
      q += static_cast<char>(c);
    }
  }
  return q + "\"";
}

// Runs the deferred file reading, if any: the trace it read, or null.
std::unique_ptr<tracking::PoseHistory> run_load(MotionLoading& loading) {
  if (!loading.load) return nullptr;
  const auto load = std::move(loading.load);
  loading.load = nullptr;
  return load(loading);
}

}  // namespace

MotionLoading read_motion(const Table& root, std::uint64_t seed, TimePoint end) {
  const Table m = root.table("motion");
  const tracking::MotionKind kind = tracking::read_motion_kind(m);
  if (kind == tracking::MotionKind::trace) return read_trace(m, end);
  const tracking::MotionEntry& entry = tracking::motion_entry(kind);
  MotionLoading loading;
  const auto when = m.applies_when("kind = \"" + std::string(entry.name) + "\"");
  loading.setup.truth = entry.create(m, seed);
  loading.setup.report["kind"] = std::string(entry.name);
  loading.setup.report["source"] = loading.setup.truth->describe();
  return loading;
}

std::unique_ptr<tracking::PoseHistory> load_trace(const std::filesystem::path& path,
                                                  const std::string& format,
                                                  const std::vector<std::string>& keys,
                                                  const std::string& what, nlohmann::json* report,
                                                  std::shared_ptr<const tracking::RecordedImu>* imu) {
  std::string text = "[motion]\nkind = \"trace\"\nformat = " + toml_string(format) +
                     "\npath = " + toml_string(std::filesystem::absolute(path).string()) + "\n";
  const auto doc = config::Document::parse(text, what);
  // --set motion.KEY=VALUE, as run's; KEY=VALUE alone is its short form.
  for (const std::string& k : keys) {
    const std::string arg = k.rfind("motion.", 0) == 0 ? k : "motion." + k;
    std::string key = arg.substr(0, arg.find('='));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key == "motion.kind" || key == "motion.format" || key == "motion.path")
      throw config::ConfigError("--set " + key + ": " + what + " sets it (the trace and --format)");
    doc->set(arg);
  }
  MotionLoading loading = read_motion(doc->root(), 0, TimePoint::origin());
  doc->check_all_used();
  if (imu) {
    *imu = nullptr;
    loading.want_imu = loading.format && tracking::has_imu_stream(*loading.format, path);
  }
  std::unique_ptr<tracking::PoseHistory> history = run_load(loading);
  if (!history) throw config::ConfigError(what + ": not a recorded trace");
  if (imu && loading.imu && !loading.imu->samples.empty()) {
    auto mapped = std::make_shared<tracking::RecordedImu>(*loading.imu);
    for (auto& x : mapped->samples) {
      x.gyro_rad_s = loading.axes.apply_axial(x.gyro_rad_s);
      x.accel_m_s2 = loading.axes.apply(x.accel_m_s2);
    }
    *imu = std::move(mapped);
  }
  if (report) *report = std::move(loading.setup.report);
  return history;
}

void load_motion(MotionLoading& loading) {
  std::unique_ptr<tracking::PoseHistory> trace = run_load(loading);
  if (!trace) return;
  loading.trace = trace.get();
  loading.setup.truth = std::move(trace);
}

}  // namespace mtp::sim
