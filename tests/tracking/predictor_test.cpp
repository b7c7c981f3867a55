// Predictors against closed forms: constant velocity is exact on a constant turn about any axis,
// constant acceleration on a uniformly accelerating turn about a fixed axis, `none` at horizon 0; and
// the extremes (ω near zero, more than half a turn within a horizon, 6000 °/s, q and −q, duplicated
// and dropped reports, a noisy gyro, a million reports) give no NaN and no drift of the quaternion norm.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/core/random.h"
#include "tracking/adaptive_linear_predictor.h"
#include "tracking/extrapolating_predictor.h"
#include "tracking/ideal_tracker.h"
#include "tracking/imm_predictor.h"
#include "tracking/imu/fusion_tracker.h"
#include "tracking/kalman_predictor.h"
#include "tracking/mlp_predictor.h"
#include "tracking/predictor.h"
#include "tracking/predictor_limits.h"
#include "tracking/smoothing_predictors.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// A turn about a fixed axis with angle(t) = w0·t + a·t²/2 (rad).
class Accelerating final : public MotionSource {
 public:
  Accelerating(Vec3 axis, double w0, double a) : axis_(glm::normalize(axis)), w0_(w0), a_(a) {}
  PoseSample pose_at(TimePoint t) const override {
    const double s = t.seconds();
    PoseSample p;
    p.pose.orientation = quat_from_axis_angle(axis_, w0_ * s + 0.5 * a_ * s * s);
    p.angular_velocity_rad_s = axis_ * (w0_ + a_ * s);
    return p;
  }
  std::string describe() const override { return "accelerating"; }

 private:
  Vec3 axis_;
  double w0_, a_;
};

TrackerReport report_at(const MotionSource& m, TimePoint t, bool gyro) {
  TrackerReport r;
  r.sensor_time = r.arrival = t;
  const PoseSample s = m.pose_at(t);
  r.pose = s.pose;
  if (gyro) r.gyro_rad_s = glm::conjugate(s.pose.orientation) * s.angular_velocity_rad_s;  // body frame
  return r;
}
}  // namespace

