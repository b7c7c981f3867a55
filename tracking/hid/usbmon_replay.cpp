#include "tracking/hid/usbmon_replay.h"

#include <cstdio>
#include <deque>
#include <map>

namespace mtp::tracking {

namespace {

std::string capture_path(std::uint16_t bus, std::uint8_t dev) {
  return "capture:" + std::to_string(bus) + ":" + std::to_string(dev);
}

HidDeviceInfo info_of(const UsbmonDevice& d) {
  HidDeviceInfo i;
  i.vendor_id = d.vendor_id.value_or(0);
  i.product_id = d.product_id.value_or(0);
  i.path = capture_path(d.busnum, d.devnum);
  i.product = d.name;
  return i;
}

class UsbmonReplay final : public HidTransport {
 public:
  UsbmonReplay(std::shared_ptr<const UsbmonCapture> cap, HidDeviceInfo info, std::uint16_t bus,
               std::uint8_t dev, ReplayOptions opts)
      : cap_(std::move(cap)), info_(std::move(info)), bus_(bus), dev_(dev), opts_(opts) {
    // Feature reports: GET_REPORT(feature) submissions paired with their completions by URB id.
    std::map<std::uint64_t, std::uint8_t> pending;
    for (const auto& pk : cap_->packets()) {
      if (pk.busnum != bus_ || pk.devnum != dev_ || pk.xfer != UsbXfer::control) continue;
      if (pk.type == 'S' && pk.has_setup && pk.setup[0] == 0xA1 && pk.setup[1] == 0x01 && pk.setup[3] == 3) {
        pending[pk.urb_id] = pk.setup[2];
        if (info_.interface_number < 0) info_.interface_number = pk.setup[4];
      } else if (pk.type == 'C') {
        auto it = pending.find(pk.urb_id);
        if (it == pending.end()) continue;
        if (pk.status == 0) features_[it->second].push_back(pk.data);
        pending.erase(it);
      }
    }
  }

  std::optional<HidReport> read(Duration) override {
    const auto& pks = cap_->packets();
    while (next_ < pks.size()) {
      const UsbmonPacket& pk = pks[next_++];
      if (pk.busnum != bus_ || pk.devnum != dev_ || pk.xfer != UsbXfer::interrupt || pk.type == 'S') continue;
      if (!(pk.endpoint & 0x80) || (opts_.endpoint && pk.endpoint != *opts_.endpoint)) continue;
      if (pk.status == -19 || pk.status == -108 || pk.status == -71 || pk.type == 'E') {
        throw DeviceLost(cap_->file().string() + ": packet " + std::to_string(pk.number) + ": device " +
                         info_.path + " went away (URB status " + std::to_string(pk.status) + ")");
      }
      if (pk.status != 0) {  // e.g. -ENOENT: a transfer the host cancelled; -EPIPE: a stall
        if (skipped_.failed++ == 0) {
          skipped_.first_status = pk.status;
          skipped_.first_packet = pk.number;
        }
        continue;
      }
      if (pk.data.empty()) {
        ++skipped_.empty;
        continue;
      }
      return HidReport{pk.time, pk.endpoint, pk.data};
    }
    ended_ = true;
    return std::nullopt;
  }

  std::vector<std::uint8_t> get_feature_report(std::uint8_t id, std::size_t max_len) override {
    auto& q = features_[id];
    if (q.empty()) {
      throw HidError(cap_->file().string() + ": no (more) feature report " + std::to_string(id) +
                     " responses from device " + info_.path + " in the capture");
    }
    std::vector<std::uint8_t> r = std::move(q.front());
    q.pop_front();
    if (r.size() > max_len) r.resize(max_len);
    return r;
  }

  const HidDeviceInfo& info() const override { return info_; }
  bool ended() const override { return ended_; }
  SkippedTransfers skipped() const override { return skipped_; }

 private:
  std::shared_ptr<const UsbmonCapture> cap_;
  HidDeviceInfo info_;
  std::uint16_t bus_;
  std::uint8_t dev_;
  ReplayOptions opts_;
  std::size_t next_ = 0;
  bool ended_ = false;
  SkippedTransfers skipped_;
  std::map<std::uint8_t, std::deque<std::vector<std::uint8_t>>> features_;
};

}  // namespace

std::vector<HidDeviceInfo> enumerate_capture(const UsbmonCapture& capture) {
  std::vector<HidDeviceInfo> out;
  for (const auto& d : capture.devices()) out.push_back(info_of(d));
  return out;
}

std::unique_ptr<HidTransport> open_usbmon_replay(std::shared_ptr<const UsbmonCapture> capture,
                                                 std::uint16_t busnum, std::uint8_t devnum,
                                                 ReplayOptions opts) {
  HidDeviceInfo info;
  info.path = capture_path(busnum, devnum);
  bool any = false;
  for (const auto& d : capture->devices()) {
    if (d.busnum == busnum && d.devnum == devnum) info = info_of(d);
  }
  for (const auto& pk : capture->packets()) {
    if (pk.busnum == busnum && pk.devnum == devnum) {
      any = true;
      break;
    }
  }
  if (!any) {
    throw HidError(capture->file().string() + ": no traffic from bus " + std::to_string(busnum) + " device " +
                   std::to_string(devnum) + " in the capture");
  }
  return std::make_unique<UsbmonReplay>(std::move(capture), info, busnum, devnum, opts);
}

std::unique_ptr<HidTransport> open_usbmon_replay(std::shared_ptr<const UsbmonCapture> capture,
                                                 const DeviceSelector& sel, ReplayOptions opts) {
  const auto devices = enumerate_capture(*capture);
  int seen = 0;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const auto& d = devices[i];
    if (sel.vendor_id && !capture->devices()[i].vendor_id) continue;  // no VID known: can't match by it
    if (!sel.matches(d) || seen++ != sel.index) continue;
    const auto bus = capture->devices()[i].busnum;
    const auto dev = capture->devices()[i].devnum;
    return open_usbmon_replay(std::move(capture), bus, dev, opts);
  }
  if (!sel.path.empty() && sel.path.rfind("capture:", 0) == 0) {
    unsigned bus = 0, dev = 0;
    char tail = 0;
    if (std::sscanf(sel.path.c_str(), "capture:%u:%u%c", &bus, &dev, &tail) == 2 && bus <= 0xFFFF &&
        dev <= 127) {
      return open_usbmon_replay(std::move(capture), static_cast<std::uint16_t>(bus),
                                static_cast<std::uint8_t>(dev), opts);
    }
  }
  std::string known;
  for (const auto& d : devices) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%04x:%04x at %s", known.empty() ? "" : ", ", d.vendor_id, d.product_id,
                  d.path.c_str());
    known += buf;
  }
  throw HidError(
      capture->file().string() + ": no device matches " + sel.describe() +
      " (the capture names: " + (known.empty() ? std::string("none; give capture:BUS:DEVNUM") : known) + ")");
}

}  // namespace mtp::tracking
