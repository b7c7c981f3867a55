#include "tracking/synthetic_motion.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/core/random.h"
#include "tracking/angle_addition.h"

namespace mtp::tracking {

const char* to_string(PoseQuality q) {
  switch (q) {
    case PoseQuality::exact:
      return "exact";
    case PoseQuality::interpolated:
      return "interpolated";
    case PoseQuality::extrapolated:
      return "extrapolated";
    case PoseQuality::predicted:
      return "predicted";
  }
  return "?";
}

ConstantTurn::ConstantTurn(double speed_deg_s, Vec3 axis, TimePoint t0)
    : speed_rad_s_(deg_to_rad(speed_deg_s)), axis_(glm::normalize(axis)), t0_(t0) {}

PoseSample ConstantTurn::pose_at(TimePoint t) const {
  // The angle from an integer time difference keeps hours-long runs exact to rounding of one product.
  const double angle = speed_rad_s_ * (t - t0_).seconds();
  return {Pose{quat_from_axis_angle(axis_, angle), {}}, axis_ * speed_rad_s_, PoseQuality::exact};
}

void ConstantTurn::poses_at(std::span<const TimePoint> t, std::span<Pose> out) const {
  if (t.empty()) return;
  const double half_speed = 0.5 * speed_rad_s_;
  const double h0 = half_speed * (t[0] - t0_).seconds();
  double widest = 0;  // the largest half angle from t[0]
  for (const TimePoint& ti : t) widest = std::max(widest, std::abs(half_speed * (ti - t[0]).seconds()));
  if (widest > detail::kSmallAngle) {
    for (std::size_t i = 0; i < t.size(); ++i) out[i] = pose_at(t[i]).pose;
    return;
  }
  // By angle addition from t[0] (angle_addition.h), a chunk of times at a time.
  const int terms = widest <= detail::kTinyAngle ? detail::kTinyTerms : detail::kSmallTerms;
  const double s0 = std::sin(h0), c0 = std::cos(h0);
  constexpr std::size_t kChunk = 64;
  std::int64_t dt[kChunk];
  double sh[kChunk], ch[kChunk];
  for (std::size_t begin = 0; begin < t.size(); begin += kChunk) {
    const std::size_t n = std::min(kChunk, t.size() - begin);
    for (std::size_t i = 0; i < n; ++i) dt[i] = (t[begin + i] - t[0]).count_ns();
    detail::add_half_angles(terms, dt, n, half_speed, s0, c0, sh, ch);
    for (std::size_t i = 0; i < n; ++i)
      out[begin + i] = Pose{Quat(ch[i], axis_.x * sh[i], axis_.y * sh[i], axis_.z * sh[i]), {}};
  }
}

std::string ConstantTurn::describe() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "constant turn at %g deg/s", rad_to_deg(speed_rad_s_));
  return buf;
}

Sinusoid::Sinusoid(double amplitude_deg, double frequency_hz, double phase_deg, Vec3 axis, TimePoint t0)
    : amplitude_rad_(deg_to_rad(amplitude_deg)),
      omega_rad_s_(2.0 * kPi * frequency_hz),
      phase_rad_(deg_to_rad(phase_deg)),
      axis_(glm::normalize(axis)),
      t0_(t0) {}

PoseSample Sinusoid::pose_at(TimePoint t) const {
  const double x = omega_rad_s_ * (t - t0_).seconds() + phase_rad_;
  const double angle = amplitude_rad_ * std::sin(x);
  const double rate = amplitude_rad_ * omega_rad_s_ * std::cos(x);
  return {Pose{quat_from_axis_angle(axis_, angle), {}}, axis_ * rate, PoseQuality::exact};
}

double Sinusoid::peak_speed_deg_s() const {
  return rad_to_deg(amplitude_rad_ * omega_rad_s_);
}

std::string Sinusoid::describe() const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "sinusoid of %g deg at %g Hz", rad_to_deg(amplitude_rad_),
                omega_rad_s_ / (2.0 * kPi));
  return buf;
}

namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

}  // namespace

MinJerkTurns::MinJerkTurns(const MinJerkConfig& c) : c_(c), axis_(glm::normalize(c.axis)) {
  if (!(c.amplitude_deg > 0) || !(c.peak_speed_deg_s > 0))
    throw std::invalid_argument("MinJerkTurns: amplitude and peak speed must be > 0");
  const Duration turn = Duration::from_seconds(1.875 * c.amplitude_deg / c.peak_speed_deg_s);
  slot_ns_ = (turn + c.dwell).count_ns();
  if (slot_ns_ <= 0) throw std::invalid_argument("MinJerkTurns: empty slot");
  stream_base_ = RandomStream::for_component(c.seed, "motion.min_jerk").next_u64();
}

double MinJerkTurns::target_deg(std::int64_t k) const {
  if (!c_.random_targets) return (k % 2 == 0 ? -0.5 : 0.5) * c_.amplitude_deg;
  // One short stream per turn, so that any turn is reachable without drawing all before it.
  RandomStream r(mix64(stream_base_ ^ mix64(static_cast<std::uint64_t>(k))));
  return r.uniform(-0.5, 0.5) * c_.amplitude_deg;
}

double MinJerkTurns::turn_duration_s(std::int64_t k) const {
  return 1.875 * std::abs(target_deg(k + 1) - target_deg(k)) / c_.peak_speed_deg_s;
}

PoseSample MinJerkTurns::pose_at(TimePoint t) const {
  const std::int64_t d = (t - c_.t0).count_ns();
  const std::int64_t k = floor_div(d, slot_ns_);
  const double s = static_cast<double>(d - k * slot_ns_) * 1e-9;  // time into the slot
  const double from = deg_to_rad(target_deg(k)), to = deg_to_rad(target_deg(k + 1));
  const double T = turn_duration_s(k);
  double angle = to, rate = 0;
  if (s < T && T > 0) {
    const double u = s / T, u2 = u * u, u3 = u2 * u;
    angle = from + (to - from) * u3 * (10 - 15 * u + 6 * u2);
    rate = (to - from) / T * 30 * u2 * (1 - 2 * u + u2);
  }
  return {Pose{quat_from_axis_angle(axis_, angle), {}}, axis_ * rate, PoseQuality::exact};
}

std::string MinJerkTurns::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "minimum-jerk turns of %g deg peaking at %g deg/s, %s targets",
                c_.amplitude_deg, c_.peak_speed_deg_s, c_.random_targets ? "random" : "alternating");
  return buf;
}

SineSumMotion::SineSumMotion(std::vector<SineComponent> yaw, std::vector<SineComponent> pitch,
                             std::vector<SineComponent> roll, std::string what, TimePoint t0)
    : c_{std::move(yaw), std::move(pitch), std::move(roll)}, what_(std::move(what)), t0_(t0) {}

double SineSumMotion::angle(int axis, TimePoint t) const {
  const double x = (t - t0_).seconds();
  double a = 0;
  for (const SineComponent& c : c_[axis]) a += c.amplitude_rad * std::sin(c.omega_rad_s * x + c.phase_rad);
  return a;
}

double SineSumMotion::max_rate(int axis) const {
  double r = 0;
  for (const SineComponent& c : c_[axis]) r += std::abs(c.amplitude_rad * c.omega_rad_s);
  return r;
}

