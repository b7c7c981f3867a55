// Nasrabadi et al. CSV (tracking/traces/trace_nasrabadi.h): the strict reader and the repairing one.
#include "fuzz_support.h"
#include "tracking/traces/trace_nasrabadi.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("trace.csv", data, size);
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_nasrabadi(file)); });
  fuzz::guarded([&] { fuzz::check_pose_trace(tracking::read_nasrabadi(file, fuzz::repairing_policy())); });
  return 0;
}
