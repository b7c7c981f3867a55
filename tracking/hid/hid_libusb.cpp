// The libusb backend of hid_transport.h: interrupt IN transfers on a HID-class interface, GET_REPORT
// control transfers for feature reports. Paths are "usb:BUS:ADDRESS:INTERFACE".
#include <libusb-1.0/libusb.h>

#include <cstdio>
#include <mutex>

#include "tracking/hid/hid_transport.h"

namespace mtp::tracking {

namespace {

libusb_context* context() {
  static libusb_context* ctx = nullptr;
  static int rc = 0;
  static std::once_flag flag;
  std::call_once(flag, [] { rc = libusb_init(&ctx); });
  if (rc != 0) throw HidError(std::string("libusb: init failed: ") + libusb_strerror(rc));
  return ctx;
}

std::string usb_path(int bus, int addr, int iface) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "usb:%d:%d:%d", bus, addr, iface);
  return buf;
}

std::string string_descriptor(libusb_device_handle* h, std::uint8_t index) {
  if (!h || index == 0) return {};
  unsigned char buf[256];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<char*>(buf), static_cast<std::size_t>(n)) : std::string();
}

struct Found {
  libusb_device* dev;
  HidDeviceInfo info;
  std::uint8_t in_endpoint;
  int max_packet;
};

// Every HID interface of every device, with its first interrupt IN endpoint.
std::vector<Found> scan(libusb_device** list, ssize_t count) {
  std::vector<Found> out;
  for (ssize_t i = 0; i < count; ++i) {
    libusb_device* dev = list[i];
    libusb_device_descriptor dd{};
    if (libusb_get_device_descriptor(dev, &dd) != 0) continue;
    libusb_config_descriptor* cfg = nullptr;
    if (libusb_get_active_config_descriptor(dev, &cfg) != 0 || !cfg) continue;
    libusb_device_handle* h = nullptr;
    bool tried_open = false;
    for (int k = 0; k < cfg->bNumInterfaces; ++k) {
      const libusb_interface& itf = cfg->interface[k];
      if (itf.num_altsetting < 1) continue;
      const libusb_interface_descriptor& alt = itf.altsetting[0];
      if (alt.bInterfaceClass != LIBUSB_CLASS_HID) continue;
      std::uint8_t ep_in = 0;
      int max_packet = 64;
      for (int e = 0; e < alt.bNumEndpoints; ++e) {
        const libusb_endpoint_descriptor& ep = alt.endpoint[e];
        if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) &&
            (ep.bmAttributes & 3) == LIBUSB_TRANSFER_TYPE_INTERRUPT) {
          ep_in = ep.bEndpointAddress;
          max_packet = ep.wMaxPacketSize;
          break;
        }
      }
      if (!tried_open) {
        tried_open = true;
        if (libusb_open(dev, &h) != 0) h = nullptr;  // strings stay empty without permission
      }
      HidDeviceInfo info;
      info.vendor_id = dd.idVendor;
      info.product_id = dd.idProduct;
      info.serial = string_descriptor(h, dd.iSerialNumber);
      info.product = string_descriptor(h, dd.iProduct);
      info.path = usb_path(libusb_get_bus_number(dev), libusb_get_device_address(dev), alt.bInterfaceNumber);
      info.interface_number = alt.bInterfaceNumber;
      out.push_back({dev, info, ep_in, max_packet});
    }
    if (h) libusb_close(h);
    libusb_free_config_descriptor(cfg);
  }
  return out;
}

