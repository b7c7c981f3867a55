#include "tracking/imu/imu_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtp::tracking {

namespace {
Vec3 normal3(RandomStream& r, double sigma) {
  return {r.normal(0, sigma), r.normal(0, sigma), r.normal(0, sigma)};
}
// std::nearbyint in the default rounding mode (to nearest, ties to even), inline: adding and taking
// away 2^52 rounds |x| < 2^52 to an integer in that mode; larger magnitudes are integers already.
double round_to_nearest(double x) {
  constexpr double k = 4503599627370496.0;  // 2^52
  const double a = std::abs(x);
  if (!(a < k)) return x;
  return std::copysign((a + k) - k, x);
}
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("IMU model: ") + what);
}
}  // namespace

ImuModel::ImuModel(const MotionSource& truth, const ImuModelConfig& cfg, std::uint64_t seed, TimePoint t0,
                   std::string name)
    : truth_(truth),
      cfg_(cfg),
      clock_(t0, Rational::period_of_hz(cfg.rate_hz)),
      gyro_noise_(RandomStream::for_component(seed, name + "/gyro_noise")),
      accel_noise_(RandomStream::for_component(seed, name + "/accel_noise")),
      gyro_walk_(RandomStream::for_component(seed, name + "/gyro_bias")),
      accel_walk_(RandomStream::for_component(seed, name + "/accel_bias")),
      timing_(RandomStream::for_component(seed, name + "/timing")),
      drops_(RandomStream::for_component(seed, name + "/drops")) {
  require(cfg.rate_hz > 0 && cfg.rate_hz <= 1e6, "rate_hz must be in (0, 1e6]");
  require(cfg.gyro_noise_deg_s_rt_hz >= 0 && cfg.accel_noise_m_s2_rt_hz >= 0, "noise densities must be >= 0");
  require(cfg.gyro_bias_deg_s >= 0 && cfg.accel_bias_m_s2 >= 0, "bias sigmas must be >= 0");
  require(cfg.gyro_bias_walk_deg_s_rt_s >= 0 && cfg.accel_bias_walk_m_s2_rt_s >= 0,
          "bias walks must be >= 0");
  require(cfg.gyro_full_scale_deg_s > 0 && cfg.accel_full_scale_g > 0, "full scales must be > 0");
  require(cfg.jitter >= Duration::zero() && cfg.latency >= Duration::zero(),
          "jitter and latency must be >= 0");
  require(cfg.drop_probability >= 0 && cfg.drop_probability < 1, "drop_probability must be in [0, 1)");
  gyro_bias_ = normal3(gyro_walk_, deg_to_rad(cfg.gyro_bias_deg_s));
  accel_bias_ = normal3(accel_walk_, cfg.accel_bias_m_s2);
  prev_q_ = truth_.pose_at(clock_.tick(0)).pose.orientation;
}

Vec3 ImuModel::specific_force_body(TimePoint t, const Pose& now) const {
  const Duration h = Duration::ms(1);
  const Vec3 p0 = truth_.position_at(t - h), p1 = now.position, p2 = truth_.position_at(t + h);
  const Quat& q = now.orientation;
  const double hs = h.seconds();
  const Vec3 a_world = (p2 - 2.0 * p1 + p0) / (hs * hs);
  const Vec3 f_world = a_world - Vec3(0, -kStandardGravity, 0);
  return glm::conjugate(q) * f_world;
}

double ImuModel::quantize(double v, double full_scale, bool& saturated) const {
  if (!cfg_.quantize) return v;
  const double lsb = full_scale / 32768.0;
  double c = round_to_nearest(v / lsb);
  if (c >= 32767) c = 32767, saturated = true;
  if (c <= -32768) c = -32768, saturated = true;
  return c * lsb;
}

ImuSample ImuModel::next() {
  for (;;) {
    bool dropped = false;
    ImuSample s = sample(dropped);
    if (!dropped) return s;
  }
}

