#include "tracking/rate_history.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtp::tracking {

bool RateHistory::observe(const TrackerReport& r) {
  const Quat& q = r.pose.orientation;
  if (!(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)))
    throw std::invalid_argument("predictor: a report with a non-finite orientation");
  if (newest_ && r.sensor_time <= newest_->sensor_time) return false;
  newest_ = r;
  newest_->pose.orientation = glm::normalize(q);
  if (!anchor_) {
    anchor_ = newest_;
    return false;
  }
  const Duration dt = r.sensor_time - anchor_->sensor_time;
  if (dt < kMinInterval) return false;
  const double s = dt.seconds();
  const Vec3 rate =
      rotation_vector(newest_->pose.orientation * glm::conjugate(anchor_->pose.orientation)) / s;
  mean_dt_ = count_ == 0 ? s : mean_dt_ + 0.05 * (s - mean_dt_);
  std::copy_backward(rates_.begin(), rates_.end() - 1, rates_.end());
  rates_[0] = rate;
  count_ = std::min(count_ + 1, kMax);
  anchor_ = newest_;
  return true;
}

}  // namespace mtp::tracking