class LibusbTransport final : public HidTransport {
 public:
  LibusbTransport(libusb_device_handle* h, HidDeviceInfo info, std::uint8_t ep, int max_packet)
      : h_(h), info_(std::move(info)), ep_(ep), max_packet_(std::max(max_packet, 1)) {}
  ~LibusbTransport() override {
    libusb_release_interface(h_, info_.interface_number);
    libusb_close(h_);
  }
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  std::optional<HidReport> read(Duration timeout) override {
    if (lost_) throw DeviceLost(lost_message_);
    if (ep_ == 0) throw HidError("libusb: " + info_.path + " has no interrupt IN endpoint");
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(max_packet_));
    int got = 0;
    // libusb's 0 means "wait forever": ask for at least 1 ms.
    const auto ms = static_cast<unsigned>(std::max<std::int64_t>(1, timeout.count_ns() / 1'000'000));
    const int rc = libusb_interrupt_transfer(h_, ep_, buf.data(), max_packet_, &got, ms);
    const TimePoint now = host_now();
    if (rc == LIBUSB_ERROR_TIMEOUT && got == 0) return std::nullopt;
    if (rc != 0 && rc != LIBUSB_ERROR_TIMEOUT) {
      lost_ = true;
      lost_message_ = "libusb: device " + info_.path + " lost while reading: " + libusb_strerror(rc) +
                      (rc == LIBUSB_ERROR_NO_DEVICE ? " (unplugged)" : "");
      throw DeviceLost(lost_message_);
    }
    buf.resize(static_cast<std::size_t>(got));
    return HidReport{now, ep_, std::move(buf)};
  }

  std::vector<std::uint8_t> get_feature_report(std::uint8_t id, std::size_t max_len) override {
    std::vector<std::uint8_t> buf(std::max<std::size_t>(max_len, 1));
    const int rc = libusb_control_transfer(h_, 0xA1 /* IN | class | interface */, 0x01 /* GET_REPORT */,
                                           static_cast<std::uint16_t>((3 << 8) | id),
                                           static_cast<std::uint16_t>(info_.interface_number), buf.data(),
                                           static_cast<std::uint16_t>(buf.size()), 1000);
    if (rc < 0) {
      if (rc == LIBUSB_ERROR_NO_DEVICE)
        throw DeviceLost("libusb: device " + info_.path + " lost (unplugged)");
      throw HidError("libusb: feature report " + std::to_string(id) + " from " + info_.path + ": " +
                     libusb_strerror(rc));
    }
    buf.resize(static_cast<std::size_t>(rc));
    return buf;
  }

  const HidDeviceInfo& info() const override { return info_; }

 private:
  libusb_device_handle* h_;
  HidDeviceInfo info_;
  std::uint8_t ep_;
  int max_packet_;
  bool lost_ = false;
  std::string lost_message_;
};

}  // namespace

std::vector<HidDeviceInfo> enumerate_libusb() {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(context(), &list);
  if (n < 0)
    throw HidError(std::string("libusb: cannot list devices: ") + libusb_strerror(static_cast<int>(n)));
  std::vector<HidDeviceInfo> out;
  for (auto& f : scan(list, n)) out.push_back(std::move(f.info));
  libusb_free_device_list(list, 1);
  return out;
}

std::unique_ptr<HidTransport> open_libusb(const DeviceSelector& sel) {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(context(), &list);
  if (n < 0)
    throw HidError(std::string("libusb: cannot list devices: ") + libusb_strerror(static_cast<int>(n)));
  const auto found = scan(list, n);
  int seen = 0;
  for (const auto& f : found) {
    if (!sel.matches(f.info) || seen++ != sel.index) continue;
    libusb_device_handle* h = nullptr;
    int rc = libusb_open(f.dev, &h);
    if (rc == 0) {
      libusb_set_auto_detach_kernel_driver(h, 1);
      rc = libusb_claim_interface(h, f.info.interface_number);
      if (rc != 0) libusb_close(h);
    }
    libusb_free_device_list(list, 1);
    if (rc != 0) {
      throw HidError("libusb: cannot open " + f.info.path + " (" + sel.describe() +
                     "): " + libusb_strerror(rc) + " (permissions? a udev rule may be needed)");
    }
    return std::make_unique<LibusbTransport>(h, f.info, f.in_endpoint, f.max_packet);
  }
  libusb_free_device_list(list, 1);
  throw HidError("libusb: no HID interface matches " + sel.describe() + " (" + std::to_string(found.size()) +
                 " seen; try 'mtpsim hid list --backend libusb')");
}

}  // namespace mtp::tracking
