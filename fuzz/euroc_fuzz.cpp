// EuRoC / ASL CSVs (tracking/traces/trace_euroc.h): the bytes as the ground-truth file and as the IMU file.
#include "fuzz_support.h"
#include "tracking/traces/trace_euroc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("data.csv", data, size);
  const auto repair = fuzz::repairing_policy();
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_euroc_groundtruth(file)); });
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_euroc_groundtruth(file, repair)); });
  fuzz::guarded([&] { fuzz::check_imu_trace(tracking::read_euroc_imu(file)); });
  fuzz::guarded([&] { fuzz::check_imu_trace(tracking::read_euroc_imu(file, repair)); });
  return 0;
}
