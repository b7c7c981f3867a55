// The adaptive linear predictor (tracking/adaptive_linear_predictor.h) against closed forms: exact on a
// constant turn from 1e-6 to 6000 deg/s and horizons to 1 s; on a sampled sinusoid its RLS weights reach
// the exact AR(2) recursion ω_{k+1} = 2 cos(2π f Δ) ω_k − ω_{k−1} and its prediction the truth; and at the
// extremes (irregular and near-duplicate report times, a still head, reports of pure noise) no NaN and
// no divergence.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/core/random.h"
#include "tracking/adaptive_linear_predictor.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::WithinAbs;

namespace {
TrackerReport report_at(const MotionSource& m, TimePoint t) {
  TrackerReport r;
  r.sensor_time = r.arrival = t;
  r.pose = m.pose_at(t).pose;
  return r;
}
}  // namespace

TEST_CASE("Adaptive linear prediction is exact on a constant turn from 1e-6 to 6000 deg/s, horizons to 1 s",
          "[tracking]") {
  const double speed = GENERATE(1e-6, 1e-3, 1.0, 300.0, 6000.0);
  const int order = GENERATE(1, 4, 16);
  const ConstantTurn turn(speed, glm::normalize(Vec3(0.3, 1, -0.2)));
  AdaptiveLinearConfig c;
  c.order = order;
  AdaptiveLinearPredictor p(c);
  for (int i = 0; i < 200; ++i) p.observe(report_at(turn, TimePoint::from_ns(std::int64_t{i} * 1'000'000)));
  const TimePoint last = TimePoint::from_ns(199'000'000);
  for (const double h_ms : {0.0, 5.0, 20.0, 50.0, 300.0, 1000.0}) {
    const TimePoint target = last + Duration::from_ms(h_ms);
    const auto pred = p.predict(target);
    REQUIRE(pred.has_value());
    INFO(speed << " deg/s, order " << order << ", h " << h_ms << " ms");
    CHECK(std::abs(glm::length(pred->pose.orientation) - 1.0) < 1e-12);
    // The turn's angle over 1 s at 6000 deg/s is 6000 deg: exact to the rounding of 1000 steps.
    CHECK(angle_between(pred->pose.orientation, turn.pose_at(target).pose.orientation) <
          1e-9 + 1e-12 * speed);
  }
  CHECK_THAT(p.weights()[0], WithinAbs(1.0, 1e-6));  // every residual ~0: the weights stay near CV
}

TEST_CASE("On a sampled sinusoid the weights reach the AR(2) recursion and the prediction the truth",
          "[tracking]") {
  const double f = 0.7, dt = 0.01;  // Hz, s
  const Sinusoid wave(25.0, f, 10.0, glm::normalize(Vec3(0.1, 1, 0.2)));
  AdaptiveLinearConfig c;
  c.order = 2;
  c.forgetting = 0.98;
  AdaptiveLinearPredictor p(c);
  const int n = 3000;
  for (int i = 0; i <= n; ++i) p.observe(report_at(wave, TimePoint::from_seconds(i * dt)));
  // The mean rate over [t_{k−1}, t_k] is a sinusoid in k of frequency f: the exact recursion holds.
  CHECK_THAT(p.weights()[0], WithinAbs(2 * std::cos(2 * kPi * f * dt), 1e-6));
  CHECK_THAT(p.weights()[1], WithinAbs(-1.0, 1e-6));
  for (const int steps : {1, 3, 10}) {
    const TimePoint target = TimePoint::from_seconds((n + steps) * dt);
    INFO(steps << " report intervals ahead");
    CHECK(angle_between(p.predict(target)->pose.orientation, wave.pose_at(target).pose.orientation) < 1e-6);
  }
}

