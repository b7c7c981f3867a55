// libsurvive .rec.gz reader: the real Valve Index recording in shared/traces/public (counts, rate,
// saturation and peak speeds from its README) and hand-made malformed recordings.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "test_support.h"
#include "tracking/traces/trace_error.h"
#include "tracking/traces/trace_libsurvive.h"
#include "tracking_test_support.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::tracking::test_support::corpus;

namespace {

std::string error_of(const std::filesystem::path& p, const LibsurviveOptions& opt = {}) {
  try {
    read_libsurvive(p, {}, {}, opt);
  } catch (const TraceError& e) {
    return e.what();
  }
  return "(no error)";
}

template <class T>
T percentile(std::vector<T> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

TEST_CASE("The Index recording gives the README's IMU and pose streams", "[tracking]") {
  const auto path = test::shared_file("traces/public/libsurvive-extras-data/tests/index-yank-up-down.rec.gz");
  if (!path) return;
  // Host timestamps of POSE lines repeat (two samples in one USB read): strict reading says where.
  CHECK_THROWS_WITH(read_libsurvive(*path),
                    Contains("index-yank-up-down.rec.gz:13125: timestamp 3.418025000 s repeats"));

  ValidationPolicy pose_policy;
  pose_policy.time_repeat = OnProblem::repair;
  const LibsurviveRecording rec = read_libsurvive(*path, pose_policy);
  CHECK(rec.device == "T20");
  CHECK(rec.imu_raw.size() == 7105);
  CHECK(rec.imu.samples.size() == 7105);  // tick time: no repeats, nothing dropped
  CHECK(rec.imu.report.repairs() == 0);
  CHECK(rec.poses.report.rows_read == 6462);
  CHECK(rec.poses.report.dropped_time_repeat == 161);
  CHECK(rec.poses.samples.size() == 6462 - 161);
  CHECK(rec.gyro_saturated == 63);
  CHECK(rec.skipped_lines.at("W") == 14192);
  // Every skipped line counted under its record type, no key per number or codename (README 2b: W, B, Y
  // light and sync events, CONFIG; the header's INFO and OPTION lines).
  const std::map<std::string, std::int64_t> skipped{{"B", 14192}, {"CONFIG", 1},     {"DISCONNECT", 1},
                                                    {"INFO", 237},  {"LH_POSE", 2},   {"OPTION", 149},
                                                    {"W", 14192},   {"Y", 722}};
  CHECK(rec.skipped_lines == skipped);
  CHECK(rec.velocities.size() == 6348);

  const auto& imu = rec.imu.samples;
  CHECK_THAT((imu.back().t - imu.front().t).seconds(), WithinAbs(7.2, 0.05));
  std::vector<std::int64_t> dt;
  std::vector<double> gyro_deg_s;
  for (std::size_t i = 1; i < imu.size(); ++i) dt.push_back((imu[i].t - imu[i - 1].t).count_ns());
  for (const auto& s : imu) gyro_deg_s.push_back(rad_to_deg(glm::length(s.gyro_rad_s)));
  CHECK_THAT(percentile(dt, 0.5) * 1e-6, WithinAbs(1.000, 0.001));
  CHECK_THAT(percentile(gyro_deg_s, 1.0), WithinAbs(516, 1.0));
  CHECK_THAT(percentile(gyro_deg_s, 0.99), WithinAbs(498, 2.0));  // measured 496.7
  // The pose stream and the gyro describe the same motion: over 20 ms windows the pose's angular speed
  // follows the mean gyro magnitude (correlation measured 0.90; medians 22 and 18 deg/s).
  std::vector<double> ps, gs;
  const auto& P = rec.poses.samples;
  std::size_t a = 0;
  for (std::size_t k = 0; k + 30 < P.size(); k += 20) {
    std::size_t j = k;
    while (j < P.size() && P[j].t - P[k].t < Duration::ms(20)) ++j;
    if (j >= P.size()) break;
    while (a < imu.size() && imu[a].t < P[k].t) ++a;
    std::size_t b = a;
    double g = 0;
    for (; b < imu.size() && imu[b].t < P[j].t; ++b) g += rad_to_deg(glm::length(imu[b].gyro_rad_s));
    if (b == a) continue;
    ps.push_back(rad_to_deg(angle_between(P[k].pose.orientation, P[j].pose.orientation)) /
                 (P[j].t - P[k].t).seconds());
    gs.push_back(g / static_cast<double>(b - a));
  }
  REQUIRE(ps.size() > 250);
  double mp = 0, mg = 0;
  for (std::size_t k = 0; k < ps.size(); ++k) mp += ps[k] / ps.size(), mg += gs[k] / gs.size();
  double cov = 0, vp = 0, vg = 0;
  for (std::size_t k = 0; k < ps.size(); ++k)
    cov += (ps[k] - mp) * (gs[k] - mg), vp += (ps[k] - mp) * (ps[k] - mp), vg += (gs[k] - mg) * (gs[k] - mg);
  CHECK(cov / std::sqrt(vp * vg) > 0.8);
  CHECK_THAT(percentile(ps, 0.5), WithinAbs(22.5, 2.0));
  // Peak pose speed over 5 ms windows: 1517 deg/s at 8.19 s, three times what the (saturating) gyro can
  // report, so a tracking correction rather than head motion. It stays under the default jump limit
  // (2000 deg/s). The README's "213 deg/s" was measured another way (undocumented).
  CHECK_THAT(rec.poses.report.peak_speed_deg_s, WithinAbs(1517, 2));
  CHECK(rec.poses.report.max_norm_error < 1e-5);
}

TEST_CASE("The Index poses are w first: their rate matches libsurvive's own angular velocity", "[tracking]") {
  const auto path = test::shared_file("traces/public/libsurvive-extras-data/tests/index-yank-up-down.rec.gz");
  if (!path) return;
  ValidationPolicy pol;
  pol.time_repeat = OnProblem::repair;
  const LibsurviveRecording rec = read_libsurvive(*path, pol);
  // The world-frame rate of the poses over 10 samples, rotation_vector(q1 q0⁻¹)/dt, against the VELOCITY
  // line at the middle sample's time (same world frame). Reading the quaternion x first instead gives a
  // rate pointing elsewhere. Measured median cosine: 0.977 (w first), -0.21 (x first).
  const auto& P = rec.poses.samples;
  auto median_cos = [&](bool x_first) {
    auto q_of = [&](std::size_t i) {
      const Quat& q = P[i].pose.orientation;
      return x_first ? Quat(q.z, q.w, q.x, q.y) : q;  // the file's (qw qx qy qz) read as (x y z w)
    };
    std::vector<double> cosines;
    std::size_t v = 0;
    for (std::size_t i = 0; i + 10 < P.size(); i += 5) {
      const Vec3 w =
          rotation_vector(q_of(i + 10) * glm::conjugate(q_of(i))) / (P[i + 10].t - P[i].t).seconds();
      while (v < rec.velocities.size() && rec.velocities[v].t < P[i + 5].t) ++v;
      if (v >= rec.velocities.size() || rec.velocities[v].t != P[i + 5].t) continue;
      const Vec3 ref = rec.velocities[v].angular_rad_s;
      if (glm::length(ref) < 0.5 || glm::length(w) < 0.5) continue;  // rad/s: moving
      cosines.push_back(glm::dot(w, ref) / (glm::length(w) * glm::length(ref)));
    }
    REQUIRE(cosines.size() > 300);
    return percentile(cosines, 0.5);
  };
  CHECK(median_cos(false) > 0.95);
  CHECK(median_cos(true) < 0.5);
}

TEST_CASE("libsurvive reader rejects each malformed recording with its own located message", "[tracking]") {
  struct Case {
    const char* file;
    const char* where;
    const char* message;
  };
  const Case c = GENERATE(values<Case>({
      {"libsurvive_pose_short.rec", ":5: ", "POSE line has 6 values, expected 7 (x y z qw qx qy qz)"},
      {"libsurvive_imu_short.rec", ":4: ", "IMU line 'i' has 11 values, expected 12"},
      {"libsurvive_bad_number.rec", ":5: ", "POSE qx '0.7o' is not a number"},
      {"libsurvive_bad_time.rec", ":4: ", "time field '1.1a' is not a number of seconds"},
      {"libsurvive_bad_ticks.rec", ":4: ", "IMU ticks '-5' is not a 32-bit unsigned integer"},
      {"libsurvive_two_devices.rec", ": ", "several devices have motion data (T20, WM0)"},
      {"libsurvive_no_motion.rec", ": ", "no POSE or IMU ('i') lines"},
      {"libsurvive_truncated.rec.gz", ": ", "gzip: truncated"},
      {"libsurvive_corrupt.rec.gz", ": ", "gzip: corrupt data"},
      {"libsurvive_pose_backwards.rec", ":6: ", "goes backwards (line 4 is at"},
  }));
  const std::string msg = error_of(corpus(c.file));
  CAPTURE(msg);
  CHECK_THAT(msg, Contains(std::string(c.file) + c.where));
  CHECK_THAT(msg, Contains(c.message));
}

TEST_CASE("libsurvive reader picks a named device, reads CRLF data lines and gzip", "[tracking]") {
  LibsurviveOptions opt;
  opt.device = "WM0";
  const LibsurviveRecording wm = read_libsurvive(corpus("libsurvive_two_devices.rec"), {}, {}, opt);
  CHECK(wm.poses.samples.size() == 2);
  CHECK(wm.imu.samples.empty());
  opt.device = "T99";
  CHECK_THAT(error_of(corpus("libsurvive_two_devices.rec"), opt),
             Contains("device 'T99' has no POSE or IMU lines (devices with data: T20, WM0)"));

  const LibsurviveRecording a = read_libsurvive(corpus("libsurvive_ok.rec"));
  const LibsurviveRecording b = read_libsurvive(corpus("libsurvive_ok.rec.gz"));
  REQUIRE(a.poses.samples.size() == 2);
  REQUIRE(b.poses.samples.size() == 2);
  REQUIRE(a.imu.samples.size() == 2);
  // w first: "0.5 0.5 -0.5 0.5" is (w, x, y, z).
  CHECK(a.poses.samples[0].pose.orientation.w == 0.5);
  CHECK(a.poses.samples[0].pose.orientation.y == -0.5);
  CHECK(a.poses.samples[0].pose.position.z == 1.5);
  CHECK(b.poses.samples[1].t == a.poses.samples[1].t);
  // Scaling as libsurvive does for an HMD; tick time: 48 000 ticks = 1 ms.
  CHECK_THAT(a.imu.samples[0].gyro_rad_s.x, WithinRel(deg_to_rad(16384 * 500.0 / 32768), 1e-12));
  CHECK_THAT(a.imu.samples[0].accel_m_s2.z, WithinRel(9.80665, 1e-12));
  CHECK(a.imu.samples[1].t - a.imu.samples[0].t == Duration::ms(1));
}

TEST_CASE("libsurvive lines of another shape are counted under one key, not one key per value",
          "[tracking]") {
  mtp::test::ScratchDir dir("libsurvive shapes");
  const auto p = dir.path() / "shapes.rec";
  std::string text;
  for (int i = 0; i < 5; ++i)
    text += std::to_string(0.01 * i) + " T20 POSE 0 0 0 1 0 0 0\n";
  // Lines whose type field holds a number or a codename: no device field.
  text += "0.05 LH_POSE 123456 1 2\n0.06 KN0 9876 x\n0.07 T20 WM0 y\n0.08 T20 LH_POSE 0 0 0 1 0 0 0\n";
  mtp::test::write_text(p, text);
  const LibsurviveRecording rec = read_libsurvive(p, {}, {}, {});
  CHECK(rec.skipped_lines.at("(lines of another shape)") == 3);
  CHECK(rec.skipped_lines.at("LH_POSE") == 1);
  CHECK(rec.skipped_lines.size() == 2);
  CHECK(rec.poses.samples.size() == 5);
}

TEST_CASE("A libsurvive host time beyond 146 years is a located error", "[tracking]") {
  mtp::test::ScratchDir dir("libsurvive extreme");
  const auto p = dir.path() / "far.rec";
  mtp::test::write_text(p, "0.0 T20 POSE 0 0 0 1 0 0 0\n9.2e9 T20 i 0 1 0 0 0 0 0 0 0 0 0 1\n");
  CHECK_THROWS_WITH(read_libsurvive(p, {}, {}, {}),
                    Catch::Matchers::Contains("far.rec:2: time field '9.2e9' is out of range (more than 146 years)"));
}

TEST_CASE("The Index recording's CONFIG gives its IMU calibration and the IMU's axes in the head frame",
          "[tracking]") {
  const auto path = test::shared_file("traces/public/libsurvive-extras-data/tests/index-yank-up-down.rec.gz");
  if (!path) return;
  ValidationPolicy pose_policy;
  pose_policy.time_repeat = OnProblem::repair;
  const LibsurviveRecording rec = read_libsurvive(*path, pose_policy);
  REQUIRE(rec.imu_calibration);
  const auto& c = *rec.imu_calibration;
  // The values of the CONFIG line's "imu" block.
  CHECK(c.gyro_bias == Vec3(-0.0149721177, -0.00385834742, 0.0266171675));
  CHECK(c.acc_scale == Vec3(0.999282241, 0.998573601, 1.00038922));
  CHECK(c.gyro_scale == Vec3(1, 1, 1));  // absent: unit scale
  REQUIRE(c.has_placement);
  // imu.plus_x = −y_dev, imu.plus_z = +z_dev; head.plus_x = −x_dev, head.plus_z = −z_dev: so in the head
  // frame the IMU's x is −y, its y is −x and its z is −z.
  CHECK(glm::length(c.imu_to_head * Vec3(1, 0, 0) - Vec3(0, -1, 0)) < 1e-6);
  CHECK(glm::length(c.imu_to_head * Vec3(0, 1, 0) - Vec3(-1, 0, 0)) < 1e-6);
  CHECK(glm::length(c.imu_to_head * Vec3(0, 0, 1) - Vec3(0, 0, -1)) < 1e-6);
  // A recording without a CONFIG line has none.
  CHECK_FALSE(read_libsurvive(corpus("libsurvive_ok.rec")).imu_calibration);
}
