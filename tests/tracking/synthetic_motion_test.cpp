// Synthetic motions against their closed forms: the minimum-jerk peak speed 1.875·A/T, rates against
// finite differences of the orientation, RMS angles and band limits, and seeding.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tracking/angle_addition.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// World-frame angular velocity from the orientation alone (central difference), rad/s.
Vec3 numeric_rate(const MotionSource& m, TimePoint t, Duration h = Duration::us(10)) {
  const Quat a = m.pose_at(t - h).pose.orientation, b = m.pose_at(t + h).pose.orientation;
  return rotation_vector(b * glm::conjugate(a)) / (2 * h.seconds());
}

}  // namespace

TEST_CASE("Minimum-jerk turns peak at 1.875 amplitude / duration, the configured speed", "[tracking]") {
  const double peak = GENERATE(300.0, 600.0, 1000.0, 3000.0);
  const double amp = GENERATE(10.0, 60.0, 120.0);
  MinJerkConfig c;
  c.amplitude_deg = amp;
  c.peak_speed_deg_s = peak;
  c.t0 = TimePoint::from_ns(1'700'000'000'000'000'000);  // far from zero
  const MinJerkTurns m(c);
  const double T = m.turn_duration_s(3);
  CHECK_THAT(T, WithinRel(1.875 * amp / peak, 1e-12));
  // Sweep turn 3 finely: the largest speed is at its middle and equals the configured peak.
  double best = 0, best_u = 0;
  for (int i = 0; i <= 2000; ++i) {
    const TimePoint t = m.turn_start(3) + Duration::from_seconds(T * i / 2000.0);
    const double s = rad_to_deg(glm::length(m.pose_at(t).angular_velocity_rad_s));
    if (s > best) best = s, best_u = i / 2000.0;
  }
  CAPTURE(peak, amp);
  CHECK_THAT(best, WithinRel(peak, 1e-9));
  CHECK_THAT(best_u, WithinAbs(0.5, 1e-9));
  // The analytic rate is the derivative of the orientation.
  const TimePoint q = m.turn_start(3) + Duration::from_seconds(0.3 * T);
  const Vec3 num =
      numeric_rate(m, q, Duration::ns(std::max<std::int64_t>(100, static_cast<std::int64_t>(T * 1e5))));
  CHECK_THAT(glm::length(num - m.pose_at(q).angular_velocity_rad_s), WithinAbs(0, 1e-4 * deg_to_rad(peak)));
  // The turn spans the amplitude, starting and ending at rest, and dwells at its target.
  const double start = rotation_angle(glm::conjugate(m.pose_at(m.turn_start(3)).pose.orientation) *
                                      m.pose_at(m.turn_start(4)).pose.orientation);
  CHECK_THAT(rad_to_deg(start), WithinAbs(amp, 1e-9));
  CHECK(glm::length(m.pose_at(m.turn_start(3) + Duration::from_seconds(T)).angular_velocity_rad_s) < 1e-9);
  CHECK(glm::length(m.pose_at(m.turn_start(4) - Duration::ms(1)).angular_velocity_rad_s) == 0.0);
}

TEST_CASE("Random minimum-jerk targets are seeded, bounded and each turn keeps the peak speed",
          "[tracking]") {
  MinJerkConfig c;
  c.amplitude_deg = 90;
  c.peak_speed_deg_s = 400;
  c.random_targets = true;
  c.seed = 42;
  const MinJerkTurns a(c), b(c);
  c.seed = 43;
  const MinJerkTurns other(c);
  int differ = 0;
  for (std::int64_t k = -5; k < 50; ++k) {
    CHECK(a.target_deg(k) == b.target_deg(k));
    differ += a.target_deg(k) != other.target_deg(k);
    CHECK(std::abs(a.target_deg(k)) <= 45);
    const double T = a.turn_duration_s(k);
    const double mid = rad_to_deg(
        glm::length(a.pose_at(a.turn_start(k) + Duration::from_seconds(T / 2)).angular_velocity_rad_s));
    CHECK_THAT(mid, WithinRel(400.0, 1e-6));
  }
  CHECK(differ == 55);
}

