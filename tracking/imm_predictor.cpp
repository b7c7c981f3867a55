#include "tracking/imm_predictor.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace mtp::tracking {

namespace {
constexpr int N = ImmPredictor::kState;
using M9 = Eigen::Matrix<double, N, N>;
using V9 = Eigen::Matrix<double, N, 1>;
using M3 = Eigen::Matrix3d;
using V3 = Eigen::Vector3d;
using RowMajor9 = Eigen::Matrix<double, N, N, Eigen::RowMajor>;

V3 to_eigen(const Vec3& v) {
  return {v.x, v.y, v.z};
}
Vec3 to_glm(const V3& v) {
  return {v.x(), v.y(), v.z()};
}
bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
M9 load_p(const std::array<double, N * N>& a) {
  return Eigen::Map<const RowMajor9>(a.data());
}
V9 load_x(const std::array<double, N>& a) {
  return Eigen::Map<const V9>(a.data());
}

// F_j and Q_j of mode j over dt (per axis; the three axes alike): still θ ← θ + w, E w² = σ_s² dt, ω = α
// = 0; constant velocity, white acceleration σ_a; constant acceleration, white jerk σ_j.
void motion(ImmMode mode, const ImmConfig& c, double dt, M9& f, M9& q) {
  f.setZero();
  q.setZero();
  const M3 i = M3::Identity();
  f.block<3, 3>(0, 0) = i;
  if (mode == ImmMode::still) {
    q.block<3, 3>(0, 0) = i * (c.still_noise_rad * c.still_noise_rad * dt);
    return;
  }
  f.block<3, 3>(0, 3) = i * dt;
  f.block<3, 3>(3, 3) = i;
  if (mode == ImmMode::constant_velocity) {
    const double s2 = c.accel_noise_rad_s2 * c.accel_noise_rad_s2;
    q.block<3, 3>(0, 0) = i * (s2 * dt * dt * dt / 3);
    q.block<3, 3>(0, 3) = q.block<3, 3>(3, 0) = i * (s2 * dt * dt / 2);
    q.block<3, 3>(3, 3) = i * (s2 * dt);
    return;
  }
  f.block<3, 3>(0, 6) = i * (dt * dt / 2);
  f.block<3, 3>(3, 6) = i * dt;
  f.block<3, 3>(6, 6) = i;
  const double s2 = c.jerk_noise_rad_s3 * c.jerk_noise_rad_s3;
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  const double qq[3][3] = {{d5 / 20, d4 / 8, d3 / 6}, {d4 / 8, d3 / 3, d2 / 2}, {d3 / 6, d2 / 2, dt}};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) q.block<3, 3>(3 * a, 3 * b) = i * (s2 * qq[a][b]);
}

// The rotation mode j's state turns the anchor by over h after its θ: ω h + α h²/2 (world frame).
V3 turn_over(const V9& x, double h) {
  return x.segment<3>(3) * h + x.segment<3>(6) * (h * h / 2);
}

// The mixing step: c_j and the mixed initial state and covariance of each mode.
struct Mixed {
  std::array<double, ImmPredictor::kModes> c{};
  std::array<V9, ImmPredictor::kModes> x;
  std::array<M9, ImmPredictor::kModes> p;
};
Mixed mix(const std::array<double, 3>& mu, const std::array<V9, 3>& x, const std::array<M9, 3>& p,
          double rate, double dt) {
  const double stay = std::exp(-1.5 * rate * dt);
  Mixed m;
  for (int j = 0; j < 3; ++j) {
    double w[3];
    for (int i = 0; i < 3; ++i) {
      const double pi_ij = 1.0 / 3 + ((i == j ? 1.0 : 0.0) - 1.0 / 3) * stay;
      w[i] = pi_ij * mu[static_cast<std::size_t>(i)];
      m.c[static_cast<std::size_t>(j)] += w[i];
    }
    const auto uj = static_cast<std::size_t>(j);
    V9 x0 = V9::Zero();
    for (int i = 0; i < 3; ++i) x0 += (w[i] / m.c[uj]) * x[static_cast<std::size_t>(i)];
    M9 p0 = M9::Zero();
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const V9 d = x[ui] - x0;
      p0 += (w[i] / m.c[uj]) * (p[ui] + d * d.transpose());
    }
    m.x[uj] = x0;
    m.p[uj] = 0.5 * (p0 + p0.transpose());
  }
  return m;
}
}  // namespace