TEST_CASE("Constant velocity is exact on a constant turn about any axis, from the gyro or the reports",
          "[tracking]") {
  const double speed = GENERATE(0.001, 100.0, 300.0, 6000.0);
  const Vec3 axis = GENERATE(Vec3(0, 1, 0), Vec3(1, 0, 0), glm::normalize(Vec3(0.3, -1, 0.7)));
  const RateSource source = GENERATE(RateSource::gyro, RateSource::reports);
  const ConstantTurn turn(speed, axis);
  ExtrapolatingConfig c;
  c.rate = source;
  ExtrapolatingPredictor p(c);
  const double rate_hz = 1000;
  for (int i = 0; i <= 10; ++i)
    p.observe(report_at(turn, TimePoint::from_seconds(i / rate_hz), source == RateSource::gyro));
  for (double h_ms : {0.0, 5.0, 20.0, 50.0, 100.0}) {
    const TimePoint target = TimePoint::from_seconds(10 / rate_hz + h_ms * 1e-3);
    const auto pred = p.predict(target);
    REQUIRE(pred.has_value());
    CHECK(angle_between(pred->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-9);
    CHECK_THAT(pred->horizon.millis(), WithinAbs(h_ms, 1e-6));
  }
}

TEST_CASE(
    "Constant acceleration is exact on a uniformly accelerating turn within half its span, then holds the "
    "rate",
    "[tracking]") {
  const double a = GENERATE(-50.0, 5.0, 40.0);  // rad/s²: the rate stays within 800 deg/s
  const RateSource source = GENERATE(RateSource::gyro, RateSource::reports);
  const Vec3 axis = glm::normalize(Vec3(0.2, 1, -0.4));
  const Accelerating motion(axis, 1.0, a);
  ExtrapolatingConfig c;
  c.model = ExtrapolationModel::constant_acceleration;
  c.rate = source;
  ExtrapolatingPredictor p(c);
  // Uneven spacing (the midpoint rule holds for any intervals) over more than the 100 ms span.
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) times.push_back(i * 1.1e-3 + (i % 3) * 0.2e-3);
  for (double t : times) p.observe(report_at(motion, TimePoint::from_seconds(t), source == RateSource::gyro));
  const double last = times.back();
  for (double h_ms : {1.0, 10.0, 30.0}) {
    const TimePoint target = TimePoint::from_seconds(last + h_ms * 1e-3);
    const auto pred = p.predict(target);
    REQUIRE(pred.has_value());
    CHECK(angle_between(pred->pose.orientation, motion.pose_at(target).pose.orientation) < 1e-8);
  }
  if (source == RateSource::gyro) {
    // From the gyro the span B runs from the newest reading at or before last - 100 ms; beyond B/2 the
    // rate reached is held: angle(last) + w·h + a·(B/2)·(h - B/4).
    double oldest = 0;
    for (double t : times)
      if (t <= last - 0.1 + 1e-12) oldest = t;
    const double carry = 0.5 * (last - oldest), h = 0.2, w = 1.0 + a * last;
    const double angle = 1.0 * last + 0.5 * a * last * last + w * h + a * carry * (h - 0.5 * carry);
    const auto pred = p.predict(TimePoint::from_seconds(last + h));
    CHECK(angle_between(pred->pose.orientation, quat_from_axis_angle(axis, angle)) < 1e-8);
  }
  // Constant velocity errs there by a·h²/2.
  ExtrapolatingConfig cv = c;
  cv.model = ExtrapolationModel::constant_velocity;
  ExtrapolatingPredictor v(cv);
  for (double t : times) v.observe(report_at(motion, TimePoint::from_seconds(t), source == RateSource::gyro));
  const TimePoint target = TimePoint::from_seconds(last + 0.030);
  const double err =
      angle_between(v.predict(target)->pose.orientation, motion.pose_at(target).pose.orientation);
  if (source == RateSource::gyro)
    CHECK_THAT(err, WithinRel(std::abs(a) * 0.03 * 0.03 / 2, 1e-6));
  else
    CHECK(err > std::abs(a) * 0.03 * 0.03 / 2 * 0.9);
}

TEST_CASE(
    "A bounded turn is the constant-acceleration one within the limits and holds the rate it reaches beyond",
    "[tracking]") {
  const Vec3 w(0.3, -1.0, 0.2), x(1, 0, 0);
  // Within every limit: w·h + a·h²/2.
  const Vec3 a(20, 5, -10);
  for (double h : {0.001, 0.02, 0.05}) {
    const Vec3 d = bounded_turn(w, a, h, 0.05) - (w * h + a * (0.5 * h * h));
    CHECK(glm::length(d) < 1e-15);
  }
  // Carried for 30 ms, then its rate held: w·h + a·c·(h − c/2).
  const Vec3 d = bounded_turn(w, a, 1.0, 0.03) - (w * 1.0 + a * (0.03 * (1.0 - 0.015)));
  CHECK(glm::length(d) < 1e-14);
  // No longer than kAccelerationSpan, whatever the caller allows.
  CHECK(glm::length(bounded_turn(w, a, 1.0, 10.0) - (w + a * (0.1 * (1.0 - 0.05)))) < 1e-14);
  // From rest at 5000 rad/s²: the acceleration is at most 1000 rad/s², and stops adding speed at 800 deg/s,
  // reached after 0.8π/180 / 1000 s, then held: the turn in 1 s is 800 deg less half that time's worth.
  const double t_limit = deg_to_rad(800.0) / 1000.0;
  const Vec3 fast = bounded_turn(Vec3(0), x * 5000.0, 1.0, 0.1);
  CHECK_THAT(fast.x, WithinRel(deg_to_rad(800.0) * (1.0 - 0.5 * t_limit), 1e-12));
  // A head already faster than the limit keeps its rate; the acceleration cannot add to it.
  const Vec3 over = x * deg_to_rad(1000.0);
  CHECK(glm::length(bounded_turn(over, x * 100.0, 0.5, 0.1) - over * 0.5) < 1e-12);
  // Slowing down is allowed: the rate falls by a·c.
  CHECK_THAT(bounded_turn(over, x * -100.0, 0.5, 0.1).x,
             WithinRel(over.x * 0.5 - 100.0 * 0.1 * (0.5 - 0.05), 1e-12));
}

