// tracking_test_support.h: small helpers the tracking tests share.
//
// Models: the path of a file in the checked-in trace corpus (tests/data/traces), a motion source that
// holds one orientation forever (the head at rest), and an IMU without noise or quantization. Ignores: the
// shared, large traces (those go through test::shared_file, which skips when they are absent).
#pragma once

#include <filesystem>
#include <string>

#include "test_support.h"
#include "tracking/imu/imu_model.h"
#include "tracking/motion_source.h"

namespace mtp::tracking::test_support {

// A file of the checked-in corpus, tests/data/traces/<name>.
inline std::filesystem::path corpus(const std::string& name) {
  return mtp::test::source_dir() / "tests/data/traces" / name;
}

// An input a fuzz target crashed on, kept as a regression: tests/data/fuzz-regressions/<target>/<name>.
inline std::filesystem::path fuzz_regression(const std::string& target, const std::string& name) {
  return mtp::test::source_dir() / "tests/data/fuzz-regressions" / target / name;
}

// A motion holding one fixed orientation at the origin, exactly.
class Still final : public MotionSource {
 public:
  explicit Still(Quat q) : q_(q) {}
  PoseSample pose_at(TimePoint) const override { return {Pose{q_, {}}, {0, 0, 0}, PoseQuality::exact}; }
  std::string describe() const override { return "still"; }

 private:
  Quat q_;
};

// An ideal IMU at `rate_hz`: no noise, no quantization (the other fields keep their defaults).
inline ImuModelConfig ideal(double rate_hz = 1000) {
  ImuModelConfig c;
  c.rate_hz = rate_hz;
  c.gyro_noise_deg_s_rt_hz = 0;
  c.accel_noise_m_s2_rt_hz = 0;
  c.quantize = false;
  return c;
}

}  // namespace mtp::tracking::test_support