PoseSample SineSumMotion::pose_at(TimePoint t) const {
  const double x = (t - t0_).seconds();
  double a[3] = {0, 0, 0}, r[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (const SineComponent& c : c_[k]) {
      const double arg = c.omega_rad_s * x + c.phase_rad;
      a[k] += c.amplitude_rad * std::sin(arg);
      r[k] += c.amplitude_rad * c.omega_rad_s * std::cos(arg);
    }
  const Quat qy = quat_from_axis_angle({0, 1, 0}, a[0]), qx = quat_from_axis_angle({1, 0, 0}, a[1]);
  const Quat qz = quat_from_axis_angle({0, 0, 1}, a[2]);
  // World-frame rate of q = qy·qx·qz: each angle's rate about its own axis as the earlier turns left it.
  const Vec3 w = r[0] * Vec3(0, 1, 0) + r[1] * (qy * Vec3(1, 0, 0)) + r[2] * ((qy * qx) * Vec3(0, 0, 1));
  return {Pose{qy * qx * qz, {}}, w, PoseQuality::exact};
}

namespace {

std::vector<SineComponent> draw_band(RandomStream& r, int n, double rms_deg, double f_lo, double f_hi) {
  std::vector<SineComponent> v;
  if (n <= 0 || rms_deg == 0) return v;
  const double a = deg_to_rad(rms_deg) * std::sqrt(2.0 / n);
  for (int i = 0; i < n; ++i) {
    const double f = r.uniform(f_lo, f_hi);
    v.push_back({a, 2 * kPi * f, r.uniform(0, 2 * kPi)});
  }
  return v;
}

void check_band(double lo, double hi, const char* what) {
  if (!(lo > 0) || !(hi >= lo))
    throw std::invalid_argument(std::string(what) + ": need 0 < min <= max frequency");
}

}  // namespace

SineSumMotion band_limited_motion(const BandLimitedConfig& c) {
  check_band(c.min_frequency_hz, c.max_frequency_hz, "band-limited motion");
  RandomStream ry = RandomStream::for_component(c.seed, "motion.random.yaw");
  RandomStream rp = RandomStream::for_component(c.seed, "motion.random.pitch");
  RandomStream rr = RandomStream::for_component(c.seed, "motion.random.roll");
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "band-limited random motion, %g-%g Hz, RMS yaw %g pitch %g roll %g deg (seed %llu)",
                c.min_frequency_hz, c.max_frequency_hz, c.yaw_rms_deg, c.pitch_rms_deg, c.roll_rms_deg,
                static_cast<unsigned long long>(c.seed));
  return SineSumMotion(draw_band(ry, c.components, c.yaw_rms_deg, c.min_frequency_hz, c.max_frequency_hz),
                       draw_band(rp, c.components, c.pitch_rms_deg, c.min_frequency_hz, c.max_frequency_hz),
                       draw_band(rr, c.components, c.roll_rms_deg, c.min_frequency_hz, c.max_frequency_hz),
                       buf);
}

SineSumMotion standing_tremor(const TremorConfig& c) {
  constexpr double kSwayMin = 0.05;
  check_band(kSwayMin, c.sway_max_frequency_hz, "tremor sway");
  check_band(c.tremor_min_frequency_hz, c.tremor_max_frequency_hz, "tremor");
  std::vector<SineComponent> axes[3];
  const char* const names[] = {"yaw", "pitch", "roll"};
  for (int k = 0; k < 3; ++k) {
    RandomStream r = RandomStream::for_component(c.seed, std::string("motion.tremor.") + names[k]);
    axes[k] = draw_band(r, c.components, c.sway_rms_deg, kSwayMin, c.sway_max_frequency_hz);
    const auto t =
        draw_band(r, c.components, c.tremor_rms_deg, c.tremor_min_frequency_hz, c.tremor_max_frequency_hz);
    axes[k].insert(axes[k].end(), t.begin(), t.end());
  }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "standing still: sway %g deg RMS below %g Hz, tremor %g deg RMS at %g-%g Hz (seed %llu)",
                c.sway_rms_deg, c.sway_max_frequency_hz, c.tremor_rms_deg, c.tremor_min_frequency_hz,
                c.tremor_max_frequency_hz, static_cast<unsigned long long>(c.seed));
  return SineSumMotion(axes[0], axes[1], axes[2], buf);
}

}  // namespace mtp::tracking
