// tracker_config.h: the experiment's optional [tracker] table: how the application sees head motion.
//
// kind = "ideal" (the default) lets the application read the ground truth directly; "imu_fusion" puts a
// simulated IMU and a fusion filter in between (tracking/fusion_tracker.h), so that the pose the app
// renders with carries the IMU's noise, drift, quantization and transport latency.
//
// Keys (name, type, default, meaning; units in the names):
//   [tracker]
//   kind                        string  "ideal"          ideal | imu_fusion
//   [tracker.imu]               (only with kind = "imu_fusion")
//   rate_hz                     number  1000             sample rate, [1, 100000]
//   gyro_noise_deg_s_rt_hz      number  0.007            gyro white noise density, deg/s/√Hz
//   accel_noise_m_s2_rt_hz      number  0.0016           accel white noise density, m/s²/√Hz
//   gyro_bias_deg_s             number  0                σ of each gyro axis's initial bias, deg/s
//   accel_bias_m_s2             number  0                σ of each accel axis's initial bias, m/s²
//   gyro_bias_walk_deg_s_rt_s   number  0                gyro bias random walk, deg/s/√s
//   accel_bias_walk_m_s2_rt_s   number  0                accel bias random walk, m/s²/√s
//   quantize                    bool    true             round to int16 counts and saturate
//   gyro_full_scale_deg_s       number  2000             gyro range ±, deg/s (32768 counts)
//   accel_full_scale_g          number  16               accel range ±, g
//   jitter_ms                   number  0                σ of the sample timestamps' error, ms
//   drop_probability            number  0                chance a sample never arrives, [0, 1)
//   latency_ms                  number  1                sample to host arrival (USB polling), ms
//   [tracker.fusion]            (only with kind = "imu_fusion")
//   filter                      string  "complementary"  complementary | mahony | madgwick | gyro_only
//   gain                        number  0.5 (madgwick 0.05)  tilt correction: 1/s (complementary rate,
//                                                        Mahony kp), rad/s (Madgwick beta)
//   integral_gain               number  0                Mahony ki, 1/s² (mahony only)
//   accel_gate_g                number  0.1              skip correction when | |a| − 1 g | ≥ this, g
//
// The IMU's random streams derive from the experiment seed ("tracker/imu/..."); the filter starts aligned
// with the truth at the start of the run.
#pragma once

#include <cstdint>
#include <memory>

#include "sim/config.h"
#include "tracking/fusion_filter.h"
#include "tracking/imu_model.h"
#include "tracking/motion_source.h"

namespace mtp::sim {

struct TrackerSettings {
  bool ideal = true;
  tracking::ImuModelConfig imu;
  tracking::FusionConfig fusion;
};

// Reads root's optional [tracker] table (throws config::ConfigError, located).
TrackerSettings read_tracker_settings(const config::Table& root);

// The tracker the application reads: nullptr for kind = "ideal" (read `truth` itself), else a
// FusionTracker over `truth` from its begin (or t = 0) to `end`. `truth` must outlive the result.
std::unique_ptr<tracking::MotionSource> read_tracker(const config::Table& root,
                                                     const tracking::MotionSource& truth, std::uint64_t seed,
                                                     TimePoint end);
// The same from settings already read (errors are located in root's [tracker] table).
std::unique_ptr<tracking::MotionSource> make_tracker(const TrackerSettings& settings, const config::Table& root,
                                                     const tracking::MotionSource& truth, std::uint64_t seed,
                                                     TimePoint end);

}  // namespace mtp::sim
