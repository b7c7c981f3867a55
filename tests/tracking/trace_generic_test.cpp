// The generic reader, configured like an experiment file would: delimiters, header names and $N
// positions, time units and origins, quaternion order, Euler angles (order, units, wrapping, signs),
// axis mapping (including left-handed data), JSON and JSON Lines; and its located errors. Also checked
// against the dedicated Nasrabadi reader on a real file.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.h"
#include "tracking/trace_error.h"
#include "tracking/trace_generic.h"
#include "tracking/trace_nasrabadi.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {
std::filesystem::path corpus(const std::string& name) {
  return test::source_dir() / "tests/data/traces" / name;
}

std::string error_of(const std::filesystem::path& p, const GenericFormat& f) {
  try {
    read_generic(p, f);
  } catch (const TraceError& e) {
    return e.what();
  }
  return "(no error)";
}

GenericFormat semicolon_format() {
  GenericFormat f;
  f.delimiter = ';';
  f.time_column = "time_ms";
  f.time_unit_ns = 1'000'000;
  f.time_origin = GenericFormat::TimeOrigin::first_sample;
  f.quat_columns = {"rot_w", "rot_x", "rot_y", "rot_z"};  // the file stores w last
  f.position_columns = {"x_mm", "y_mm", "z_mm"};
  f.position_scale = 1e-3;
  return f;
}

GenericFormat euler_format() {
  GenericFormat f;
  f.delimiter = ' ';
  f.header = false;
  f.time_column = "$1";
  f.rotation = GenericFormat::Rotation::euler;
  f.euler_columns = {"$3", "$2", "$4"};  // the file: t, yaw (about y), pitch (about x), roll (about z)
  return f;
}
}  // namespace

TEST_CASE("Generic CSV: named columns, ms time from the first sample, w-last quaternion, mm", "[tracking]") {
  const PoseTrace t = read_generic(corpus("generic_semicolon.csv"), semicolon_format());
  REQUIRE(t.samples.size() == 5);
  CHECK(t.samples[0].t == TimePoint::origin());
  CHECK(t.samples[1].t == TimePoint::from_ns(11'500'000));  // "1011.5" ms, exact
  CHECK_THAT(t.samples[3].pose.position.x, WithinAbs(0.030, 1e-15));
  CHECK_THAT(t.samples[3].pose.position.y, WithinAbs(1.7, 1e-15));
  CHECK_THAT(rad_to_deg(rotation_vector(t.samples[4].pose.orientation).y), WithinAbs(40.0, 1e-6));
  CHECK(t.lines[0] == 3);  // comment and header lines are counted in line numbers
}

TEST_CASE("Generic Euler angles: blanks, $N columns, wrapped yaw crossing 180 deg is no jump", "[tracking]") {
  const PoseTrace t = read_generic(corpus("generic_euler_wrap.txt"), euler_format());
  REQUIRE(t.samples.size() == 5);
  CHECK(t.report.jumps == 0);
  // 179.5 -> -176 is a 4.5 deg turn in 10 ms.
  CHECK_THAT(rad_to_deg(angle_between(t.samples[2].pose.orientation, t.samples[3].pose.orientation)),
             WithinAbs(4.5, 1e-9));
  CHECK_THAT(t.report.peak_speed_deg_s, WithinAbs(500.0, 1e-6));
  // Yaw is about our +Y: the forward axis −Z turns towards −X for positive yaw.
  const Vec3 fwd = t.samples[0].pose.orientation * Vec3(0, 0, -1);
  CHECK_THAT(fwd.x, WithinAbs(-std::sin(deg_to_rad(170.0)), 1e-12));
  // A sign convention: the same file with yaw negated turns the other way.
  GenericFormat neg = euler_format();
  neg.euler_signs = {1, -1, 1};
  const PoseTrace n = read_generic(corpus("generic_euler_wrap.txt"), neg);
  CHECK_THAT((n.samples[0].pose.orientation * Vec3(0, 0, -1)).x,
             WithinAbs(std::sin(deg_to_rad(170.0)), 1e-12));
}

TEST_CASE("Generic Euler: composition order is intrinsic, first axis first", "[tracking]") {
  // q = R_y(a) R_x(b) R_z(c) for order "yxz", checked against pose.h's yaw-pitch-roll.
  test::ScratchDir dir("generic_order");
  const auto file = dir.path() / "angles.csv";
  {
    std::FILE* fp = std::fopen(file.c_str(), "w");
    std::fputs("t,rx,ry,rz\n0,10,30,-20\n0.01,11,31,-19\n", fp);
    std::fclose(fp);
  }
  GenericFormat f;
  f.rotation = GenericFormat::Rotation::euler;
  const PoseTrace t = read_generic(file, f);
  const Quat want = quat_from_yaw_pitch_roll(deg_to_rad(30.0), deg_to_rad(10.0), deg_to_rad(-20.0));
  CHECK(angle_between(t.samples[0].pose.orientation, want) < 1e-12);
  f.euler_order = "zyx";
  const PoseTrace z = read_generic(file, f);
  const Quat want_z = quat_from_axis_angle({0, 0, 1}, deg_to_rad(-20.0)) *
                      quat_from_axis_angle({0, 1, 0}, deg_to_rad(30.0)) *
                      quat_from_axis_angle({1, 0, 0}, deg_to_rad(10.0));
  CHECK(angle_between(z.samples[0].pose.orientation, want_z) < 1e-12);
  CHECK(angle_between(z.samples[0].pose.orientation, want) > 0.01);
  f.euler_order = "xxz";
  CHECK_THROWS_WITH(read_generic(file, f), Contains("consecutive axes must differ"));
}

