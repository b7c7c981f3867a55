// A stream of HID input reports through the Vive IMU parser (tracking/hid/vive_imu.h). The input is a
// sequence of records {u8 length, u16 arrival delta in µs (little-endian), length bytes of report};
// scripts/fuzz_seeds.py cuts the real capture's reports into this form.
#include <cstring>

#include "fuzz_support.h"
#include "tracking/hid/vive_imu.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  using namespace mtp::tracking;
  std::vector<HidReport> reports;
  TimePoint t = TimePoint::from_ns(1'000'000'000);
  for (std::size_t i = 0; i + 3 <= size;) {
    const std::size_t len = data[i];
    std::uint16_t dt = 0;
    std::memcpy(&dt, data + i + 1, 2);
    i += 3;
    if (i + len > size) break;
    t = t + Duration::ns(static_cast<std::int64_t>(dt) * 1000);
    reports.push_back({t, 0x81, std::vector<std::uint8_t>(data + i, data + i + len)});
    i += len;
  }
  ViveImuParser parser;
  std::vector<ImuSample> out;
  fuzz::guarded([&] {
    for (const HidReport& r : reports) {
      const std::size_t before = out.size();
      const std::size_t n = parser.decode(r, out);
      MTPSIM_FUZZ_CHECK(out.size() == before + n);
      MTPSIM_FUZZ_CHECK(n <= 6);  // the first report's samples come with the next one's
    }
    parser.finish(out);
  });
  // The parser's promises: causal times (each exception counted), increasing sequence numbers and
  // strictly increasing sample times.
  std::uint64_t after_arrival = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    after_arrival += out[i].sample_time > out[i].arrival_time;
    if (i > 0) MTPSIM_FUZZ_CHECK(out[i - 1].sequence < out[i].sequence);
    if (i > 0) MTPSIM_FUZZ_CHECK(out[i - 1].sample_time < out[i].sample_time);
  }
  const ViveImuStats& s = parser.stats();
  MTPSIM_FUZZ_CHECK(s.after_arrival == after_arrival);
  MTPSIM_FUZZ_CHECK(s.samples == out.size());
  for (const HidReport& r : reports)
    if (r.data.size() == kViveImuReportSize && r.data[0] == kViveImuReportId)
      fuzz::guarded([&] { (void)decode_vive_imu_report(r.data); });
  return 0;
}
