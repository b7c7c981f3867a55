#include "sim/config/motion_config.h"

#include <optional>
#include <stdexcept>
#include <unordered_set>

#include "tracking/traces/canonical_trace.h"
#include "tracking/traces/pose_history.h"
#include "tracking/synthetic_motion.h"
#include "tracking/traces/trace_error.h"
#include "tracking/traces/trace_euroc.h"
#include "tracking/traces/trace_generic.h"
#include "tracking/traces/trace_libsurvive.h"
#include "tracking/traces/trace_nasrabadi.h"

namespace mtp::sim {

using config::Range;
using config::Table;
using tracking::OnProblem;

namespace {

Vec3 read_axis(const Table& t) {
  const std::string axis = t.get_choice("axis", "yaw", {"yaw", "pitch", "roll"});
  if (axis == "pitch") return {1, 0, 0};
  if (axis == "roll") return {0, 0, 1};
  return {0, 1, 0};
}

OnProblem on(const Table& m, const char* key, std::string_view repair) {
  return m.get_choice(key, "error", {"error", repair}) == "error" ? OnProblem::error : OnProblem::repair;
}

tracking::ValidationPolicy read_policy(const Table& m) {
  tracking::ValidationPolicy p;
  p.non_finite = on(m, "on_non_finite", "drop");
  p.time_backwards = on(m, "on_time_backwards", "drop");
  p.time_repeat = on(m, "on_time_repeat", "drop");
  p.non_unit = on(m, "on_non_unit", "normalize");
  p.unit_tolerance = m.get_double("unit_tolerance", 1e-3, Range{0.0, 1.0, true, true});
  p.sign_flip = on(m, "on_sign_flip", "fix");
  p.max_gap = m.get_ms("max_gap_ms", 250.0);
  p.gap = on(m, "on_gap", "hold");
  p.max_speed_deg_s = m.get_double("max_speed_deg_s", 2000.0, Range::non_negative());
  p.max_speed_m_s = m.get_double("max_speed_m_s", 20.0, Range::non_negative());
  p.jump = on(m, "on_jump", "hold");
  return p;
}

tracking::AxisMap read_axes(const Table& m) {
  const std::string s = m.get_string("axes", "x,y,z");
  std::vector<std::string> names;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = s.find(',', start);
    std::string n = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
    n.erase(0, n.find_first_not_of(' '));
    n.erase(n.find_last_not_of(' ') + 1);
    names.push_back(n);
    if (c == std::string::npos) break;
    start = c + 1;
  }
  try {
    return tracking::AxisMap::parse(names);
  } catch (const std::invalid_argument& e) {
    m.fail("axes", e.what());
  }
}

tracking::GenericFormat read_generic_format(const Table& m) {
  using F = tracking::GenericFormat;
  const Table g = m.table("generic");
  F f;
  f.layout = g.get_choice("layout", "delimited", {"delimited", "json"}) == "json" ? F::Layout::json
                                                                                  : F::Layout::delimited;
  // A column name (header name, JSON key or "$N"), checked where the key names it.
  auto column = [&](const char* key, std::string_view def, bool optional = false) {
    std::string c = g.get_string(key, def);
    if (optional && c.empty()) return c;
    try {
      tracking::check_column(c, f.layout);
    } catch (const std::invalid_argument& e) {
      g.fail(key, e.what());
    }
    if (f.layout == F::Layout::delimited && !f.header && c.front() != '$')
      g.fail(key, "column '" + c + "' is a header name, but header = false: name columns as $N (N the 1-based field)");
    return c;
  };
  const std::string d = g.get_string("delimiter", ",");
  if (d == "whitespace") {
    f.delimiter = ' ';
  } else if (d == "tab" || d == "\t") {
    f.delimiter = '\t';
  } else if (d.size() == 1 && d != "\"" && d != "\n" && d != "\r") {
    f.delimiter = d[0];
  } else {
    g.fail("delimiter", "must be one character, \"whitespace\" or \"tab\"");
  }
  f.skip_lines = static_cast<int>(g.get_int("skip_lines", 0, Range::closed(0, 1e6)));
  f.header = g.get_bool("header", true);
  f.comment = g.get_string("comment", "#");
  f.ignore_extra_fields = g.get_choice("extra_fields", "error", {"error", "ignore"}) == "ignore";
  f.records_key = g.get_string("records_key", "");
  f.time_column = column("time_column", "t");
  const std::string unit = g.get_choice("time_unit", "s", {"s", "ms", "us", "ns"});
  f.time_unit_ns = unit == "s" ? 1'000'000'000 : unit == "ms" ? 1'000'000 : unit == "us" ? 1'000 : 1;
  f.time_origin = g.get_choice("time_origin", "as_written", {"as_written", "first_sample"}) == "first_sample"
                      ? F::TimeOrigin::first_sample
                      : F::TimeOrigin::as_written;
  f.rotation = g.get_choice("rotation", "quaternion", {"quaternion", "euler"}) == "euler"
                   ? F::Rotation::euler
                   : F::Rotation::quaternion;
  if (f.rotation == F::Rotation::quaternion && g.has("quat_order")) {
    // Four consecutive fields in a given order: the usual way to describe a headerless file.
    for (const char* k : {"qw_column", "qx_column", "qy_column", "qz_column"})
      if (g.has(k)) g.fail(k, "give either quat_order with quat_start_column, or the four q*_column keys");
    const bool w_first = g.get_choice("quat_order", "wxyz", {"wxyz", "xyzw"}) == "wxyz";
    const auto start = g.get_int("quat_start_column", 2, Range::closed(1, 1e6 - 3));  // to $1000000
    auto col = [&](std::int64_t k) { return "$" + std::to_string(start + k); };
    f.quat_columns = w_first ? std::array<std::string, 4>{col(0), col(1), col(2), col(3)}
                             : std::array<std::string, 4>{col(3), col(0), col(1), col(2)};
  } else if (f.rotation == F::Rotation::quaternion) {
    f.quat_columns = {column("qw_column", "qw"), column("qx_column", "qx"), column("qy_column", "qy"),
                      column("qz_column", "qz")};
  } else {
    f.euler_columns = {column("rx_column", "rx"), column("ry_column", "ry"), column("rz_column", "rz")};
    f.euler_order = g.get_string("euler_order", "yxz");
    f.degrees = g.get_choice("angle_unit", "deg", {"deg", "rad"}) == "deg";
    f.wrapped = g.get_bool("wrapped", true);
    const auto s = g.get_doubles("euler_signs", {1, 1, 1}, 3, Range::closed(-1, 1));
    f.euler_signs = {s[0], s[1], s[2]};
  }
  f.position_columns = {column("px_column", "", true), column("py_column", "", true),
                        column("pz_column", "", true)};
  f.position_scale = g.get_double("position_scale", 1.0, Range::positive());
  f.axes = read_axes(m);
  try {
    tracking::check_format(f);
  } catch (const std::invalid_argument& e) {
    g.fail("", e.what());
  }
  return f;
}

// A libsurvive recording's IMU samples (in SI, per the reader's HMD scale), calibrated by the device's
// CONFIG (bias, scale, and the IMU's axes turned into the head frame POSE lines describe) where it has
// one, flagged where a gyro axis sat at ±32767 (matched to the raw lines by source line: validation may
// have dropped some).
std::shared_ptr<tracking::RecordedImu> recorded_libsurvive_imu(const tracking::LibsurviveRecording& rec,
                                                               const std::filesystem::path& path) {
  auto out = std::make_shared<tracking::RecordedImu>();
  std::unordered_set<std::int64_t> saturated;
  for (const auto& r : rec.imu_raw)
    if (std::abs(r.gyro[0]) >= 32767 || std::abs(r.gyro[1]) >= 32767 || std::abs(r.gyro[2]) >= 32767)
      saturated.insert(r.line);
  out->samples.reserve(rec.imu.samples.size());
  for (std::size_t i = 0; i < rec.imu.samples.size(); ++i) {
    const auto& x = rec.imu.samples[i];
    tracking::ImuSample s;
    s.sample_time = s.arrival_time = x.t;
    s.gyro_rad_s = x.gyro_rad_s;
    s.accel_m_s2 = x.accel_m_s2;
    if (const auto& c = rec.imu_calibration) {
      s.gyro_rad_s = c->imu_to_head * (c->gyro_scale * s.gyro_rad_s - c->gyro_bias);
      s.accel_m_s2 = c->imu_to_head * (c->acc_scale * s.accel_m_s2 - c->acc_bias);
    }
    s.gyro_saturated = saturated.count(rec.imu.lines[i]) > 0;
    s.sequence = i;
    if (s.gyro_saturated) ++out->gyro_saturated;
    out->samples.push_back(s);
  }
  out->source = "libsurvive IMU of " + rec.device + " in " + path.filename().string() +
                (!rec.imu_calibration                 ? " (no CONFIG calibration)"
                 : rec.imu_calibration->has_placement ? " (CONFIG calibration and placement)"
                                                      : " (CONFIG calibration, no placement)");
  return out;
}

// A EuRoC folder's imu0/data.csv: beside the ground truth's folder where `path` is its CSV.
std::shared_ptr<tracking::RecordedImu> recorded_euroc_imu(const std::filesystem::path& path,
                                                          const tracking::ValidationPolicy& policy) {
  const std::filesystem::path where =
      std::filesystem::is_directory(path) ? path : path.parent_path().parent_path() / "imu0" / "data.csv";
  const tracking::ImuTrace t = tracking::read_euroc_imu(where, policy);
  auto out = std::make_shared<tracking::RecordedImu>();
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    tracking::ImuSample s;
    s.sample_time = s.arrival_time = t.samples[i].t;
    s.gyro_rad_s = t.samples[i].gyro_rad_s;
    s.accel_m_s2 = t.samples[i].accel_m_s2;
    s.sequence = i;
    out->samples.push_back(s);
  }
  out->source = "EuRoC IMU " + where.string();
  return out;
}