TEST_CASE("Generic Euler: unwrapped angles need wrapped = false", "[tracking]") {
  GenericFormat f = euler_format();
  CHECK_THAT(error_of(corpus("generic_euler_unwrapped.txt"), f),
             Contains("generic_euler_unwrapped.txt:4: column '$2' angle 365.000000 is outside ±360 deg"));
  f.wrapped = false;
  const PoseTrace t = read_generic(corpus("generic_euler_unwrapped.txt"), f);
  CHECK(t.samples.size() == 5);
  CHECK_THAT(rad_to_deg(angle_between(t.samples[0].pose.orientation, t.samples[4].pose.orientation)),
             WithinAbs(20.0, 1e-9));
}

TEST_CASE("Generic axis mapping turns left-handed data (Unity: +Z forward) into ours", "[tracking]") {
  // Unity is left-handed with +Y up and +Z forward; its positive yaw turns right. Mapping z -> -z
  // gives our frame, where a turn to the right is a negative yaw.
  GenericFormat f = euler_format();
  f.axes = AxisMap::parse({"x", "y", "-z"});
  const PoseTrace t = read_generic(corpus("generic_euler_wrap.txt"), f);
  CHECK_THAT(rad_to_deg(rotation_vector(t.samples[0].pose.orientation).y), WithinAbs(-170.0, 1e-9));
}

TEST_CASE("Generic JSON: nested keys in an array of records, and gzip JSON Lines in us", "[tracking]") {
  GenericFormat f;
  f.layout = GenericFormat::Layout::json;
  f.records_key = "samples";
  f.quat_columns = {"pose.q.w", "pose.q.x", "pose.q.y", "pose.q.z"};
  f.position_columns = {"pose.p.0", "pose.p.1", "pose.p.2"};
  const PoseTrace t = read_generic(corpus("generic_nested.json"), f);
  REQUIRE(t.samples.size() == 4);
  CHECK(t.samples[1].t == TimePoint::from_ns(1'020'000'000));
  CHECK_THAT(rad_to_deg(rotation_vector(t.samples[3].pose.orientation).y), WithinAbs(15.0, 1e-9));

  GenericFormat l;
  l.layout = GenericFormat::Layout::json;
  l.time_column = "ts_us";
  l.time_unit_ns = 1000;
  const PoseTrace j = read_generic(corpus("generic_lines.jsonl.gz"), l);
  REQUIRE(j.samples.size() == 6);
  CHECK(j.samples[5].t == TimePoint::from_ns(1'700'000'000'005'000'000));
  CHECK(j.lines[5] == 6);

  CHECK_THAT(error_of(corpus("generic_bad_line.jsonl"), l),
             Contains("generic_bad_line.jsonl:3: invalid JSON line"));
  GenericFormat m = f;
  m.records_key = "";
  CHECK_THAT(error_of(corpus("generic_missing_key.json"), m),
             Contains("generic_missing_key.json: record 2: no key 'pose.q.w'"));
  CHECK_THAT(error_of(corpus("generic_bad_json.json"), m), Contains("generic_bad_json.json:3: invalid JSON"));
  m.records_key = "nope";
  CHECK_THAT(error_of(corpus("generic_nested.json"), m), Contains("no key 'nope' (records_key)"));
}

TEST_CASE("Generic text errors name file, line and column", "[tracking]") {
  GenericFormat f = semicolon_format();
  CHECK_THAT(error_of(corpus("generic_bad_value.csv"), f),
             Contains("generic_bad_value.csv:5: column 'rot_x' value 'zero' is not a number"));
  f.quat_columns[0] = "w";
  CHECK_THAT(error_of(corpus("generic_semicolon.csv"), f),
             Contains("generic_semicolon.csv:2: the header has no column 'w' (it has: frame, time_ms, x_mm"));
  GenericFormat g = euler_format();
  g.euler_columns[0] = "$9";
  CHECK_THAT(error_of(corpus("generic_euler_wrap.txt"), g),
             Contains("generic_euler_wrap.txt:1: expected at least 9 fields, found 4"));
}

TEST_CASE("The generic reader configured for Nasrabadi's layout agrees with the dedicated reader",
          "[tracking]") {
  const auto path = test::shared_file("traces/public/nasrabadi2019/Traces/FPE9VT/FPE9VT_4.csv");
  if (!path) return;
  GenericFormat f;
  f.header = false;
  f.time_column = "$1";
  f.quat_columns = {"$5", "$2", "$3", "$4"};
  const PoseTrace g = read_generic(*path, f), n = read_nasrabadi(*path);
  REQUIRE(g.samples.size() == n.samples.size());
  for (std::size_t i = 0; i < g.samples.size(); ++i) {
    CHECK(g.samples[i].t == n.samples[i].t);
    CHECK(angle_between(g.samples[i].pose.orientation, n.samples[i].pose.orientation) == 0.0);
  }
}
