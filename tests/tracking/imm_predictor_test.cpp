// The interacting-multiple-models predictor (tracking/imm_predictor.h) against closed forms: on a constant
// turn from 1e-6 to 6000 deg/s its prediction is exact where the still model is ruled out and otherwise
// within the still model's bound; its mode probabilities go to constant velocity on a steady turn and to
// still at rest; irregular and near-duplicate report times stay finite and close to the regular errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/core/random.h"
#include "tracking/imm_predictor.h"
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

// The still model alone is a random walk filter: per axis P⁻ = P + σ_s²Δt, K = P⁻ / (P⁻ + σ_q²), its
// steady state P⁻² − qP⁻ − qr = 0 (q = σ_s²Δt, r = σ_q²); on a ramp ω t it lags by τ = Δt (1 − K) / K.
// Mixing with the moving models only widens its P (K grows, the lag shrinks), and the prediction is a
// mode-weighted mean of turns, still's within ω (h + τ) of the truth, so |error| <= ω (h + τ) at every
// speed while the moving models are nearer. Not a closed form: where still dominates (slow turns), mixing
// pulls the CA model's rate down and gives it an acceleration, which at 1 s carries it past that bound
// (1 deg/s at 1 kHz: 1.25 ω (h + τ)); there the check is 1.5 ω (h + τ), an observed margin.
double still_lag_s(const ImmConfig& c, double dt) {
  const double q = c.still_noise_rad * c.still_noise_rad * dt, r = std::pow(c.orientation_noise_rad, 2);
  const double prior = (q + std::sqrt(q * q + 4 * q * r)) / 2;
  const double k = prior / (prior + r);
  return dt * (1 - k) / k;
}

TEST_CASE(
    "The IMM is exact on a constant turn where the still model is ruled out, within its lag bound below",
    "[tracking]") {
  const double speed = GENERATE(1e-6, 1e-3, 1.0, 10.0, 100.0, 300.0, 6000.0);
  const std::int64_t step_ns = GENERATE(std::int64_t{1'000'000}, std::int64_t{11'111'111});
  const ConstantTurn turn(speed, glm::normalize(Vec3(0.3, 1, -0.2)));
  const ImmConfig c;
  ImmPredictor p(c);
  for (int i = 0; i < 2000; ++i) p.observe(report_at(turn, TimePoint::from_ns(i * step_ns)));
  const TimePoint last = TimePoint::from_ns(1999 * step_ns);
  const double tau = still_lag_s(c, step_ns * 1e-9), w = deg_to_rad(speed);
  const double still = p.mode_probabilities()[0];
  for (const double h_ms : {0.0, 5.0, 20.0, 50.0, 300.0, 1000.0}) {
    const TimePoint target = last + Duration::from_ms(h_ms);
    const auto pred = p.predict(target);
    REQUIRE(pred.has_value());
    const double err = angle_between(pred->pose.orientation, turn.pose_at(target).pose.orientation);
    INFO(speed << " deg/s, report every " << step_ns << " ns, h " << h_ms << " ms: error " << err
               << " rad, still lag " << tau << " s, P(still) " << still);
    CHECK(std::abs(glm::length(pred->pose.orientation) - 1.0) < 1e-12);
    CHECK(err <= w * (h_ms * 1e-3 + tau) * (h_ms <= 300 ? 1 + 1e-6 : 1.5) + 1e-12);
    // The still model ruled out (its probability below 1e-6): exact to 1e-8 of the turn.
    if (still < 1e-6) CHECK(err < 1e-9 + 1e-8 * w * h_ms * 1e-3);
  }
  if (speed >= 300) CHECK(still < 1e-6);
}