TEST_CASE("None holds the newest report, exact at horizon 0, and predicts nothing before a report",
          "[tracking]") {
  const ConstantTurn turn(200.0);
  HoldPredictor none;
  CHECK_FALSE(none.predict(TimePoint::from_seconds(1)).has_value());
  none.observe(report_at(turn, TimePoint::from_seconds(1), false));
  const auto p = none.predict(TimePoint::from_seconds(1));
  REQUIRE(p.has_value());
  CHECK(p->quality == PoseQuality::exact);
  CHECK(angle_between(p->pose.orientation, turn.pose_at(TimePoint::from_seconds(1)).pose.orientation) <
        1e-15);
  CHECK(none.predict(TimePoint::from_seconds(1.05))->horizon == Duration::zero());
}

TEST_CASE("Dampened and speed-adaptive horizons predict exactly for the horizon they chose", "[tracking]") {
  const double speed = GENERATE(10.0, 100.0, 400.0);
  const ConstantTurn turn(speed);
  ExtrapolatingConfig c;
  c.dampening = 0.6;
  c.adaptive_speed_rad_s = deg_to_rad(200.0);
  c.rate = RateSource::reports;
  ExtrapolatingPredictor p(c);
  for (int i = 0; i < 3; ++i) p.observe(report_at(turn, TimePoint::from_seconds(i * 1e-3), false));
  const TimePoint target = TimePoint::from_seconds(0.002 + 0.040);
  const auto pred = p.predict(target);
  const double expect_h = 0.040 * 0.6 * std::min(1.0, speed / 200.0);
  CHECK_THAT(pred->horizon.seconds(), WithinAbs(expect_h, 1e-9));
  const TimePoint chosen = TimePoint::from_seconds(0.002) + pred->horizon;
  CHECK(angle_between(pred->pose.orientation, turn.pose_at(chosen).pose.orientation) < 1e-9);
}

