// The hidapi (hidraw) backend of hid_transport.h.
#include <hidapi/hidapi.h>

#include <cwchar>
#include <mutex>

#include "tracking/hid/hid_transport.h"

namespace mtp::tracking {

namespace {

std::string utf8(const wchar_t* w) {
  std::string out;
  if (!w) return out;
  for (; *w; ++w) {
    const auto c = static_cast<std::uint32_t>(*w);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

void init_once() {
  static std::once_flag flag;
  static int rc = 0;
  std::call_once(flag, [] { rc = hid_init(); });
  if (rc != 0) throw HidError("hidapi: hid_init failed: " + utf8(hid_error(nullptr)));
}

class HidapiTransport final : public HidTransport {
 public:
  HidapiTransport(hid_device* dev, HidDeviceInfo info) : dev_(dev), info_(std::move(info)) {}
  ~HidapiTransport() override { hid_close(dev_); }
  HidapiTransport(const HidapiTransport&) = delete;
  HidapiTransport& operator=(const HidapiTransport&) = delete;

  std::optional<HidReport> read(Duration timeout) override {
    if (lost_) throw DeviceLost(lost_message_);
    unsigned char buf[1024];
    const int ms = static_cast<int>(std::max<std::int64_t>(0, timeout.count_ns() / 1'000'000));
    const int n = hid_read_timeout(dev_, buf, sizeof buf, ms);
    const TimePoint now = host_now();
    if (n < 0) {
      lost_ = true;
      lost_message_ =
          "hidapi: device " + info_.path + " lost while reading: " + utf8(hid_error(dev_)) + " (unplugged?)";
      throw DeviceLost(lost_message_);
    }
    if (n == 0) return std::nullopt;
    return HidReport{now, 0, std::vector<std::uint8_t>(buf, buf + n)};
  }

  std::vector<std::uint8_t> get_feature_report(std::uint8_t id, std::size_t max_len) override {
    std::vector<std::uint8_t> buf(std::max<std::size_t>(max_len, 1));
    buf[0] = id;
    const int n = hid_get_feature_report(dev_, buf.data(), buf.size());
    if (n < 0) {
      throw HidError("hidapi: feature report 0x" + hex(id) + " from " + info_.path + ": " +
                     utf8(hid_error(dev_)));
    }
    buf.resize(static_cast<std::size_t>(n));
    return buf;
  }

  const HidDeviceInfo& info() const override { return info_; }

 private:
  static std::string hex(std::uint8_t v) {
    const char* d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }
  hid_device* dev_;
  HidDeviceInfo info_;
  bool lost_ = false;
  std::string lost_message_;
};

}  // namespace

std::vector<HidDeviceInfo> enumerate_hidapi() {
  init_once();
  std::vector<HidDeviceInfo> out;
  hid_device_info* list = hid_enumerate(0, 0);
  for (hid_device_info* d = list; d; d = d->next) {
    out.push_back({d->vendor_id, d->product_id, utf8(d->serial_number), d->path ? d->path : "",
                   utf8(d->product_string), d->interface_number});
  }
  hid_free_enumeration(list);
  return out;
}

std::unique_ptr<HidTransport> open_hidapi(const DeviceSelector& sel) {
  const auto devices = enumerate_hidapi();
  int seen = 0;
  for (const auto& d : devices) {
    if (!sel.matches(d) || seen++ != sel.index) continue;
    hid_device* dev = hid_open_path(d.path.c_str());
    if (!dev) {
      throw HidError("hidapi: cannot open " + d.path + " (" + sel.describe() + "): " +
                     utf8(hid_error(nullptr)) + " (permissions? a udev rule for hidraw may be needed)");
    }
    return std::make_unique<HidapiTransport>(dev, d);
  }
  throw HidError("hidapi: no HID device matches " + sel.describe() + " (" + std::to_string(devices.size()) +
                 " devices seen; try 'mtpsim hid list')");
}

}  // namespace mtp::tracking
