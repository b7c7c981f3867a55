// libsurvive .rec / .rec.gz (tracking/traces/trace_libsurvive.h): strict and repairing policies, and every
// IMU sample's time taken from the ticks and from the host.
#include "fuzz_support.h"
#include "tracking/traces/trace_libsurvive.h"

namespace {
void check(const mtp::tracking::LibsurviveRecording& r) {
  MTPSIM_FUZZ_CHECK(!r.device.empty() || !r.poses.samples.empty() || !r.imu.samples.empty());
  if (!r.poses.samples.empty()) mtp::fuzz::check_pose_trace(r.poses);
  if (!r.imu.samples.empty()) mtp::fuzz::check_imu_trace(r.imu);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("trace.rec", data, size);
  fuzz::guarded([&] { check(tracking::read_libsurvive(file)); });
  tracking::LibsurviveOptions host;
  host.imu_time_from_ticks = false;
  const auto repair = fuzz::repairing_policy();
  fuzz::guarded([&] { check(tracking::read_libsurvive(file, repair, repair, host)); });
  return 0;
}