TEST_CASE("Predictors stay finite at the extremes: no rotation, long horizons, q and -q, bad reports",
          "[tracking]") {
  const auto model =
      GENERATE(ExtrapolationModel::constant_velocity, ExtrapolationModel::constant_acceleration);
  ExtrapolatingConfig c;
  c.model = model;
  c.rate = RateSource::reports;
  SECTION("a still head: omega exactly zero") {
    ExtrapolatingPredictor p(c);
    const Quat q = quat_from_axis_angle({0, 1, 0}, 0.3);
    for (int i = 0; i < 3; ++i) {
      TrackerReport r;
      r.sensor_time = TimePoint::from_seconds(i * 1e-3);
      r.pose.orientation = i % 2 ? -q : q;  // the same rotation, other hemisphere
      p.observe(r);
    }
    const auto pred = p.predict(TimePoint::from_seconds(1.0));
    CHECK(angle_between(pred->pose.orientation, q) < 1e-12);
  }
  SECTION("more than half a turn within the horizon, and a horizon of one second") {
    const ConstantTurn fast(6000.0);  // 6000 deg/s: 6 deg per 1 ms report, 6000 deg in a second
    ExtrapolatingPredictor p(c);
    for (int i = 0; i < 3; ++i) p.observe(report_at(fast, TimePoint::from_seconds(i * 1e-3), false));
    const TimePoint target = TimePoint::from_seconds(0.002 + 1.0);
    const auto pred = p.predict(target);
    REQUIRE(pred.has_value());
    CHECK(std::abs(glm::length(pred->pose.orientation) - 1.0) < 1e-12);
    CHECK(angle_between(pred->pose.orientation, fast.pose_at(target).pose.orientation) < 1e-6);
  }
  SECTION("duplicated and out-of-order reports are ignored; a NaN report is an error") {
    const ConstantTurn turn(90.0);
    ExtrapolatingPredictor p(c);
    for (double t : {0.001, 0.002, 0.002, 0.0015, 0.003})
      p.observe(report_at(turn, TimePoint::from_seconds(t), false));
    const TimePoint target = TimePoint::from_seconds(0.013);
    CHECK(angle_between(p.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-9);
    TrackerReport bad = report_at(turn, TimePoint::from_seconds(0.004), false);
    bad.pose.orientation.x = std::nan("");
    CHECK_THROWS_AS(p.observe(bad), std::invalid_argument);
  }
}

TEST_CASE("A saturated gyro is not trusted: auto falls back to the reports", "[tracking]") {
  const ConstantTurn turn(3000.0);
  ExtrapolatingPredictor p({});
  for (int i = 0; i < 3; ++i) {
    TrackerReport r = report_at(turn, TimePoint::from_seconds(i * 1e-3), true);
    *r.gyro_rad_s *= 0.5;  // clipped
    r.gyro_saturated = true;
    p.observe(r);
  }
  const TimePoint target = TimePoint::from_seconds(0.022);
  CHECK(angle_between(p.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-9);
}

TEST_CASE("Double exponential smoothing converges to exact on a constant turn within its settling time",
          "[tracking]") {
  const double alpha = GENERATE(0.3, 0.6, 0.9);
  const ConstantTurn turn(150.0, glm::normalize(Vec3(0.4, 1, 0.2)));
  DoubleExponentialPredictor p(alpha);
  const int n = p.settling_reports() * 3 + 10;
  for (int i = 0; i <= n; ++i) p.observe(report_at(turn, TimePoint::from_seconds(i * 1e-3), false));
  const TimePoint last = TimePoint::from_seconds(n * 1e-3);
  for (double h_ms : {0.0, 10.0, 50.0}) {
    const TimePoint target = last + Duration::from_seconds(h_ms * 1e-3);
    CHECK(angle_between(p.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-6);
  }
  // Before settling it is not exact: the first reports' transient.
  DoubleExponentialPredictor early(alpha);
  for (int i = 0; i <= 2; ++i) early.observe(report_at(turn, TimePoint::from_seconds(i * 1e-3), false));
  const TimePoint target = TimePoint::from_seconds(0.002 + 0.05);
  CHECK(angle_between(early.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) > 1e-4);
}

TEST_CASE(
    "The alpha-beta-gamma tracker converges to exact on a uniformly accelerating turn, within its memory",
    "[tracking]") {
  const double theta = GENERATE(0.5, 0.8);
  const Vec3 axis = glm::normalize(Vec3(0, 1, 0.3));
  const Accelerating motion(axis, 0.5, 20.0);
  AlphaBetaGammaPredictor p(theta);
  const int n = p.settling_reports() * 2 + 10;
  for (int i = 0; i <= n; ++i) p.observe(report_at(motion, TimePoint::from_seconds(i * 1e-3), false));
  const double last = n * 1e-3, w = 0.5 + 20.0 * last;
  // The acceleration is carried over the filter's memory, 1 ms / (1 - theta), then the rate reached held.
  const double memory = 1e-3 / (1 - theta);
  for (double h_ms : {0.0, 1.0, 10.0, 30.0}) {
    const double h = h_ms * 1e-3, c = std::min(h, memory);
    const double angle = 0.5 * last + 10.0 * last * last + w * h + 20.0 * c * (h - 0.5 * c);
    INFO("theta " << theta << ", h " << h_ms << " ms, after " << n << " reports");
    const auto pred = p.predict(TimePoint::from_seconds(last + h));
    CHECK(angle_between(pred->pose.orientation, quat_from_axis_angle(axis, angle)) < 1e-5);
  }
}

// The alpha-beta-gamma tracker's errors (rad) at 0 and 20 ms on a 20 deg, 0.5 Hz sinusoid with 0.01 deg
// of report noise over 40 s, reports 1 ms apart: regular, jittered by U(-0.3, 0.3) ms, or in pairs 2 us
// apart (a recording that logs a pose twice); scored at each 1 ms step after the first second.
namespace {
enum class Schedule { regular, jittered, pairs };
struct AbgErrors {
  double rms0 = 0, rms20 = 0, worst20 = 0;
};
AbgErrors abg_errors(double theta, Schedule schedule) {
  const Sinusoid motion(20.0, 0.5, 0.0, glm::normalize(Vec3(0.1, 1, -0.2)));
  const double sigma = deg_to_rad(0.01);
  mtp::RandomStream rng(7), noise(8);
  AlphaBetaGammaPredictor p(theta);
  AbgErrors e;
  int n = 0;
  for (int i = 0; i < 40'000; ++i) {
    const TimePoint tick = TimePoint::from_ns(std::int64_t{i} * 1'000'000);
    std::vector<TimePoint> times{tick};
    if (schedule == Schedule::jittered)
      times[0] = tick + Duration::from_seconds(rng.uniform(-0.3e-3, 0.3e-3));
    if (schedule == Schedule::pairs) times.push_back(tick + Duration::us(2));
    for (const TimePoint t : times) {
      TrackerReport r = report_at(motion, t, false);
      const Vec3 v(noise.normal(), noise.normal(), noise.normal());
      r.pose.orientation = quat_from_rotation_vector(v * sigma) * r.pose.orientation;
      p.observe(r);
    }
    if (i < 1000) continue;  // settled
    const auto at = [&](double h_ms) {
      const TimePoint target = times.back() + Duration::from_seconds(h_ms * 1e-3);
      return angle_between(p.predict(target)->pose.orientation, motion.pose_at(target).pose.orientation);
    };
    const double e0 = at(0), e20 = at(20);
    e.rms0 += e0 * e0;
    e.rms20 += e20 * e20;
    e.worst20 = std::max(e.worst20, e20);
    ++n;
  }
  e.rms0 = std::sqrt(e.rms0 / n);
  e.rms20 = std::sqrt(e.rms20 / n);
  return e;
}
}  // namespace

TEST_CASE("The alpha-beta-gamma tracker stays close to the truth on jittered and near-duplicate report times",
          "[tracking]") {
  const double theta = GENERATE(0.5, 0.8, 0.95);
  const Schedule schedule = GENERATE(Schedule::jittered, Schedule::pairs);
  const AbgErrors regular = abg_errors(theta, Schedule::regular);
  const AbgErrors e = abg_errors(theta, schedule);
  INFO("theta " << theta << (schedule == Schedule::pairs ? ", pairs 2 us apart" : ", jittered")
                << ": RMS at 0 ms " << rad_to_deg(e.rms0) << " deg (regular " << rad_to_deg(regular.rms0)
                << "), at 20 ms " << rad_to_deg(e.rms20) << " deg (regular " << rad_to_deg(regular.rms20)
                << "), worst at 20 ms " << rad_to_deg(e.worst20) << " deg (regular "
                << rad_to_deg(regular.worst20) << ")");
  // As close as on regular times: a pair is two looks at one pose, a jittered time still a look at the truth.
  CHECK(e.rms0 < 1.5 * regular.rms0);
  CHECK(e.rms20 < 1.5 * regular.rms20);
  CHECK(e.worst20 < 2 * regular.worst20);
  // And within one report's noise at 0 ms (0.01 deg on each of three axes): the filter does no worse.
  CHECK(e.rms0 < std::sqrt(3.0) * deg_to_rad(0.01));
}

TEST_CASE("The Kalman filter converges to exact on a constant turn within its stated settling time",
          "[tracking]") {
  const bool gyro = GENERATE(false, true);
  const ConstantTurn turn(120.0, glm::normalize(Vec3(-0.3, 1, 0.5)));
  KalmanConfig c;
  KalmanPredictor p(c);
  const int n = p.settling_reports(Duration::ms(1)) * 3;
  INFO("settling in " << n / 3 << " reports, gyro " << gyro);
  for (int i = 0; i <= n; ++i) p.observe(report_at(turn, TimePoint::from_seconds(i * 1e-3), gyro));
  CHECK_THAT(glm::length(p.angular_velocity()), WithinRel(deg_to_rad(120.0), 1e-6));
  const TimePoint last = TimePoint::from_seconds(n * 1e-3);
  for (double h_ms : {0.0, 20.0, 50.0}) {
    const TimePoint target = last + Duration::from_seconds(h_ms * 1e-3);
    CHECK(angle_between(p.predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-6);
  }
}

TEST_CASE("On noisy reports the Kalman filter predicts far better than differencing consecutive reports",
          "[tracking]") {
  const ConstantTurn turn(100.0);
  mtp::RandomStream rng(11);
  const double sigma = deg_to_rad(0.05);  // orientation noise per report
  KalmanConfig kc;
  kc.orientation_noise_rad = sigma;
  kc.accel_noise_rad_s2 = 0.5;  // a steady head: little angular acceleration expected
  KalmanPredictor kalman(kc);
  ExtrapolatingConfig ec;
  ec.rate = RateSource::reports;
  ExtrapolatingPredictor cv(ec);
  double sum_k = 0, sum_cv = 0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    TrackerReport r = report_at(turn, TimePoint::from_seconds(i * 1e-3), false);
    r.pose.orientation = quat_from_rotation_vector(Vec3(rng.normal(), rng.normal(), rng.normal()) * sigma) *
                         r.pose.orientation;
    kalman.observe(r);
    cv.observe(r);
    if (i < 1000) continue;  // settled
    const TimePoint target = r.sensor_time + Duration::ms(20);
    const Quat truth = turn.pose_at(target).pose.orientation;
    sum_k += std::pow(angle_between(kalman.predict(target)->pose.orientation, truth), 2);
    sum_cv += std::pow(angle_between(cv.predict(target)->pose.orientation, truth), 2);
    ++n;
  }
  const double rms_k = std::sqrt(sum_k / n), rms_cv = std::sqrt(sum_cv / n);
  INFO("RMS at 20 ms: Kalman " << rad_to_deg(rms_k) << " deg, constant velocity " << rad_to_deg(rms_cv)
                               << " deg");
  CHECK(rms_k * 5 < rms_cv);
  CHECK(rms_k < 2 * sigma);  // no worse than the noise of a single report, twice over
}

TEST_CASE(
    "With a noisy gyro, constant velocity errs by the noise times the horizon and the Kalman filter by less",
    "[tracking]") {
  const ConstantTurn turn(100.0, glm::normalize(Vec3(0.2, 1, -0.1)));
  mtp::RandomStream rng(5);
  const double sigma_g = deg_to_rad(2.0);  // white gyro noise per reading, each axis
  const Duration h = Duration::ms(20);
  ExtrapolatingConfig ec;
  ec.rate = RateSource::gyro;
  ExtrapolatingPredictor cv(ec);
  KalmanConfig kc;
  kc.gyro_noise_rad_s = sigma_g;
  kc.orientation_noise_rad = deg_to_rad(0.01);
  kc.accel_noise_rad_s2 = 0.5;  // a steady turn
  KalmanPredictor kalman(kc);
  double sum_cv = 0, sum_k = 0;
  int n = 0;
  for (int i = 0; i < 4000; ++i) {
    TrackerReport r = report_at(turn, TimePoint::from_seconds(i * 1e-3), true);
    *r.gyro_rad_s += Vec3(rng.normal(), rng.normal(), rng.normal()) * sigma_g;
    cv.observe(r);
    kalman.observe(r);
    if (i < 1000) continue;
    const TimePoint target = r.sensor_time + h;
    const Quat truth = turn.pose_at(target).pose.orientation;
    const auto p_cv = cv.predict(target), p_k = kalman.predict(target);
    REQUIRE(std::isfinite(p_cv->pose.orientation.w));
    REQUIRE(std::isfinite(p_k->pose.orientation.w));
    sum_cv += std::pow(angle_between(p_cv->pose.orientation, truth), 2);
    sum_k += std::pow(angle_between(p_k->pose.orientation, truth), 2);
    ++n;
  }
  const double rms_cv = std::sqrt(sum_cv / n), rms_k = std::sqrt(sum_k / n);
  // Holding one noisy reading for h turns its error n·h: RMS σ_g·√3·h over three axes.
  const double expect_cv = sigma_g * std::sqrt(3.0) * h.seconds();
  INFO("RMS at 20 ms: constant velocity " << rad_to_deg(rms_cv) << " deg (closed form "
                                          << rad_to_deg(expect_cv) << "), Kalman " << rad_to_deg(rms_k)
                                          << " deg");
  CHECK_THAT(rms_cv, WithinRel(expect_cv, 0.05));
  CHECK(rms_k * 1.5 < rms_cv);  // fusing orientation with the gyro averages the noise down
}

TEST_CASE("Over a million reports the predictors' quaternions stay unit and constant velocity stays exact",
          "[tracking]") {
  // 1e6 reports at 1 kHz: 17 minutes of a 300 deg/s turn, 5000 turns, integrated report by report.
  const ConstantTurn turn(300.0, glm::normalize(Vec3(0.3, 1, 0.1)));
  const int which = GENERATE(0, 1, 2, 3, 4);
  std::unique_ptr<Predictor> p;
  ExtrapolatingConfig ec;
  switch (which) {
    case 0:
      p = std::make_unique<ExtrapolatingPredictor>(ec);
      break;
    case 1:
      ec.model = ExtrapolationModel::constant_acceleration;
      ec.rate = RateSource::reports;
      p = std::make_unique<ExtrapolatingPredictor>(ec);
      break;
    case 2:
      p = std::make_unique<DoubleExponentialPredictor>(0.5);
      break;
    case 3:
      p = std::make_unique<AlphaBetaGammaPredictor>(0.6);
      break;
    default:
      p = std::make_unique<KalmanPredictor>(KalmanConfig{});
      break;
  }
  INFO(p->describe());
  constexpr int kReports = 1'000'000;
  double worst_norm = 0;
  for (int i = 0; i < kReports; ++i) {
    p->observe(report_at(turn, TimePoint::from_ns(std::int64_t{i} * 1'000'000), which != 1));
    if (i % 997 == 0) {
      const auto pred = p->predict(TimePoint::from_ns(std::int64_t{i} * 1'000'000 + 30'000'000));
      REQUIRE(pred.has_value());
      worst_norm = std::max(worst_norm, std::abs(glm::length(pred->pose.orientation) - 1.0));
    }
  }
  CHECK(worst_norm < 1e-12);
  const TimePoint target = TimePoint::from_ns(std::int64_t{kReports - 1} * 1'000'000 + 50'000'000);
  CHECK(angle_between(p->predict(target)->pose.orientation, turn.pose_at(target).pose.orientation) < 1e-6);
}

namespace {
// Hands every report to each observer.
struct Fanout final : ReportObserver {
  std::vector<ReportObserver*> to;
  void observe(const TrackerReport& r) override {
    for (ReportObserver* o : to) o->observe(r);
  }
};
std::unique_ptr<Predictor> predictor_of_kind(int kind) {
  ExtrapolatingConfig c;
  switch (kind) {
    case 0:
      return std::make_unique<HoldPredictor>();
    case 1:
      c.rate = RateSource::gyro;
      break;
    case 2:
      c.rate = RateSource::reports;
      break;
    case 3:
      c.model = ExtrapolationModel::constant_acceleration;
      c.rate = RateSource::gyro;
      break;
    case 4:
      c.model = ExtrapolationModel::constant_acceleration;
      c.rate = RateSource::reports;
      break;
    case 5:
      return std::make_unique<DoubleExponentialPredictor>(0.2);
    case 6:
      return std::make_unique<AlphaBetaGammaPredictor>(0.8);
    case 7:
      return std::make_unique<KalmanPredictor>(KalmanConfig{});
    case 8:
      return std::make_unique<AdaptiveLinearPredictor>(AdaptiveLinearConfig{});
    case 10:
      return std::make_unique<ImmPredictor>(ImmConfig{});
    default:
      return std::make_unique<MlpPredictor>();
  }
  return std::make_unique<ExtrapolatingPredictor>(c);
}
}  // namespace

// A still head through the 1 kHz IMU model (its default noise, the timestamps exact or jittered by
// 0.3 ms) and the fusion filter, predicted at 90 Hz frames for 20 s. Its noise over a horizon h: the held
// report's error plus the gyro's white noise (σ·√rate per axis, three axes) carried over h, as constant
// velocity from one gyro reading does; every predictor, at every horizon up to max_horizon (1 s), stays
// within twice that.
TEST_CASE(
    "A still head seen through the IMU is predicted within its noise at every horizon up to max_horizon_ms",
    "[tracking]") {
  const int kind = GENERATE(range(0, 11));
  const double jitter_ms = GENERATE(0.0, 0.3);
  const ConstantTurn still(0.0);
  ImuModelConfig imu;
  imu.jitter = Duration::from_ms(jitter_ms);
  FusionTracker tracker(still, imu, FusionConfig{}, 3, TimePoint::origin());
  const std::unique_ptr<Predictor> p = predictor_of_kind(kind);
  HoldPredictor hold;
  Fanout fan;
  fan.to = {p.get(), &hold};
  const std::vector<double> horizons_ms{5, 20, 100, 300, 1000};
  std::vector<double> sum(horizons_ms.size()), sum_hold(horizons_ms.size());
  int n = 0;
  for (int frame = 0; frame < 20 * 90; ++frame) {
    const TimePoint t = TimePoint::from_seconds(frame / 90.0);
    tracker.deliver(t, fan);
    if (t < TimePoint::from_seconds(2)) continue;
    for (std::size_t i = 0; i < horizons_ms.size(); ++i) {
      const TimePoint target = t + Duration::from_ms(horizons_ms[i]);
      const Quat truth = still.pose_at(target).pose.orientation;
      sum[i] += std::pow(angle_between(p->predict(target)->pose.orientation, truth), 2);
      sum_hold[i] += std::pow(angle_between(hold.predict(target)->pose.orientation, truth), 2);
    }
    ++n;
  }
  const double sigma_rate = deg_to_rad(imu.gyro_noise_deg_s_rt_hz) * std::sqrt(imu.rate_hz);
  for (std::size_t i = 0; i < horizons_ms.size(); ++i) {
    const double rms = std::sqrt(sum[i] / n), rms_hold = std::sqrt(sum_hold[i] / n);
    const double noise = rms_hold + std::sqrt(3.0) * sigma_rate * horizons_ms[i] * 1e-3;
    INFO(p->describe() << ", jitter " << jitter_ms << " ms, h " << horizons_ms[i] << " ms: RMS "
                       << rad_to_deg(rms) << " deg, holding " << rad_to_deg(rms_hold) << " deg, noise "
                       << rad_to_deg(noise) << " deg");
    CHECK(rms <= 2 * noise);
  }
}
