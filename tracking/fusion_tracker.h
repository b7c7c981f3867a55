// fusion_tracker.h: a head tracker that sees the motion only through a simulated IMU and a fusion filter.
//
// Models: ground truth -> ImuModel (imu_model.h) -> OrientationFilter (fusion_filter.h), run once over
// [begin, end] at construction. pose_at(t) is the filter's estimate after the last sample that had
// arrived by t (arrival = sample time + transport latency), held until the next one: what an application
// reading the tracker at t gets. The filter starts aligned with the truth's orientation at `begin`
// (a calibrated start). Position is passed through from the truth (this tracker estimates orientation
// only). Ignores: prediction (the app's job), positional tracking, re-alignment after a reset.
#pragma once

#include <cstdint>
#include <vector>

#include "tracking/fusion_filter.h"
#include "tracking/imu_model.h"
#include "tracking/motion_source.h"

namespace mtp::tracking {

class FusionTracker final : public MotionSource {
 public:
  // `truth` must outlive the tracker. Throws std::invalid_argument for end <= begin or more than 1e8 samples.
  FusionTracker(const MotionSource& truth, const ImuModelConfig& imu, const FusionConfig& fusion,
                std::uint64_t seed, TimePoint begin, TimePoint end);
  PoseSample pose_at(TimePoint t) const override;
  TimePoint begin() const override { return begin_; }
  TimePoint end() const override { return end_; }
  std::string describe() const override;

  const ImuModelStats& imu_stats() const { return imu_stats_; }
  const FusionStats& fusion_stats() const { return fusion_stats_; }
  std::size_t estimates() const { return arrival_ns_.size(); }
  // Largest tilt and yaw errors against the truth at the sample times (rad), and the final yaw error.
  double max_tilt_error() const { return max_tilt_; }
  double max_yaw_error() const { return max_yaw_; }
  double final_yaw_error() const { return final_yaw_; }

 private:
  const MotionSource& truth_;
  ImuModelConfig imu_cfg_;
  FusionConfig fusion_cfg_;
  TimePoint begin_, end_;
  Quat initial_;
  std::vector<std::int64_t> arrival_ns_;
  std::vector<Quat> q_;
  std::vector<Vec3> omega_world_;
  ImuModelStats imu_stats_;
  FusionStats fusion_stats_;
  double max_tilt_ = 0, max_yaw_ = 0, final_yaw_ = 0;
};

}  // namespace mtp::tracking