// Reads every key of a trace's [motion] table; the file itself is read by the returned setup's load().
MotionSetup read_trace(const Table& m, TimePoint end) {
  const std::string format =
      m.require_choice("format", {"nasrabadi", "libsurvive", "euroc", "generic", "mtpsim"});
  const std::filesystem::path path = m.require_path("path");
  tracking::PoseHistoryOptions opt;
  opt.interpolation = m.get_choice("interpolation", "slerp", {"slerp", "squad"}) == "squad"
                          ? tracking::Interpolation::squad
                          : tracking::Interpolation::slerp;
  opt.extrapolation =
      m.get_choice("extrapolation", "hold", {"hold", "constant_velocity"}) == "constant_velocity"
          ? tracking::Extrapolation::constant_velocity
          : tracking::Extrapolation::hold;
  const double start_s = m.get_double("start_s", 0.0, Range::non_negative());
  const bool hold_short = m.get_choice("on_too_short", "error", {"error", "hold"}) == "hold";
  tracking::ValidationPolicy policy = read_policy(m);
  std::optional<double> end_s;
  if (m.has("end_s")) {
    end_s = m.get_double("end_s", 0.0, Range::positive());
    if (*end_s <= start_s) m.fail("end_s", "must be after start_s");
    policy.window_end = Duration::from_seconds(*end_s);
  }
  tracking::LibsurviveOptions lo;
  tracking::EurocOptions eo;
  std::optional<tracking::GenericFormat> generic;
  if (format == "libsurvive") {
    lo.device = m.get_string("device", "");
    lo.world_axes = read_axes(m);
  } else if (format == "euroc") {
    eo.world_axes = read_axes(m);
  } else if (format == "generic") {
    generic = read_generic_format(m);
  }
  // The path as the config wrote it (relative to the config's folder), so that results do not depend
  // on where the run was started from.
  const std::string path_as_written = m.get_string("path", "");

  const tracking::AxisMap axes = format == "libsurvive" ? lo.world_axes : format == "euroc" ? eo.world_axes
                                                                                              : tracking::AxisMap{};
  MotionSetup setup;
  setup.inputs.push_back(path);
  setup.load = [=](MotionSetup& out) {
    tracking::PoseTrace trace;
    std::shared_ptr<tracking::RecordedImu> imu;
    std::string device;
    nlohmann::json skipped;  // libsurvive: lines of other types, and the IMU stream, not used as ground truth
    try {
      if (format == "nasrabadi") {
        trace = tracking::read_nasrabadi(path, policy);
      } else if (format == "libsurvive") {
        auto rec = tracking::read_libsurvive(path, policy, policy, lo);
        if (out.want_imu) imu = recorded_libsurvive_imu(rec, path);
        if (rec.poses.samples.empty())
          m.fail("path", path.string() + ": device " + rec.device + " has no POSE lines (IMU only)");
        device = rec.device;
        for (const auto& [type, n] : rec.skipped_lines) skipped[type] = n;
        skipped["i (IMU, not ground truth)"] = rec.imu_raw.size();
        skipped["VELOCITY (not ground truth)"] = rec.velocities.size();
        trace = std::move(rec.poses);
      } else if (format == "euroc") {
        trace = tracking::read_euroc_groundtruth(path, policy, eo);
        if (out.want_imu) imu = recorded_euroc_imu(path, policy);
      } else if (format == "generic") {
        trace = tracking::read_generic(path, *generic, policy);
      } else {
        trace = tracking::read_canonical_poses(path, policy);
      }
    } catch (const tracking::TraceError& e) {
      m.fail("path", e.what());
    }

    // A trace of one sample has no motion to replay (a lone JSON object, a single row): say so at the
    // trace, not as a start_s problem.
    if (trace.samples.size() < 2)
      m.fail("path", path.string() + ": the trace holds " +
                         (trace.samples.empty() ? std::string("no samples") : "a single sample") +
                         ", too few to replay (at least 2)");
    // Run time 0 is trace time first + start_s; validation kept nothing after end_s.
    const TimePoint first = trace.samples.front().t, last = trace.samples.back().t;
    // Compared as seconds first: a start_s beyond the 64-bit ns range (1e10) cannot become a Duration.
    if (start_s >= (last - first).seconds())
      m.fail("start_s", "starts at or after the trace's end (" + to_string(last - first) + " long)");
    const Duration start = Duration::from_seconds(start_s);
    if (first + start >= last)
      m.fail("start_s", "starts at or after the trace's end (" + to_string(last - first) + " long)");
    const Duration shift = TimePoint::origin() - (first + start);
    tracking::shift_time(trace, shift);
    if (out.want_imu) {
      if (!imu || imu->samples.empty())
        m.fail("path", path.string() + ": [tracker] kind = \"trace_imu\" replays the trace's IMU stream, and " +
                           (format == "libsurvive" || format == "euroc"
                                ? std::string("this trace has no IMU samples")
                                : "format \"" + format + "\" has none (libsurvive i lines, EuRoC imu0)"));
      for (auto& x : imu->samples) {
        x.sample_time += shift;
        x.arrival_time += shift;
      }
      out.imu = std::move(imu);
      out.axes = axes;
      out.report["imu_samples"] = out.imu->samples.size();
      out.report["imu_gyro_saturated"] = out.imu->gyro_saturated;
    }
    const Duration covered = trace.samples.back().t - TimePoint::origin();
    const Duration wanted = end - TimePoint::origin();
    if (covered < wanted && !hold_short)
      m.fail(end_s ? "end_s" : "path", path.string() + ": the trace covers " + to_string(covered) +
                                           " from start_s" + (end_s ? " to end_s" : "") + ", the run lasts " +
                                           to_string(wanted) + " (shorten the run, or on_too_short = \"hold\")");

    auto history = std::make_unique<tracking::PoseHistory>(trace, opt);
    out.report["source"] = history->describe();
    out.report["kind"] = "trace";
    out.report["format"] = format;
    out.report["file"] = path_as_written;
    if (!device.empty()) out.report["device"] = device;
    if (!skipped.is_null()) out.report["skipped_lines"] = skipped;
    out.report["samples"] = trace.samples.size();
    out.report["interpolation"] = tracking::to_string(opt.interpolation);
    out.report["trace_span_s"] = (last - first).seconds();
    out.report["start_s"] = start_s;
    if (end_s) out.report["end_s"] = *end_s;
    out.report["time_shift_ns"] = shift.count_ns();
    out.report["held_after_end_s"] = covered < wanted ? (wanted - covered).seconds() : 0.0;
    out.report["validation"] = to_json(trace.report);
    out.truth = std::move(history);
  };
  return setup;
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

MotionSetup read_motion(const Table& root, std::uint64_t seed, TimePoint end) {
  const Table m = root.table("motion");
  const std::string kind = m.get_choice(
      "kind", "constant_turn", {"constant_turn", "sinusoid", "min_jerk", "random", "tremor", "trace"});
  if (kind == "trace") return read_trace(m, end);
  MotionSetup setup;
  if (kind == "constant_turn") {
    const double speed = m.get_double("speed_deg_s", 100.0, Range::closed(-1e5, 1e5));
    setup.truth = std::make_unique<tracking::ConstantTurn>(speed, read_axis(m));
  } else if (kind == "sinusoid") {
    const double amp = m.get_double("amplitude_deg", 20.0, Range::closed(0, 180));
    const double f = m.get_double("frequency_hz", 0.5, Range::closed(0, 1000));
    const double phase = m.get_double("phase_deg", 0.0);
    setup.truth = std::make_unique<tracking::Sinusoid>(amp, f, phase, read_axis(m));
  } else if (kind == "min_jerk") {
    tracking::MinJerkConfig c;
    c.amplitude_deg = m.get_double("amplitude_deg", 60.0, Range{0.0, 360.0, true, false});
    c.peak_speed_deg_s = m.get_double("peak_speed_deg_s", 300.0, Range{0.0, 1e5, true, false});
    c.dwell = m.get_ms("dwell_ms", 300.0);
    c.random_targets = m.get_bool("random_targets", false);
    c.axis = read_axis(m);
    c.seed = seed;
    setup.truth = std::make_unique<tracking::MinJerkTurns>(c);
  } else if (kind == "random") {
    tracking::BandLimitedConfig c;
    c.yaw_rms_deg = m.get_double("yaw_rms_deg", 15.0, Range::closed(0, 180));
    c.pitch_rms_deg = m.get_double("pitch_rms_deg", 8.0, Range::closed(0, 180));
    c.roll_rms_deg = m.get_double("roll_rms_deg", 3.0, Range::closed(0, 180));
    c.min_frequency_hz = m.get_double("min_frequency_hz", 0.05, Range{0.0, 1e4, true, false});
    c.max_frequency_hz = m.get_double("max_frequency_hz", 2.0, Range{0.0, 1e4, true, false});
    if (c.max_frequency_hz < c.min_frequency_hz) m.fail("max_frequency_hz", "must be >= min_frequency_hz");
    c.components = static_cast<int>(m.get_int("components", 16, Range::closed(1, 1000)));
    c.seed = seed;
    setup.truth = std::make_unique<tracking::SineSumMotion>(tracking::band_limited_motion(c));
  } else {
    tracking::TremorConfig c;
    c.sway_rms_deg = m.get_double("sway_rms_deg", 0.3, Range::closed(0, 30));
    c.sway_max_frequency_hz = m.get_double("sway_max_frequency_hz", 0.5, Range::at_least(0.05));
    c.tremor_rms_deg = m.get_double("tremor_rms_deg", 0.05, Range::closed(0, 30));
    c.tremor_min_frequency_hz = m.get_double("tremor_min_frequency_hz", 8.0, Range{0.0, 1e4, true, false});
    c.tremor_max_frequency_hz = m.get_double("tremor_max_frequency_hz", 12.0, Range{0.0, 1e4, true, false});
    if (c.tremor_max_frequency_hz < c.tremor_min_frequency_hz)
      m.fail("tremor_max_frequency_hz", "must be >= tremor_min_frequency_hz");
    c.components = static_cast<int>(m.get_int("components", 8, Range::closed(1, 1000)));
    c.seed = seed;
    setup.truth = std::make_unique<tracking::SineSumMotion>(tracking::standing_tremor(c));
  }
  setup.report["kind"] = kind;
  setup.report["source"] = setup.truth->describe();
  return setup;
}

void load_motion(MotionSetup& setup) {
  if (!setup.load) return;
  const auto load = std::move(setup.load);
  setup.load = nullptr;
  load(setup);
}

}  // namespace mtp::sim
