// recorded_imu.h: IMU samples that were recorded (a trace's raw IMU lines, a HID capture), in memory.
//
// Models: a recording's own samples, in recording order, each with its sensor time and the time the
// host had it (equal where the recording states no transport, as a trace's IMU lines), in SI units in the
// head (body) frame, with the recording's count of saturated gyro samples. Ignores: how they were read
// (the readers: tracking/traces/trace_libsurvive.h, trace_euroc.h; tracking/hid/vive_capture.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tracking/imu/imu_sample.h"

namespace mtp::tracking {

struct RecordedImu {
  std::vector<ImuSample> samples;
  std::uint64_t gyro_saturated = 0;  // samples with a gyro axis at full scale (each also flags it)
  std::string source;                // what they are, for describe(): "libsurvive IMU of T20 in FILE"
};

}  // namespace mtp::tracking
