#include "tracking/fusion_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mtp::tracking {

FusionTracker::FusionTracker(const MotionSource& truth, const ImuModelConfig& imu, const FusionConfig& fusion,
                             std::uint64_t seed, TimePoint begin, TimePoint end)
    : truth_(truth), imu_cfg_(imu), fusion_cfg_(fusion), begin_(begin), end_(end) {
  if (end <= begin) throw std::invalid_argument("fusion tracker: end must be after begin");
  const double n = (end - begin).seconds() * imu.rate_hz;
  if (n > 1e8)
    throw std::invalid_argument("fusion tracker: more than 1e8 IMU samples; shorten the run or the rate");
  initial_ = truth.pose_at(begin).pose.orientation;
  ImuModel model(truth, imu, seed, begin, "tracker/imu");
  OrientationFilter filter(fusion, initial_);
  // The filter's clock starts at `begin`, aligned with the truth there.
  ImuSample start;
  start.sample_time = begin;
  start.accel_m_s2 = glm::conjugate(initial_) * Vec3(0, kStandardGravity, 0);
  filter.update(start);
  const auto samples = model.generate_until(end);
  arrival_ns_.reserve(samples.size());
  q_.reserve(samples.size());
  omega_world_.reserve(samples.size());
  for (const auto& s : samples) {
    filter.update(s);
    arrival_ns_.push_back(s.arrival_time.ns_since_origin());
    q_.push_back(filter.orientation());
    omega_world_.push_back(filter.angular_velocity_world());
    const Quat qt = truth.pose_at(s.sample_time).pose.orientation;
    max_tilt_ = std::max(max_tilt_, tilt_error(filter.orientation(), qt));
    final_yaw_ = yaw_error(filter.orientation(), qt);
    max_yaw_ = std::max(max_yaw_, std::abs(final_yaw_));
  }
  imu_stats_ = model.stats();
  fusion_stats_ = filter.stats();
}

PoseSample FusionTracker::pose_at(TimePoint t) const {
  PoseSample out;
  out.pose.position = truth_.pose_at(t).pose.position;
  const auto it = std::upper_bound(arrival_ns_.begin(), arrival_ns_.end(), t.ns_since_origin());
  if (it == arrival_ns_.begin()) {
    out.pose.orientation = initial_;
    out.quality = PoseQuality::extrapolated;
    return out;
  }
  const auto i = static_cast<std::size_t>(it - arrival_ns_.begin() - 1);
  out.pose.orientation = q_[i];
  out.angular_velocity_rad_s = omega_world_[i];
  out.quality = arrival_ns_[i] == t.ns_since_origin() ? PoseQuality::exact : PoseQuality::extrapolated;
  return out;
}

std::string FusionTracker::describe() const {
  char buf[192];
  std::snprintf(buf, sizeof buf, "IMU fusion (%s, gain %g) at %g Hz over %s", to_string(fusion_cfg_.filter),
                fusion_cfg_.gain, imu_cfg_.rate_hz, truth_.describe().c_str());
  return buf;
}

}  // namespace mtp::tracking