ImuSample ImuModel::sample(bool& dropped) {
  {
    const TimePoint t_prev = last_tick_ != TimePoint::min() ? last_tick_ : clock_.tick(n_ - 1),
                    t = clock_.tick(n_);
    const double dt = (t - t_prev).seconds();
    const PoseSample truth_now = truth_.pose_at(t);
    const Quat q = truth_now.pose.orientation;
    // The delta angle over the interval, in sub-steps of at most ~0.5 rad where the source gives its rate
    // (a rotation of more than π per sample is otherwise ambiguous).
    const double est_angle = glm::length(truth_now.angular_velocity_rad_s) * dt;
    const auto m = static_cast<std::int64_t>(std::clamp(std::ceil(est_angle / 0.5), 1.0, 65536.0));
    Vec3 delta(0);
    Quat qa = prev_q_;
    for (std::int64_t k = 1; k <= m; ++k) {
      const Quat qb =
          k == m ? q
                 : truth_.pose_at(t_prev + Duration::ns((t - t_prev).count_ns() * k / m)).pose.orientation;
      delta += rotation_vector(glm::conjugate(qa) * qb);
      qa = qb;
    }
    Vec3 rate = delta / dt;
    prev_q_ = q;
    last_truth_ = truth_now.pose;
    last_tick_ = t;
    // Bias random walk over the interval, then white noise.
    // (A walk of zero density adds exact zeros: its stream, used by nothing else, is not drawn.)
    if (cfg_.gyro_bias_walk_deg_s_rt_s != 0)
      gyro_bias_ += normal3(gyro_walk_, deg_to_rad(cfg_.gyro_bias_walk_deg_s_rt_s) * std::sqrt(dt));
    if (cfg_.accel_bias_walk_m_s2_rt_s != 0)
      accel_bias_ += normal3(accel_walk_, cfg_.accel_bias_walk_m_s2_rt_s * std::sqrt(dt));
    // The white noise's sigmas depend on the interval alone (a periodic clock's take two values at most).
    if ((t - t_prev) != noise_interval_) {
      noise_interval_ = t - t_prev;
      const double rt_rate = std::sqrt(1.0 / dt);
      gyro_sigma_ = deg_to_rad(cfg_.gyro_noise_deg_s_rt_hz) * rt_rate;
      accel_sigma_ = cfg_.accel_noise_m_s2_rt_hz * rt_rate;
    }
    rate += gyro_bias_ + normal3(gyro_noise_, gyro_sigma_);
    Vec3 f = specific_force_body(t, truth_now.pose) + accel_bias_ + normal3(accel_noise_, accel_sigma_);

    ImuSample s;
    const double gfs = deg_to_rad(cfg_.gyro_full_scale_deg_s),
                 afs = cfg_.accel_full_scale_g * kStandardGravity;
    for (int k = 0; k < 3; ++k) {
      s.gyro_rad_s[k] = quantize(rate[k], gfs, s.gyro_saturated);
      s.accel_m_s2[k] = quantize(f[k], afs, s.accel_saturated);
    }
    s.sequence = static_cast<std::uint64_t>(n_);
    const std::int64_t jitter_ns = cfg_.jitter > Duration::zero()
                                       ? static_cast<std::int64_t>(std::llround(
                                             timing_.normal(0, static_cast<double>(cfg_.jitter.count_ns()))))
                                       : 0;
    s.sample_time = t + Duration::ns(jitter_ns);
    s.arrival_time = t + cfg_.latency;
    ++n_;
    ++stats_.generated;
    stats_.gyro_saturated += s.gyro_saturated;
    stats_.accel_saturated += s.accel_saturated;
    dropped = cfg_.drop_probability > 0 && drops_.uniform() < cfg_.drop_probability;
    stats_.dropped += dropped;
    return s;
  }
}

std::vector<ImuSample> ImuModel::generate_until(TimePoint end) {
  std::vector<ImuSample> out;
  const std::int64_t last = clock_.index_at_or_before(end);
  if (last >= n_) out.reserve(static_cast<std::size_t>(last - n_ + 1));
  while (n_ <= last) {
    bool dropped = false;
    ImuSample s = sample(dropped);
    if (!dropped) out.push_back(s);
  }
  return out;
}

}  // namespace mtp::tracking
