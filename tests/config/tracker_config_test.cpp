// The [tracker] table: defaults, every key, located errors, and the tracker it builds.
#include <catch2/catch.hpp>

#include <string>

#include "sim/config/config.h"
#include "sim/config/tracker_config.h"
#include "tracking/imu/fusion_tracker.h"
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

TEST_CASE("Without a [tracker] table the tracker samples the truth at 1 kHz with no latency", "[config]") {
  const tracking::ConstantTurn truth(100);
  for (const char* text : {"", "[tracker]\nkind = \"ideal\"\n"}) {
    auto doc = Document::parse(text, "exp.toml");
    const auto settings = sim::read_tracker_settings(doc->root());
    doc->check_all_used();
    CHECK(settings.kind == sim::TrackerKind::ideal);
    const auto tr = sim::make_tracker_factory(settings, doc->root(), truth, 1)(truth);
    // At 2.3456 s the newest sample is the one at 2.345 s (1 kHz from t = 0).
    const auto r = tr->newest(TimePoint::from_ns(2'345'600'000));
    REQUIRE(r.has_value());
    CHECK(r->sensor_time == TimePoint::from_ns(2'345'000'000));
    CHECK(r->arrival == r->sensor_time);
    CHECK(angle_between(r->pose.orientation, truth.pose_at(r->sensor_time).pose.orientation) < 1e-12);
  }
}

TEST_CASE("An ideal tracker's rate and latency are read from [tracker]", "[config]") {
  auto doc = Document::parse("[tracker]\nkind = \"ideal\"\nrate_hz = 250\nlatency_ms = 3\n", "exp.toml");
  const auto s = sim::read_tracker_settings(doc->root());
  doc->check_all_used();
  CHECK(s.ideal.rate_hz == 250);
  CHECK(s.ideal.latency == Duration::ms(3));
  const tracking::ConstantTurn truth(100);
  const auto tr = sim::make_tracker_factory(s, doc->root(), truth, 1)(truth);
  // At 1.0099 s: samples every 4 ms arriving 3 ms late; 1.004 s arrived at 1.007 s, 1.008 s not yet.
  const auto r = tr->newest(TimePoint::from_ns(1'009'900'000));
  REQUIRE(r.has_value());
  CHECK(r->sensor_time == TimePoint::from_ns(1'004'000'000));
  CHECK(r->arrival == TimePoint::from_ns(1'007'000'000));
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
  CHECK(s.kind == sim::TrackerKind::imu_fusion);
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
  const auto settings = sim::read_tracker_settings(doc->root());
  doc->check_all_used();
  const auto tr = sim::make_tracker_factory(settings, doc->root(), truth, 7)(truth);
  REQUIRE(tr);
  // At t = 1.0 s the newest arrived sample was taken at 0.995 s (1 kHz, 5 ms latency).
  const auto r = tr->newest(TimePoint::from_seconds(1.0));
  REQUIRE(r.has_value());
  CHECK(r->sensor_time == TimePoint::from_seconds(0.995));
  CHECK(r->arrival == TimePoint::from_seconds(1.0));
  const double err = angle_between(r->pose.orientation, truth.pose_at(TimePoint::from_seconds(0.995)).pose.orientation);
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