TEST_CASE("Band-limited random motion has the asked RMS, stays in its band and is seeded", "[tracking]") {
  BandLimitedConfig c;
  c.yaw_rms_deg = 20;
  c.pitch_rms_deg = 10;
  c.roll_rms_deg = 2;
  c.min_frequency_hz = 0.1;
  c.max_frequency_hz = 1.5;
  c.components = 24;
  c.seed = 9;
  const SineSumMotion m = band_limited_motion(c);
  // RMS over 2000 s (many beat periods) of each axis' angle.
  double ss[3] = {0, 0, 0};
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      ss[k] += std::pow(rad_to_deg(m.angle(k, TimePoint::from_seconds(i * 0.01))), 2) / n;
  CHECK_THAT(std::sqrt(ss[0]), WithinRel(20.0, 0.05));
  CHECK_THAT(std::sqrt(ss[1]), WithinRel(10.0, 0.05));
  CHECK_THAT(std::sqrt(ss[2]), WithinRel(2.0, 0.05));
  for (int k = 0; k < 3; ++k)
    for (const SineComponent& s : m.components(k)) {
      CHECK(s.omega_rad_s >= 2 * kPi * 0.1);
      CHECK(s.omega_rad_s <= 2 * kPi * 1.5);
    }
  // The reported angular velocity is the orientation's derivative, and within the band's bound.
  for (double ts : {0.3, 17.0, 401.7}) {
    const TimePoint t = TimePoint::from_seconds(ts);
    const PoseSample p = m.pose_at(t);
    CHECK_THAT(glm::length(numeric_rate(m, t) - p.angular_velocity_rad_s), WithinAbs(0, 1e-6));
    CHECK(glm::length(p.angular_velocity_rad_s) <= m.max_rate(0) + m.max_rate(1) + m.max_rate(2));
  }
  const SineSumMotion same = band_limited_motion(c);
  c.seed = 10;
  const SineSumMotion other = band_limited_motion(c);
  const TimePoint t = TimePoint::from_seconds(3.3);
  CHECK(angle_between(same.pose_at(t).pose.orientation, m.pose_at(t).pose.orientation) == 0.0);
  CHECK(angle_between(other.pose_at(t).pose.orientation, m.pose_at(t).pose.orientation) > 1e-3);
}

TEST_CASE("Standing still with tremor: small angles, speed dominated by the 8-12 Hz tremor", "[tracking]") {
  TremorConfig c;  // defaults: sway 0.3 deg RMS below 0.5 Hz, tremor 0.05 deg RMS at 8-12 Hz
  const SineSumMotion m = standing_tremor(c);
  // Closed forms: the angle RMS is √(sway² + tremor²) per axis; the rate RMS is √(Σ (a ω)² / 2).
  double want_rate = 0;
  for (const SineComponent& s : m.components(0))
    want_rate += std::pow(s.amplitude_rad * s.omega_rad_s, 2) / 2;
  want_rate = std::sqrt(want_rate);
  double tremor_rate = 0;  // the tremor band's share
  for (const SineComponent& s : m.components(0))
    if (s.omega_rad_s > 2 * kPi * 7.9) tremor_rate += std::pow(s.amplitude_rad * s.omega_rad_s, 2) / 2;
  CHECK(std::sqrt(tremor_rate) > 0.9 * want_rate);
  double sa = 0, worst = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const TimePoint t = TimePoint::from_seconds(i * 0.001 + 0.0003);
    const double a = m.angle(0, t);
    sa += a * a / n;
    const PoseSample p = m.pose_at(t);
    worst = std::max(worst, rad_to_deg(rotation_angle(p.pose.orientation)));
  }
  CHECK_THAT(rad_to_deg(std::sqrt(sa)), WithinRel(std::hypot(0.3, 0.05), 0.08));
  CHECK(worst < 3.0);  // standing still: a few tenths of a degree per axis, never a turn
}