ImmPredictor::ImmPredictor(const ImmConfig& c) : config_(c) {
  if (!(c.switch_rate_per_s > 0 && c.still_noise_rad > 0 && c.accel_noise_rad_s2 > 0 &&
        c.jerk_noise_rad_s3 > 0 && c.orientation_noise_rad > 0))
    throw std::invalid_argument("predictor: the IMM's switching rate and every noise must be positive");
  if (c.max_horizon < Duration::zero()) throw std::invalid_argument("predictor: max horizon must be >= 0");
}

void ImmPredictor::first(const TrackerReport& r) {
  // θ = 0 about the report; the rate and acceleration unknown (wide priors) where a mode has them.
  anchor_ = glm::normalize(r.pose.orientation);
  const double vq = std::pow(config_.orientation_noise_rad, 2);
  for (std::size_t j = 0; j < kModes; ++j) {
    M9 p = M9::Zero();
    p.block<3, 3>(0, 0) = M3::Identity() * vq;
    if (j != 0) p.block<3, 3>(3, 3) = M3::Identity() * 100.0;  // (10 rad/s)²
    if (j == 2) p.block<3, 3>(6, 6) = M3::Identity() * 1e4;    // (100 rad/s²)²
    x_[j].fill(0);
    Eigen::Map<RowMajor9>(p_[j].data()) = p;
  }
  newest_ = r;
}

void ImmPredictor::observe(const TrackerReport& r) {
  if (!finite(r.pose.orientation))
    throw std::invalid_argument("predictor: a report with a non-finite orientation");
  if (newest_ && r.sensor_time <= newest_->sensor_time) return;
  if (!newest_) return first(r);
  const double dt = (r.sensor_time - newest_->sensor_time).seconds();
  const Quat z = glm::normalize(r.pose.orientation);
  std::array<V9, kModes> x;
  std::array<M9, kModes> p;
  for (std::size_t j = 0; j < kModes; ++j) {
    x[j] = load_x(x_[j]);
    p[j] = load_p(p_[j]);
  }
  const Mixed m = mix(mu_, x, p, config_.switch_rate_per_s, dt);
  const double vq = std::pow(config_.orientation_noise_rad, 2);
  std::array<double, kModes> log_l{};
  for (std::size_t j = 0; j < kModes; ++j) {
    M9 f, q;
    motion(static_cast<ImmMode>(j), config_, dt, f, q);
    V9 xj = f * m.x[j];
    M9 pj = f * m.p[j] * f.transpose() + q;
    // The nominal orientation, its residual against the report and the error-state update.
    const Quat qj = glm::normalize(quat_from_rotation_vector(to_glm(xj.head<3>())) * anchor_);
    const V3 res = to_eigen(rotation_vector(z * glm::conjugate(qj)));
    const M3 s = pj.block<3, 3>(0, 0) + M3::Identity() * vq;
    const Eigen::LLT<M3> llt(s);
    const Eigen::Matrix<double, N, 3> k = pj.block<N, 3>(0, 0) * llt.solve(M3::Identity());
    const V9 dx = k * res;
    M9 a = M9::Identity();
    a.block<N, 3>(0, 0) -= k;
    pj = a * pj * a.transpose() + vq * k * k.transpose();  // Joseph form
    const Quat updated = glm::normalize(quat_from_rotation_vector(to_glm(dx.head<3>())) * qj);
    xj.segment<3>(3) += dx.segment<3>(3);
    xj.segment<3>(6) += dx.segment<3>(6);
    xj.head<3>() = to_eigen(rotation_vector(updated * glm::conjugate(z)));  // about the new anchor
    const M3 l = llt.matrixL();
    log_l[j] = -0.5 * res.dot(llt.solve(res)) - l.diagonal().array().log().sum() + std::log(m.c[j]);
    x[j] = xj;
    p[j] = 0.5 * (pj + pj.transpose());
  }
  // μ_j ∝ c_j N(r_j; 0, S_j), normalised in logs (a far mode's likelihood underflows).
  const double top = *std::max_element(log_l.begin(), log_l.end());
  double sum = 0;
  std::array<double, kModes> mu{};
  for (std::size_t j = 0; j < kModes; ++j) sum += mu[j] = std::exp(log_l[j] - top);
  for (std::size_t j = 0; j < kModes; ++j) {
    mu[j] /= sum;
    if (!x[j].allFinite() || !p[j].allFinite() || !std::isfinite(mu[j]))
      throw std::runtime_error("predictor: the IMM's state is no longer finite");
  }
  for (std::size_t j = 0; j < kModes; ++j) {
    Eigen::Map<V9>(x_[j].data()) = x[j];
    Eigen::Map<RowMajor9>(p_[j].data()) = p[j];
  }
  mu_ = mu;
  anchor_ = z;
  newest_ = r;
}

