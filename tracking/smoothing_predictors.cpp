#include "tracking/smoothing_predictors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mtp::tracking {

namespace {
bool finite(const Quat& q) { return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z); }
// a ⊗ (a⁻¹ b)^t: slerp for t in [0, 1], extrapolation beyond; the shorter way round.
Quat slerp_ext(const Quat& a, const Quat& b, double t) {
  return glm::normalize(a * quat_from_rotation_vector(rotation_vector(glm::conjugate(a) * b) * t));
}
void check(const TrackerReport& r) {
  if (!finite(r.pose.orientation)) throw std::invalid_argument("predictor: a report with a non-finite orientation");
}
Prediction held(const TrackerReport& r, TimePoint target) {
  Prediction p;
  p.pose = r.pose;
  p.report_time = r.sensor_time;
  p.report_arrival = r.arrival;
  p.quality = target == r.sensor_time ? PoseQuality::exact : PoseQuality::extrapolated;
  return p;
}
}  // namespace

DoubleExponentialPredictor::DoubleExponentialPredictor(double alpha, Duration max_horizon)
    : alpha_(alpha), max_horizon_(max_horizon) {
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("predictor: the smoothing factor must be in (0, 1)");
}

void DoubleExponentialPredictor::observe(const TrackerReport& r) {
  check(r);
  if (newest_ && r.sensor_time <= newest_->sensor_time) return;
  const Quat q = glm::normalize(r.pose.orientation);
  if (!newest_) {
    s1_ = s2_ = q;
  } else {
    const double dt = (r.sensor_time - newest_->sensor_time).seconds();
    mean_dt_ = count_ == 1 ? dt : mean_dt_ + 0.05 * (dt - mean_dt_);
    s1_ = slerp_ext(s1_, q, alpha_);
    s2_ = slerp_ext(s2_, s1_, alpha_);
  }
  newest_ = r;
  ++count_;
}

std::optional<Prediction> DoubleExponentialPredictor::predict(TimePoint target) const {
  if (!newest_) return std::nullopt;
  Prediction p = held(*newest_, target);
  if (count_ < 2 || mean_dt_ <= 0) return p;
  const double h = std::clamp((target - newest_->sensor_time).seconds(), 0.0, max_horizon_.seconds());
  const double tau = h / mean_dt_;
  p.pose.orientation = slerp_ext(s2_, s1_, 2.0 + alpha_ * tau / (1.0 - alpha_));
  p.horizon = Duration::from_seconds(h);
  p.quality = PoseQuality::predicted;
  return p;
}

std::string DoubleExponentialPredictor::describe() const {
  char buf[120];
  std::snprintf(buf, sizeof buf, "double exponential smoothing, alpha %g (settles in %d reports)", alpha_,
                settling_reports());
  return buf;
}

int DoubleExponentialPredictor::settling_reports() const {
  int n = 1;
  while (n < 1'000'000 && n * std::pow(1 - alpha_, n) > 1e-6) ++n;
  return n;
}

AlphaBetaGammaPredictor::AlphaBetaGammaPredictor(double theta, Duration max_horizon)
    : theta_(theta), max_horizon_(max_horizon) {
  if (!(theta > 0 && theta < 1)) throw std::invalid_argument("predictor: theta must be in (0, 1)");
  a_ = 1 - theta * theta * theta;
  b_ = 1.5 * (1 - theta * theta) * (1 - theta);
  g_ = 0.5 * std::pow(1 - theta, 3);
}

void AlphaBetaGammaPredictor::observe(const TrackerReport& r) {
  check(r);
  if (newest_ && r.sensor_time <= newest_->sensor_time) return;
  const Quat z = glm::normalize(r.pose.orientation);
  if (!newest_) {
    q_ = z;
  } else {
    const double dt = (r.sensor_time - newest_->sensor_time).seconds();
    const Quat q_pred = glm::normalize(quat_from_rotation_vector(omega_ * dt + accel_ * (0.5 * dt * dt)) * q_);
    const Vec3 omega_pred = omega_ + accel_ * dt;
    const Vec3 res = rotation_vector(z * glm::conjugate(q_pred));
    q_ = glm::normalize(quat_from_rotation_vector(res * a_) * q_pred);
    omega_ = omega_pred + res * (b_ / dt);
    accel_ = accel_ + res * (2.0 * g_ / (dt * dt));
  }
  newest_ = r;
  ++count_;
}

std::optional<Prediction> AlphaBetaGammaPredictor::predict(TimePoint target) const {
  if (!newest_) return std::nullopt;
  Prediction p = held(*newest_, target);
  if (count_ < 2) return p;
  const double h = std::clamp((target - newest_->sensor_time).seconds(), 0.0, max_horizon_.seconds());
  p.pose.orientation = glm::normalize(quat_from_rotation_vector(omega_ * h + accel_ * (0.5 * h * h)) * q_);
  p.horizon = Duration::from_seconds(h);
  p.quality = PoseQuality::predicted;
  return p;
}

std::string AlphaBetaGammaPredictor::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "alpha-beta-gamma, theta %g (alpha %.4g, beta %.4g, gamma %.4g; settles in %d reports)",
                theta_, a_, b_, g_, settling_reports());
  return buf;
}

int AlphaBetaGammaPredictor::settling_reports() const {
  int n = 1;
  while (n < 1'000'000 && std::pow(theta_, n) * n * n > 1e-6) ++n;
  return n;
}

}  // namespace mtp::tracking
