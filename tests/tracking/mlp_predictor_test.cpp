// The learned predictor (tracking/mlp_predictor.h): its network against a plain-loop reference over the
// committed weights (no Eigen), odd in the rates (a still head is held), its correction within the bound
// its weights give, and at the extremes (1e-6 to 6000 deg/s, horizons to 1 s, jittered and
// near-duplicate report times) no NaN and no divergence.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sim/core/random.h"
#include "tracking/mlp_predictor.h"
#include "tracking/mlp_predictor_weights.h"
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

// The network written out as loops over the weights (rad/s in, rad/s out).
Vec3 reference_rate(const std::vector<Vec3>& rates, double h) {
  const double u = 180.0 / kPi / mlp::kRateScale;
  std::vector<double> x;
  for (int copy = 0; copy < 2; ++copy)
    for (const Vec3& r : rates)
      for (int a = 0; a < 3; ++a)
        x.push_back(r[a] * u * (copy ? std::min(h, mlp::kFitHorizon) / mlp::kHorizonScale : 1.0));
  Vec3 out = rates[0];
  for (int j = 0; j < mlp::kHidden; ++j) {
    double s = 0;
    for (std::size_t i = 0; i < x.size(); ++i) s += mlp::kW1[j][i] * x[i];
    for (int a = 0; a < 3; ++a) out[a] += mlp::kW2[a][j] * std::tanh(s) / u;
  }
  return out;
}

// The most the correction can add to a rate: S·Σ_j |W2[a][j]| per axis (rad/s), as a length.
double correction_bound() {
  double sq = 0;
  for (int a = 0; a < 3; ++a) {
    double s = 0;
    for (int j = 0; j < mlp::kHidden; ++j) s += std::abs(mlp::kW2[a][j]);
    sq += s * s;
  }
  return std::sqrt(sq) * mlp::kRateScale * kPi / 180.0;
}
}  // namespace

TEST_CASE("The learned predictor's network equals a plain-loop reference over its weights, and is odd",
          "[tracking]") {
  RandomStream rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec3> rates;
    for (int i = 0; i < mlp::kRates; ++i)
      rates.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()) * deg_to_rad(rng.uniform(0, 300)));
    const double h = rng.uniform(0, 0.3);  // past the fitted horizons too
    const Vec3 got = MlpPredictor::mean_rate(rates.data(), h), want = reference_rate(rates, h);
    for (int a = 0; a < 3; ++a) CHECK_THAT(got[a], WithinAbs(want[a], 1e-12 * (1 + std::abs(want[a]))));
    std::vector<Vec3> negated;
    for (const Vec3& r : rates) negated.push_back(-r);
    const Vec3 back = MlpPredictor::mean_rate(negated.data(), h);
    for (int a = 0; a < 3; ++a) CHECK_THAT(back[a], WithinAbs(-got[a], 1e-12 * (1 + std::abs(got[a]))));
    CHECK(glm::length(got - rates[0]) <= correction_bound() * (1 + 1e-12));
  }
}

TEST_CASE("The learned predictor stays finite and within its bound at the extremes", "[tracking]") {
  SECTION("constant turns from 1e-6 to 6000 deg/s, horizons to 1 s: within the correction's bound of CV") {
    const double speed = GENERATE(1e-6, 1e-3, 1.0, 300.0, 6000.0);
    const ConstantTurn turn(speed, glm::normalize(Vec3(0.3, 1, -0.2)));
    MlpPredictor p;
    for (int i = 0; i < 100; ++i) p.observe(report_at(turn, TimePoint::from_ns(std::int64_t{i} * 1'000'000)));
    const TimePoint last = TimePoint::from_ns(99'000'000);
    for (const double h : {0.0, 0.005, 0.02, 0.05, 0.3, 1.0}) {
      const TimePoint target = last + Duration::from_seconds(h);
      const auto pred = p.predict(target);
      REQUIRE(pred.has_value());
      INFO(speed << " deg/s, h " << h << " s");
      CHECK(std::abs(glm::length(pred->pose.orientation) - 1.0) < 1e-12);
      const double bound = correction_bound() * h;
      if (bound < 1.0)  // under a radian: measurable as an angle
        CHECK(angle_between(pred->pose.orientation, turn.pose_at(target).pose.orientation) <= bound + 1e-9);
    }
  }
  SECTION("a still head (omega exactly zero, q and -q) is held at every horizon") {
    MlpPredictor p;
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
  SECTION("jittered times and pairs 2 us apart on a noisy sinusoid: within twice the regular error") {
    const Sinusoid wave(20.0, 0.5, 0.0, glm::normalize(Vec3(0.1, 1, -0.2)));
    const auto rms20 = [&](int schedule) {
      MlpPredictor p;
      RandomStream jitter(7), noise(8);
      double sum = 0;
      int n = 0;
      for (int i = 0; i < 1200; ++i) {  // 60 Hz for 20 s, as the training recordings
        const TimePoint tick = TimePoint::from_ns(std::int64_t{i} * 16'666'667);
        std::vector<TimePoint> times{tick};
        if (schedule == 1) times[0] = tick + Duration::from_seconds(jitter.uniform(-2e-3, 2e-3));
        if (schedule == 2) times.push_back(tick + Duration::us(2));
        for (const TimePoint t : times) {
          TrackerReport r = report_at(wave, t);
          const Vec3 v(noise.normal(), noise.normal(), noise.normal());
          r.pose.orientation = quat_from_rotation_vector(v * deg_to_rad(0.01)) * r.pose.orientation;
          p.observe(r);
        }
        if (i < 60) continue;
        const TimePoint target = times.back() + Duration::ms(20);
        const auto pred = p.predict(target);
        REQUIRE(std::isfinite(pred->pose.orientation.w));
        sum += std::pow(angle_between(pred->pose.orientation, wave.pose_at(target).pose.orientation), 2);
        ++n;
      }
      return std::sqrt(sum / n);
    };
    const double regular = rms20(0), jittered = rms20(1), pairs = rms20(2);
    INFO("RMS at 20 ms regular " << rad_to_deg(regular) << " deg, jittered " << rad_to_deg(jittered)
                                 << ", pairs " << rad_to_deg(pairs));
    CHECK(jittered < 2 * regular);
    CHECK(pairs < 2 * regular);
    CHECK(regular < deg_to_rad(0.5));  // 20 deg at 0.5 Hz moves 1.3 deg in 20 ms at its fastest
  }
}