Vec3 ImmPredictor::angular_velocity(ImmMode mode) const {
  const auto& x = x_[static_cast<std::size_t>(mode)];
  return {x[3], x[4], x[5]};
}

std::optional<Prediction> ImmPredictor::predict(TimePoint target) const {
  if (!newest_) return std::nullopt;
  Prediction p;
  p.pose = newest_->pose;
  p.report_time = newest_->sensor_time;
  p.report_arrival = newest_->arrival;
  p.quality = PoseQuality::predicted;
  const double h = std::clamp((target - newest_->sensor_time).seconds(), 0.0, config_.max_horizon.seconds());
  // Each mode's predicted orientation; their mean taken about the likeliest (so turns past π average).
  std::array<Quat, kModes> q;
  for (std::size_t j = 0; j < kModes; ++j) {
    const V9 x = load_x(x_[j]);
    q[j] = glm::normalize(quat_from_rotation_vector(to_glm(turn_over(x, h))) *
                          quat_from_rotation_vector(to_glm(x.head<3>())) * anchor_);
  }
  const auto best = static_cast<std::size_t>(std::max_element(mu_.begin(), mu_.end()) - mu_.begin());
  Vec3 mean(0);
  for (std::size_t j = 0; j < kModes; ++j) mean += mu_[j] * rotation_vector(q[j] * glm::conjugate(q[best]));
  p.pose.orientation = glm::normalize(quat_from_rotation_vector(mean) * q[best]);
  p.horizon = Duration::from_seconds(h);
  return p;
}

std::string ImmPredictor::describe() const {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "IMM (still, constant velocity, constant acceleration; switching %g /s, sigma_s %g rad/rts, "
                "sigma_a %g rad/s2/rtHz, sigma_j %g rad/s3/rtHz, sigma_q %g rad)",
                config_.switch_rate_per_s, config_.still_noise_rad, config_.accel_noise_rad_s2,
                config_.jerk_noise_rad_s3, config_.orientation_noise_rad);
  return buf;
}

PredictorSetup read_imm(const Parameters& t) {
  ImmConfig c;
  c.max_horizon = t.get_ms("max_horizon_ms", 1000.0, Range::closed(0, 1e4), "the longest horizon");
  c.switch_rate_per_s =
      t.get_double("switch_rate_per_s", c.switch_rate_per_s, Range{0.0, 1e4, true, false},
                   "IMM: the rate each mode is left at, per second (to either other at half)");
  c.still_noise_rad =
      deg_to_rad(t.get_double("still_noise_deg", rad_to_deg(c.still_noise_rad), Range{0.0, 1e3, true, false},
                              "IMM: the still model's orientation random walk, deg per √s"));
  c.accel_noise_rad_s2 = deg_to_rad(
      t.get_double("cv_accel_noise_deg_s2", rad_to_deg(c.accel_noise_rad_s2), Range{0.0, 1e7, true, false},
                   "IMM: the constant-velocity model's white angular acceleration, deg/s² per √Hz"));
  c.jerk_noise_rad_s3 = deg_to_rad(
      t.get_double("ca_jerk_noise_deg_s3", rad_to_deg(c.jerk_noise_rad_s3), Range{0.0, 1e9, true, false},
                   "IMM: the constant-acceleration model's white angular jerk, deg/s³ per √Hz"));
  c.orientation_noise_rad =
      deg_to_rad(t.get_double("orientation_noise_deg", rad_to_deg(c.orientation_noise_rad),
                              Range{0.0, 180.0, true, false}, "σ of an orientation report"));
  return {[c] { return std::make_unique<ImmPredictor>(c); }};
}

}  // namespace mtp::tracking