TEST_CASE(
    "Adaptive linear prediction stays finite and bounded on irregular, near-duplicate and noise reports",
    "[tracking]") {
  const int order = GENERATE(2, 8);
  AdaptiveLinearConfig c;
  c.order = order;
  SECTION("jittered times and pairs 2 us apart on a noisy sinusoid: within twice the regular errors") {
    const Sinusoid wave(20.0, 0.5, 0.0, glm::normalize(Vec3(0.1, 1, -0.2)));
    const auto rms20 = [&](int schedule) {
      AdaptiveLinearPredictor p(c);
      RandomStream jitter(7), noise(8);
      double sum = 0;
      int n = 0;
      for (int i = 0; i < 20'000; ++i) {
        const TimePoint tick = TimePoint::from_ns(std::int64_t{i} * 1'000'000);
        std::vector<TimePoint> times{tick};
        if (schedule == 1) times[0] = tick + Duration::from_seconds(jitter.uniform(-0.3e-3, 0.3e-3));
        if (schedule == 2) times.push_back(tick + Duration::us(2));
        for (const TimePoint t : times) {
          TrackerReport r = report_at(wave, t);
          const Vec3 v(noise.normal(), noise.normal(), noise.normal());
          r.pose.orientation = quat_from_rotation_vector(v * deg_to_rad(0.01)) * r.pose.orientation;
          p.observe(r);
        }
        if (i < 1000) continue;
        const TimePoint target = times.back() + Duration::ms(20);
        const auto pred = p.predict(target);
        REQUIRE(std::isfinite(pred->pose.orientation.w));
        sum += std::pow(angle_between(pred->pose.orientation, wave.pose_at(target).pose.orientation), 2);
        ++n;
      }
      return std::sqrt(sum / n);
    };
    const double regular = rms20(0), jittered = rms20(1), pairs = rms20(2);
    INFO("order " << order << ": RMS at 20 ms regular " << rad_to_deg(regular) << " deg, jittered "
                  << rad_to_deg(jittered) << ", pairs " << rad_to_deg(pairs));
    CHECK(jittered < 2 * regular);
    CHECK(pairs < 2 * regular);
    CHECK(regular < deg_to_rad(0.5));  // 20 deg at 0.5 Hz moves 1.3 deg in 20 ms at its fastest
  }
  SECTION("a still head (omega exactly zero, q and -q) is held at every horizon") {
    AdaptiveLinearPredictor p(c);
    const Quat q = quat_from_axis_angle({0, 1, 0}, 0.3);
    for (int i = 0; i < 50; ++i) {
      TrackerReport r;
      r.sensor_time = TimePoint::from_seconds(i * 1e-3);
      r.pose.orientation = i % 2 ? -q : q;
      p.observe(r);
    }
    for (const double h : {0.001, 0.1, 1.0})
      CHECK(angle_between(p.predict(TimePoint::from_seconds(0.049 + h))->pose.orientation, q) < 1e-12);
  }
  SECTION("reports of pure noise: the fitted filter may be anything, the turn stays within its cap") {
    AdaptiveLinearPredictor p(c);
    RandomStream noise(3);
    double fastest = 0;  // rad/s, between consecutive reports
    Quat before(1, 0, 0, 0);
    for (int i = 0; i < 5000; ++i) {
      TrackerReport r;
      r.sensor_time = TimePoint::from_ns(std::int64_t{i} * 11'000'000);
      const Vec3 v(noise.normal(), noise.normal(), noise.normal());
      r.pose.orientation = quat_from_rotation_vector(v * 0.01);
      if (i > 0) fastest = std::max(fastest, angle_between(r.pose.orientation, before) / 0.011);
      before = r.pose.orientation;
      p.observe(r);
      const auto far = p.predict(r.sensor_time + Duration::s(1));
      REQUIRE(far.has_value());
      REQUIRE(std::abs(glm::length(far->pose.orientation) - 1.0) < 1e-9);
      // Over 50 ms the turn is at most 1.25 × the fastest rate seen (under half a turn, so measurable).
      const auto near = p.predict(r.sensor_time + Duration::ms(50));
      REQUIRE(angle_between(near->pose.orientation, r.pose.orientation) <= 1.25 * fastest * 0.05 + 1e-9);
    }
  }
  SECTION("a rate growing 20 % a report (a fit that iterated diverges) is held to 1.25 times the newest") {
    AdaptiveLinearPredictor p(c);
    double angle = 0, rate = 0.01;  // rad, rad/s
    for (int i = 0; i < 40; ++i, rate *= 1.2) {
      angle += rate * 0.01;
      TrackerReport r;
      r.sensor_time = TimePoint::from_seconds(0.01 * i);
      r.pose.orientation = quat_from_axis_angle({0, 1, 0}, angle);
      p.observe(r);
    }
    const Quat newest = quat_from_axis_angle({0, 1, 0}, angle);
    for (const double h : {0.05, 0.1, 1.0}) {
      const auto pred = p.predict(TimePoint::from_seconds(0.39 + h));
      REQUIRE(std::isfinite(pred->pose.orientation.w));
      if (1.25 * rate * h < kPi)  // measurable as an angle
        CHECK(angle_between(pred->pose.orientation, newest) <= 1.25 * (rate / 1.2) * h + 1e-9);
    }
  }
  SECTION("a NaN report is an error; duplicated and older reports are ignored") {
    AdaptiveLinearPredictor p(c);
    const ConstantTurn turn(90.0);
    for (const double t : {0.001, 0.002, 0.002, 0.0015, 0.003, 0.004, 0.005})
      p.observe(report_at(turn, TimePoint::from_seconds(t)));
    const TimePoint target = TimePoint::from_seconds(0.015);
    CHECK(angle_between(p.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-9);
    TrackerReport bad = report_at(turn, TimePoint::from_seconds(0.006));
    bad.pose.orientation.x = std::nan("");
    CHECK_THROWS_AS(p.observe(bad), std::invalid_argument);
  }
}
