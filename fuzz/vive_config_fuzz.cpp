// The Vive configuration blob (tracking/hid/vive_imu.h). An input starting with 0x11 is a readout: cut
// into 64-byte feature reports {0x11, len, data[len]...} whose data is a zlib stream of JSON, inflated
// and parsed; any other input is the JSON itself.
#include "fuzz_support.h"
#include "tracking/hid/vive_imu.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  using namespace mtp::tracking;
  if (size > 0 && data[0] == 0x11) {
    std::vector<std::vector<std::uint8_t>> chunks;
    for (std::size_t i = 0; i < size; i += 64) chunks.emplace_back(data + i, data + std::min(size, i + 64));
    fuzz::guarded([&] { (void)parse_vive_config(inflate_vive_config(chunks), "fuzz"); });
  } else {
    fuzz::guarded([&] {
      const ViveImuConfig c =
          parse_vive_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
      MTPSIM_FUZZ_CHECK(c.json.size() == size);
    });
  }
  return 0;
}
