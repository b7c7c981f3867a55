// mtpsim's own trace format (tracking/traces/canonical_trace.h): the kind from the first line, then both
// readers (the one for the other kind must refuse cleanly).
#include "fuzz_support.h"
#include "tracking/traces/canonical_trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("trace.csv", data, size);
  const auto repair = fuzz::repairing_policy();
  fuzz::guarded([&] { (void)tracking::canonical_kind(file); });
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_canonical_poses(file)); });
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_canonical_poses(file, repair)); });
  fuzz::guarded([&] { fuzz::check_imu_trace(tracking::read_canonical_imu(file)); });
  fuzz::guarded([&] { fuzz::check_imu_trace(tracking::read_canonical_imu(file, repair)); });
  return 0;
}
