// The [tracker] table: defaults, every key, located errors, and the tracker it builds.
#include <catch2/catch.hpp>

#include <string>

#include "sim/config.h"
#include "sim/tracker_config.h"
#include "tracking/fusion_tracker.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using Catch::Matchers::Contains;
using mtp::config::ConfigError;
using mtp::config::Document;

namespace {
std::string error_of(const std::string& text) {
  try {
    auto doc = Document::parse(text, "exp.toml");
    sim::read_tracker_settings(doc->root());
    doc->check_all_used();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("Without a [tracker] table the tracker is ideal and read_tracker returns nullptr", "[sim]") {
  auto doc = Document::parse("", "exp.toml");
  const tracking::ConstantTurn truth(100);
  CHECK(sim::read_tracker(doc->root(), truth, 1, TimePoint::from_seconds(1)) == nullptr);
  auto doc2 = Document::parse("[tracker]\nkind = \"ideal\"\n", "exp.toml");
  CHECK(sim::read_tracker(doc2->root(), truth, 1, TimePoint::from_seconds(1)) == nullptr);
  doc2->check_all_used();
}

TEST_CASE("Every [tracker.imu] and [tracker.fusion] key reaches the models", "[sim]") {
  auto doc = Document::parse(R"(
[tracker]
kind = "imu_fusion"
[tracker.imu]
rate_hz = 500
gyro_noise_deg_s_rt_hz = 0.02
accel_noise_m_s2_rt_hz = 0.003
gyro_bias_deg_s = 0.5
accel_bias_m_s2 = 0.05
gyro_bias_walk_deg_s_rt_s = 0.001
accel_bias_walk_m_s2_rt_s = 0.0002
quantize = false
gyro_full_scale_deg_s = 500
accel_full_scale_g = 4
jitter_ms = 0.05
drop_probability = 0.01
latency_ms = 4
[tracker.fusion]
filter = "mahony"
gain = 2
integral_gain = 0.1
accel_gate_g = 0.2
)",
                             "exp.toml");
  const auto s = sim::read_tracker_settings(doc->root());
  doc->check_all_used();
  CHECK_FALSE(s.ideal);
  CHECK(s.imu.rate_hz == 500);
  CHECK(s.imu.gyro_noise_deg_s_rt_hz == 0.02);
  CHECK(s.imu.accel_noise_m_s2_rt_hz == 0.003);
  CHECK(s.imu.gyro_bias_deg_s == 0.5);
  CHECK(s.imu.accel_bias_m_s2 == 0.05);
  CHECK(s.imu.gyro_bias_walk_deg_s_rt_s == 0.001);
  CHECK(s.imu.accel_bias_walk_m_s2_rt_s == 0.0002);
  CHECK_FALSE(s.imu.quantize);
  CHECK(s.imu.gyro_full_scale_deg_s == 500);
  CHECK(s.imu.accel_full_scale_g == 4);
  CHECK(s.imu.jitter == Duration::us(50));
  CHECK(s.imu.drop_probability == 0.01);
  CHECK(s.imu.latency == Duration::ms(4));
  CHECK(s.fusion.filter == tracking::FusionFilterKind::mahony);
  CHECK(s.fusion.gain == 2);
  CHECK(s.fusion.integral_gain == 0.1);
  CHECK(s.fusion.accel_gate_g == 0.2);
}

TEST_CASE("An imu_fusion tracker lags the truth by its latency and is seeded", "[sim]") {
  auto doc = Document::parse(
      "[tracker]\nkind = \"imu_fusion\"\n[tracker.imu]\nlatency_ms = 5\ngyro_noise_deg_s_rt_hz = 0\n"
      "accel_noise_m_s2_rt_hz = 0\nquantize = false\n[tracker.fusion]\nfilter = \"gyro_only\"\n",
      "exp.toml");
  const tracking::ConstantTurn truth(100);
  const auto tr = sim::read_tracker(doc->root(), truth, 7, TimePoint::from_seconds(2));
  doc->check_all_used();
  REQUIRE(tr);
  // At t = 1.0 s the newest arrived sample was taken at 0.995 s (1 kHz, 5 ms latency).
  const double err = angle_between(tr->pose_at(TimePoint::from_seconds(1.0)).pose.orientation,
                                   truth.pose_at(TimePoint::from_seconds(0.995)).pose.orientation);
  CHECK(err < 1e-9);
  CHECK_THAT(tr->describe(), Contains("gyro_only"));
}

TEST_CASE("Bad [tracker] values are located errors", "[sim]") {
  CHECK_THAT(error_of("[tracker]\nkind = \"kalman\"\n"), Contains("exp.toml:2") && Contains("tracker.kind"));
  CHECK_THAT(error_of("[tracker]\nkind = \"imu_fusion\"\n[tracker.imu]\nrate_hz = 0\n"),
             Contains("exp.toml:4") && Contains("tracker.imu.rate_hz") && Contains("out of range"));
  CHECK_THAT(error_of("[tracker]\nkind = \"imu_fusion\"\n[tracker.imu]\ndrop_probability = 1\n"),
             Contains("tracker.imu.drop_probability"));
  CHECK_THAT(error_of("[tracker]\nkind = \"imu_fusion\"\n[tracker.imu]\ngyro_noise = 1\n"),
             Contains("exp.toml:4") && Contains("unknown key"));
  CHECK_THAT(error_of("[tracker]\n[tracker.imu]\nrate_hz = 100\n"),
             Contains("only with kind = \"imu_fusion\""));
  CHECK_THAT(error_of("[tracker]\nkind = \"imu_fusion\"\n[tracker.fusion]\nintegral_gain = 1\n"),
             Contains("tracker.fusion.integral_gain") && Contains("mahony"));
  CHECK_THAT(error_of("[tracker]\nkind = \"imu_fusion\"\n[tracker.fusion]\nfilter = \"ekf\"\n"),
             Contains("tracker.fusion.filter"));
}
