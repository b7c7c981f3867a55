// tracker_config.h: the experiment's optional [tracker] table: how the application sees head motion.
//
// kind = "ideal" (the default) samples the ground truth at rate_hz with no noise (tracking/ideal_tracker.h):
// the application sees the newest sample, so its pose is up to a sample period old; "trace" replays a
// recorded trace's own samples at their own times (tracking/traces/trace_tracker.h; [motion] kind =
// "trace"); "imu_fusion" puts a simulated IMU and a fusion filter in between (tracking/imu/
// fusion_tracker.h), so that the pose the app renders with carries the IMU's noise, drift, quantization
// and transport latency.
//
// Defaults are TrackerSettings' (below). The keys, their types, defaults, ranges, conditions and
// meanings: `mtpsim keys tracker`, printed from the getters in tracker_config.cpp.
//
// The IMU's random streams derive from the experiment seed ("tracker/imu/..."); the filter starts aligned
// with the truth at the start of the run.
#pragma once

#include <cstdint>
#include <memory>

#include "sim/config/config.h"
#include <functional>

#include <nlohmann/json.hpp>

#include "tracking/ideal_tracker.h"
#include "tracking/imu/fusion_filter.h"
#include "tracking/tracker.h"
#include "tracking/imu/imu_model.h"
#include "tracking/motion_source.h"

namespace mtp::sim {

enum class TrackerKind { ideal, imu_fusion, trace };
inline constexpr EnumNames<TrackerKind, 3> kTrackerKindNames{
    {{TrackerKind::ideal, "ideal"}, {TrackerKind::imu_fusion, "imu_fusion"}, {TrackerKind::trace, "trace"}}};
inline const char* to_string(TrackerKind k) {
  return name_of(kTrackerKindNames, k).data();
}

// The [tracker] table as read; its initial values are the keys' defaults.
struct TrackerSettings {
  TrackerKind kind = TrackerKind::ideal;
  tracking::IdealTrackerConfig ideal;
  Duration trace_latency = Duration::zero();
  // An experiment's IMU reports arrive 1 ms after their sample (USB polling) unless it says otherwise.
  tracking::ImuModelConfig imu{.latency = Duration::ms(1)};
  tracking::FusionConfig fusion;
  double madgwick_gain = 0.05;  // rad/s: [tracker.fusion] gain's default for filter = "madgwick"
};

TrackerSettings read_tracker_settings(const config::Table& root);

using TrackerFactory = std::function<std::unique_ptr<tracking::Tracker>(const tracking::MotionSource& truth)>;
// The tracker of each run, over `truth` (loaded). Config problems that need the truth (kind = "trace"
// without a trace; an IMU config the model refuses) surface as ConfigError at their key.
TrackerFactory make_tracker_factory(const TrackerSettings& settings, const config::Table& root,
                                    const tracking::MotionSource& truth, std::uint64_t seed);
nlohmann::json describe_tracker(const TrackerSettings& settings);

}  // namespace mtp::sim