TEST_CASE("A constant turn's batched poses match its poses one at a time to a few ulps", "[tracking]") {
  const double speed = GENERATE(1.0, 100.0, 300.0, -250.0, 5000.0);
  const double hours = GENERATE(0.0, 1.0, 24.0);
  const ConstantTurn turn(speed, glm::normalize(Vec3(0.2, 1.0, -0.3)));
  // The photon times of a refresh's measured lines (11 ms apart at most), and a batch spanning more
  // than the small-angle range (the direct path).
  const TimePoint t0 =
      TimePoint::origin() + Duration::ns(static_cast<std::int64_t>(hours * 3.6e12)) + Duration::ns(777);
  for (std::int64_t spread_ns : {std::int64_t{11'000'000}, std::int64_t{2'000'000'000}}) {
    std::vector<TimePoint> t;
    for (int i = 0; i < 33; ++i) t.push_back(t0 + Duration::ns(spread_ns * ((i * 17) % 33) / 33));
    std::vector<Pose> out(t.size());
    turn.poses_at(t, out);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Quat a = out[i].orientation, b = turn.pose_at(t[i]).pose.orientation;
      INFO(speed << " deg/s at " << hours << " h, spread " << spread_ns << " ns, sample " << i);
      // The angle itself is rounded to an ulp of ω·t (about 1e-12 rad after a day at 300 deg/s).
      const double tol = 4e-16 * (1.0 + std::abs(deg_to_rad(speed)) * (t[i] - TimePoint::origin()).seconds());
      CHECK_THAT(a.w, WithinAbs(b.w, tol));
      CHECK_THAT(a.x, WithinAbs(b.x, tol));
      CHECK_THAT(a.y, WithinAbs(b.y, tol));
      CHECK_THAT(a.z, WithinAbs(b.z, tol));
      CHECK(out[i].position == Vec3(0, 0, 0));
    }
  }
}

TEST_CASE("Angle addition in SIMD lanes gives the scalar loop's sines and cosines bit for bit",
          "[tracking]") {
  const int terms = GENERATE(tracking::detail::kTinyTerms, tracking::detail::kSmallTerms);
  const std::size_t n = GENERATE(as<std::size_t>{}, 1, 7, 8, 9, 33, 64);
  // Half speeds up to 5000 deg/s, times up to the series' range either way from the first.
  const double half_speed = GENERATE(0.5 * deg_to_rad(100.0), -0.5 * deg_to_rad(5000.0));
  const double range =
      terms == tracking::detail::kTinyTerms ? tracking::detail::kTinyAngle : tracking::detail::kSmallAngle;
  std::vector<std::int64_t> dt(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double frac = (static_cast<double>((i * 37) % 101) - 50.0) / 50.0;  // in [-1, 1]
    dt[i] = static_cast<std::int64_t>(frac * range / std::abs(half_speed) * 1e9);
  }
  const double h0 = 1234.5678;
  std::vector<double> sh(n), ch(n), sh_ref(n), ch_ref(n);
  tracking::detail::add_half_angles(terms, dt.data(), n, half_speed, std::sin(h0), std::cos(h0), sh.data(),
                                    ch.data());
  tracking::detail::add_half_angles_scalar(terms, dt.data(), n, half_speed, std::sin(h0), std::cos(h0),
                                           sh_ref.data(), ch_ref.data());
  for (std::size_t i = 0; i < n; ++i) {
    INFO("time " << i << " of " << n << ", " << dt[i] << " ns");
    REQUIRE(sh[i] == sh_ref[i]);
    REQUIRE(ch[i] == ch_ref[i]);
    // And both are the sine and cosine of h0 + d to a few ulps.
    const double h = h0 + half_speed * (static_cast<double>(dt[i]) * 1e-9);
    CHECK_THAT(sh[i], WithinAbs(std::sin(h), 1e-12));
    CHECK_THAT(ch[i], WithinAbs(std::cos(h), 1e-12));
  }
}