TEST_CASE("The IMM's mode probabilities go to constant velocity on a steady turn and to still at rest",
          "[tracking]") {
  const double speed = GENERATE(0.0, 300.0, 3000.0);
  const std::int64_t step_ns = GENERATE(std::int64_t{1'000'000}, std::int64_t{11'111'111});
  const ConstantTurn turn(speed, glm::normalize(Vec3(0.3, 1, -0.2)));
  ImmPredictor p(ImmConfig{});
  for (int i = 0; i < 500; ++i) p.observe(report_at(turn, TimePoint::from_ns(i * step_ns)));
  const auto mu = p.mode_probabilities();
  INFO(speed << " deg/s: P(still) " << mu[0] << ", P(CV) " << mu[1] << ", P(CA) " << mu[2]);
  CHECK_THAT(mu[0] + mu[1] + mu[2], WithinAbs(1.0, 1e-12));
  // Every residual 0: each mode's likelihood is N(0; 0, S_j), so the mode with the narrowest innovation
  // wins: still at rest (no rate uncertainty), constant velocity on a turn (narrower than the jerk model).
  if (speed == 0) {
    CHECK(mu[0] > 0.99);
  } else {
    CHECK(mu[1] > 0.9);
    CHECK(mu[0] < 1e-6);  // the still model's residual is the whole turn
    CHECK(angle_between(quat_from_rotation_vector(p.angular_velocity(ImmMode::constant_velocity)),
                        quat_from_rotation_vector(turn.pose_at(TimePoint::origin()).angular_velocity_rad_s)) <
          1e-9);
  }
}

TEST_CASE("The IMM stays finite and close to its regular errors on irregular and near-duplicate reports",
          "[tracking]") {
  const Sinusoid wave(20.0, 0.5, 0.0, glm::normalize(Vec3(0.1, 1, -0.2)));
  const auto rms20 = [&](int schedule) {
    ImmPredictor p(ImmConfig{});
    RandomStream jitter(7), noise(8);
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 20'000; ++i) {
      const TimePoint tick = TimePoint::from_ns(std::int64_t{i} * 1'000'000);
      std::vector<TimePoint> times{tick};
      if (schedule == 1) times[0] = tick + Duration::from_seconds(jitter.uniform(-0.3e-3, 0.3e-3));
      if (schedule == 2) times.push_back(tick + Duration::us(2));
      if (schedule == 3) times.push_back(tick + Duration::ns(1));
      for (const TimePoint t : times) {
        TrackerReport r = report_at(wave, t);
        const Vec3 v(noise.normal(), noise.normal(), noise.normal());
        r.pose.orientation = quat_from_rotation_vector(v * deg_to_rad(0.01)) * r.pose.orientation;
        p.observe(r);
      }
      const auto mu = p.mode_probabilities();
      REQUIRE(std::isfinite(mu[0] + mu[1] + mu[2]));
      if (i < 1000) continue;
      for (const double h_s : {0.02, 1.0}) {
        const auto far = p.predict(times.back() + Duration::from_seconds(h_s));
        REQUIRE(std::abs(glm::length(far->pose.orientation) - 1.0) < 1e-9);
      }
      const TimePoint target = times.back() + Duration::ms(20);
      sum += std::pow(
          angle_between(p.predict(target)->pose.orientation, wave.pose_at(target).pose.orientation), 2);
      ++n;
    }
    return std::sqrt(sum / n);
  };
  const double regular = rms20(0), jittered = rms20(1), pairs = rms20(2), ns_pairs = rms20(3);
  INFO("RMS at 20 ms regular " << rad_to_deg(regular) << " deg, jittered " << rad_to_deg(jittered)
                               << ", pairs 2 us apart " << rad_to_deg(pairs) << ", pairs 1 ns apart "
                               << rad_to_deg(ns_pairs));
  CHECK(jittered < 2 * regular);
  CHECK(pairs < 2 * regular);
  CHECK(ns_pairs < 2 * regular);
  CHECK(regular < deg_to_rad(0.5));  // 20 deg at 0.5 Hz moves 1.3 deg in 20 ms at its fastest
}

TEST_CASE("The IMM refuses a non-finite report and non-positive noises", "[tracking]") {
  ImmConfig c;
  c.switch_rate_per_s = 0;
  CHECK_THROWS_AS(ImmPredictor(c), std::invalid_argument);
  ImmPredictor p(ImmConfig{});
  TrackerReport r;
  r.pose.orientation = Quat(std::nan(""), 0, 0, 0);
  CHECK_THROWS_AS(p.observe(r), std::invalid_argument);
  CHECK_FALSE(p.predict(TimePoint::origin()).has_value());
}
