// recording_transport.h: a HidTransport that writes the feature reports it reads into a usbmon capture.
//
// Models: a pass-through to another transport whose get_feature_report answers are also written, as
// GET_REPORT exchanges, to a UsbmonWriter (usbmon_capture.h), so that a recording replays the device's
// configuration readout (read_vive_config) too. Feature reports are stamped with the replay's time (the
// newest input report read), or for a live device with the host's time plus `to_epoch` (captures are in
// Unix time). Input reports pass through unwritten: the caller writes them, after its own checks.
// Used by `mtpsim hid record` and the live HID tracker. Ignores: output reports (none are sent).
#pragma once

#include <algorithm>
#include <optional>

#include "tracking/hid/hid_transport.h"
#include "tracking/hid/usbmon_capture.h"

namespace mtp::tracking {

class RecordingTransport final : public HidTransport {
 public:
  // `w` may be null (nothing recorded). `replay_time`: for a replay, the capture's time to stamp with
  // until an input report is read (else host time + to_epoch).
  RecordingTransport(HidTransport& inner, UsbmonWriter* w, Duration to_epoch,
                     std::optional<TimePoint> replay_time = std::nullopt)
      : inner_(inner), w_(w), to_epoch_(to_epoch), replay_time_(replay_time) {}
  std::optional<HidReport> read(Duration timeout) override {
    auto r = inner_.read(timeout);
    if (r && replay_time_) replay_time_ = r->host_time;
    return r;
  }
  std::vector<std::uint8_t> get_feature_report(std::uint8_t id, std::size_t max_len) override {
    auto r = inner_.get_feature_report(id, max_len);
    if (w_) {
      w_->write_feature_report(replay_time_ ? *replay_time_ : host_now() + to_epoch_, id,
                               static_cast<std::uint16_t>(std::max(0, inner_.info().interface_number)), r);
    }
    return r;
  }
  const HidDeviceInfo& info() const override { return inner_.info(); }
  bool ended() const override { return inner_.ended(); }
  SkippedTransfers skipped() const override { return inner_.skipped(); }

 private:
  HidTransport& inner_;
  UsbmonWriter* w_;
  Duration to_epoch_;
  std::optional<TimePoint> replay_time_;
};

// CLOCK_REALTIME − CLOCK_MONOTONIC now: turns live host stamps into nanoseconds since 1970.
Duration monotonic_to_epoch();

}  // namespace mtp::tracking
