// The IMU model against closed forms: specific force, rates, noise statistics, quantization, delivery.
#include <catch2/catch.hpp>

#include <cmath>

#include "tracking/imu/imu_model.h"
#include "tracking/synthetic_motion.h"
#include "tracking_test_support.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::tracking::test_support::ideal;
using mtp::tracking::test_support::Still;

TEST_CASE("A resting head's accelerometer reads the reaction to gravity, +9.81 m/s^2 up in the head frame",
          "[tracking]") {
  const double pitch = GENERATE(0.0, 30.0, -90.0);
  const Still still(quat_from_axis_angle({1, 0, 0}, deg_to_rad(pitch)));
  ImuModel m(still, ideal(), 1);
  const ImuSample s = m.next();
  // Rotation about +X by θ: Rᵀ·ŷ = (0, cos θ, −sin θ); looking up (θ > 0) tips "up" towards −Z (forward).
  CHECK_THAT(s.accel_m_s2.x, WithinAbs(0, 1e-12));
  CHECK_THAT(s.accel_m_s2.y, WithinAbs(kStandardGravity * std::cos(deg_to_rad(pitch)), 1e-9));
  CHECK_THAT(s.accel_m_s2.z, WithinAbs(-kStandardGravity * std::sin(deg_to_rad(pitch)), 1e-9));
  CHECK(glm::length(s.gyro_rad_s) == 0.0);
}

TEST_CASE("A noise-free gyro reads a constant turn's rate in the body frame, even at 6000 deg/s and 10 Hz",
          "[tracking]") {
  const double rate_hz = GENERATE(10.0, 1000.0, 10000.0);
  const double speed = GENERATE(1e-3, 300.0, 6000.0);
  const Vec3 axis = glm::normalize(Vec3(0.3, 1, -0.2));
  const ConstantTurn turn(speed, axis);
  ImuModel m(turn, ideal(rate_hz), 1);
  for (int i = 0; i < 5; ++i) {
    const ImuSample s = m.next();
    // For a turn about a fixed axis the body and world axes coincide.
    const Vec3 expect = axis * deg_to_rad(speed);
    CHECK(glm::length(s.gyro_rad_s - expect) <= 1e-9 * std::max(1.0, deg_to_rad(speed)));
  }
}

TEST_CASE("White noise has the density's per-sample sigma, sigma_d * sqrt(rate)", "[tracking]") {
  const double rate_hz = GENERATE(100.0, 1000.0);
  ImuModelConfig c = ideal(rate_hz);
  c.gyro_noise_deg_s_rt_hz = 0.1;
  c.accel_noise_m_s2_rt_hz = 0.002;
  const Still still(Quat(1, 0, 0, 0));
  ImuModel m(still, c, 7);
  const int n = 40000;
  double sg = 0, sa = 0, mg = 0;
  for (int i = 0; i < n; ++i) {
    const ImuSample s = m.next();
    sg += s.gyro_rad_s.x * s.gyro_rad_s.x;
    mg += s.gyro_rad_s.z;
    sa += (s.accel_m_s2.y - kStandardGravity) * (s.accel_m_s2.y - kStandardGravity);
  }
  // The sample sigma of 40 000 normals is within 1.1% (3 sigma of its 0.35% error).
  CHECK_THAT(std::sqrt(sg / n), WithinRel(deg_to_rad(0.1) * std::sqrt(rate_hz), 0.011));
  CHECK_THAT(std::sqrt(sa / n), WithinRel(0.002 * std::sqrt(rate_hz), 0.011));
  CHECK(std::abs(mg / n) < 4 * deg_to_rad(0.1) * std::sqrt(rate_hz) / std::sqrt(n));
}

TEST_CASE("The gyro bias walks with variance sigma_b^2 * t", "[tracking]") {
  ImuModelConfig c = ideal(100);
  c.gyro_bias_walk_deg_s_rt_s = 0.01;
  const Still still(Quat(1, 0, 0, 0));
  const int runs = 300;
  double var = 0;
  for (int r = 0; r < runs; ++r) {
    ImuModel m(still, c, 1000 + static_cast<std::uint64_t>(r));
    m.generate_until(TimePoint::from_seconds(10));
    var += m.gyro_bias_rad_s().y * m.gyro_bias_rad_s().y;
  }
  // 300 runs: the variance estimate is within ±25% (3 sigma: 3·sqrt(2/300) = 24%).
  CHECK_THAT(var / runs, WithinRel(std::pow(deg_to_rad(0.01), 2) * 10.0, 0.25));
}

