// motion_source.h: where head motion comes from, asked for as "the pose at time t".
//
// Models: one interface for every source of head motion (synthetic motions, recorded traces, an IMU
// fusion filter), answering the pose at any time and saying how it got the answer, as Monado's
// relation history does. Ignores: how the source was built (see synthetic_motion.h, trace readers).
#pragma once

#include <span>
#include <string>

#include "sim/core/pose.h"
#include "sim/core/time.h"

namespace mtp::tracking {

enum class PoseQuality {
  exact,         // a stored sample, or a closed-form motion
  interpolated,  // between two stored samples
  extrapolated,  // beyond the first or last sample (held or continued)
  predicted,     // a predictor's forecast
};
const char* to_string(PoseQuality q);

struct PoseSample {
  Pose pose;
  Vec3 angular_velocity_rad_s{0, 0, 0};  // in the world frame; zero where the source does not know it
  PoseQuality quality = PoseQuality::exact;
};

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  virtual PoseSample pose_at(TimePoint t) const = 0;
  // The position alone (pose_at(t).pose.position): a source that only rotates answers without
  // evaluating its orientation (the IMU model differentiates positions twice per sample).
  virtual Vec3 position_at(TimePoint t) const { return pose_at(t).pose.position; }
  // The poses at several times at once: out[i] = pose_at(t[i]).pose (to rounding), the times asked
  // in their order; out.size() >= t.size(). For a metric asking for many close times per refresh: a
  // source with a cheaper batched form overrides it (a constant turn: one sine and cosine for t[0],
  // and the small angles from there).
  virtual void poses_at(std::span<const TimePoint> t, std::span<Pose> out) const {
    for (std::size_t i = 0; i < t.size(); ++i) out[i] = pose_at(t[i]).pose;
  }
  // The span over which the source has data (synthetic sources: all of time).
  virtual TimePoint begin() const { return TimePoint::min(); }
  virtual TimePoint end() const { return TimePoint::max(); }
  virtual std::string describe() const = 0;
};

}  // namespace mtp::tracking