TEST_CASE("Quantization rounds to full_scale/32768 counts and saturates at +32767 counts", "[tracking]") {
  ImuModelConfig c = ideal(1000);
  c.quantize = true;
  c.gyro_full_scale_deg_s = 500;
  const ConstantTurn slow(12.345);  // yaw, +Y
  ImuModel m(slow, c, 1);
  const ImuSample s = m.next();
  const double lsb = deg_to_rad(500.0) / 32768;
  CHECK_THAT(s.gyro_rad_s.y, WithinAbs(std::nearbyint(deg_to_rad(12.345) / lsb) * lsb, 1e-15));
  CHECK_FALSE(s.gyro_saturated);
  const ConstantTurn yank(-700.0);  // beyond ±500 deg/s, like the Index yank (README 2b)
  ImuModel sat(yank, c, 1);
  const ImuSample t = sat.next();
  CHECK(t.gyro_saturated);
  CHECK(t.gyro_rad_s.y == -32768 * lsb);
  const ConstantTurn fast(900.0);
  ImuModel sat_up(fast, c, 1);
  CHECK(sat_up.next().gyro_rad_s.y == 32767 * lsb);
  CHECK(sat_up.stats().gyro_saturated == 1);
}

TEST_CASE("Jitter, latency and drops shape delivery, and the same seed gives the same samples",
          "[tracking]") {
  ImuModelConfig c = ideal(1000);
  c.jitter = Duration::us(50);
  c.latency = Duration::ms(3);
  c.drop_probability = 0.05;
  const Still still(Quat(1, 0, 0, 0));
  const TimePoint t0 = TimePoint::from_ns(1'700'000'000'000'000'000);  // far from zero: ns since 1970
  ImuModel m(still, c, 42, t0);
  const auto v = m.generate_until(t0 + Duration::s(20));
  const auto& st = m.stats();
  CHECK(st.generated == 20000);
  CHECK(v.size() == st.generated - st.dropped);
  // 20 000 Bernoulli(0.05) draws: 1000 ± 3·31.
  CHECK(std::abs(static_cast<double>(st.dropped) - 1000) < 93);
  double sj = 0;
  for (const auto& s : v) {
    const TimePoint tick = m.clock().tick(static_cast<std::int64_t>(s.sequence));
    REQUIRE(s.arrival_time - tick == Duration::ms(3));
    const double j = static_cast<double>((s.sample_time - tick).count_ns());
    sj += j * j;
  }
  CHECK_THAT(std::sqrt(sj / static_cast<double>(v.size())), WithinRel(50'000, 0.02));
  ImuModel again(still, c, 42, t0);
  const auto w = again.generate_until(t0 + Duration::s(20));
  REQUIRE(w.size() == v.size());
  CHECK(w.back().sample_time == v.back().sample_time);
  ImuModel other(still, c, 43, t0);
  CHECK(other.generate_until(t0 + Duration::s(20)).size() != v.size());
}

TEST_CASE("The IMU model rejects impossible parameters", "[tracking]") {
  const Still still(Quat(1, 0, 0, 0));
  ImuModelConfig c;
  c.drop_probability = 1.0;
  CHECK_THROWS_WITH(ImuModel(still, c, 1), Catch::Contains("drop_probability"));
  c = {};
  c.gyro_noise_deg_s_rt_hz = -1;
  CHECK_THROWS_WITH(ImuModel(still, c, 1), Catch::Contains("noise"));
}

TEST_CASE("A yank beyond a +-500 deg/s gyro saturates for the closed-form share of the time", "[tracking]") {
  // The Index recording (README 2b) peaks at 516 deg/s on a ±500 deg/s gyro and clips. A sinusoid of peak
  // rate P exceeds the largest count's rate L = 500·32767/32768 for the share (2/π)·acos(L/P) of the time.
  ImuModelConfig c = ideal(1000);
  c.quantize = true;
  c.gyro_full_scale_deg_s = 500;
  const double peak = 560;
  const Sinusoid yank(peak / (2 * kPi * 2.0), 2.0);  // 2 Hz, amplitude set for the peak rate
  ImuModel m(yank, c, 1);
  m.generate_until(TimePoint::from_seconds(50));
  const double share =
      static_cast<double>(m.stats().gyro_saturated) / static_cast<double>(m.stats().generated);
  const double expect = 2 / kPi * std::acos(500.0 * 32767 / 32768 / peak);
  WARN("saturated share " << share << " (closed form " << expect << ")");
  // The mean rate over each 1 ms interval is a little below the instantaneous peak: allow 1% of the share.
  CHECK_THAT(share, WithinAbs(expect, 0.01));
}
