#include "tracking/hid/vive_imu.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

namespace mtp::tracking {

std::string inflate_vive_config(const std::vector<std::vector<std::uint8_t>>& chunks) {
  std::vector<std::uint8_t> z;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const auto& c = chunks[i];
    if (c.size() < 2 || c[0] != 0x11 || c[1] > c.size() - 2) {
      throw ViveError("vive config: chunk " + std::to_string(i) +
                      " is malformed (want {0x11, len, data[len]}, got " + std::to_string(c.size()) +
                      " bytes)");
    }
    z.insert(z.end(), c.begin() + 2, c.begin() + 2 + c[1]);
  }
  if (z.empty()) throw ViveError("vive config: no data in the 0x11 chunks");
  z_stream s{};
  if (inflateInit(&s) != Z_OK) throw ViveError("vive config: zlib inflateInit failed");
  s.next_in = z.data();
  s.avail_in = static_cast<uInt>(z.size());
  std::string out;
  char buf[16384];
  int rc = Z_OK;
  while (rc == Z_OK) {
    s.next_out = reinterpret_cast<Bytef*>(buf);
    s.avail_out = sizeof buf;
    rc = inflate(&s, Z_NO_FLUSH);
    out.append(buf, sizeof buf - s.avail_out);
    if (rc == Z_BUF_ERROR && s.avail_in == 0) break;
  }
  const std::string msg = s.msg ? s.msg : "";
  inflateEnd(&s);
  if (rc != Z_STREAM_END) {
    throw ViveError("vive config: the zlib stream of " + std::to_string(z.size()) + " bytes " +
                    (rc == Z_BUF_ERROR ? std::string("ends early (truncated)") : "is corrupt: " + msg));
  }
  return out;
}

namespace {
Vec3 vec3_of(const nlohmann::json& j, const char* key, Vec3 def, const std::string& source) {
  if (!j.contains(key)) return def;
  const auto& v = j.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
    throw ViveError(source + ": vive config key '" + key + "' must be an array of 3 numbers");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}
}  // namespace

ViveImuConfig parse_vive_config(std::string json, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    throw ViveError(source + ": vive config is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ViveError(source + ": vive config is not a JSON object");
  ViveImuConfig c;
  c.acc_bias = vec3_of(j, "acc_bias", c.acc_bias, source);
  c.acc_scale = vec3_of(j, "acc_scale", c.acc_scale, source);
  c.gyro_bias = vec3_of(j, "gyro_bias", c.gyro_bias, source);
  c.gyro_scale = vec3_of(j, "gyro_scale", c.gyro_scale, source);
  if (j.contains("device_serial_number") && j["device_serial_number"].is_string()) {
    c.serial = j["device_serial_number"].get<std::string>();
  }
  if (j.contains("model_number") && j["model_number"].is_string())
    c.model = j["model_number"].get<std::string>();
  c.json = std::move(json);
  return c;
}

ViveImuConfig read_vive_config(HidTransport& t) {
  t.get_feature_report(0x10, 64);  // restarts the config readout
  std::vector<std::vector<std::uint8_t>> chunks;
  for (int i = 0; i < 4096; ++i) {
    auto c = t.get_feature_report(0x11, 64);
    if (c.size() >= 2 && c[0] == 0x11 && c[1] == 0) {
      const std::string source = "device " + t.info().path;
      try {
        return parse_vive_config(inflate_vive_config(chunks), source);
      } catch (const ViveError& e) {
        throw ViveError(source + ": " + e.what());
      }
    }
    chunks.push_back(std::move(c));
  }
  throw ViveError("device " + t.info().path + ": vive config readout did not end after 4096 chunks");
}

std::array<ViveRawSample, 3> decode_vive_imu_report(const std::vector<std::uint8_t>& r) {
  if (r.size() != kViveImuReportSize || r[0] != kViveImuReportId) {
    throw ViveError("vive IMU report: " + std::to_string(r.size()) + " bytes with ID " +
                    std::to_string(r.empty() ? -1 : r[0]) + " (want 52 bytes, ID 32 = 0x20)");
  }
  std::array<ViveRawSample, 3> out;
  for (int i = 0; i < 3; ++i) {
    const std::uint8_t* p = r.data() + 1 + 17 * i;
    std::memcpy(out[i].accel.data(), p, 6);
    std::memcpy(out[i].gyro.data(), p + 6, 6);
    std::memcpy(&out[i].ticks, p + 12, 4);
    out[i].seq = p[16];
  }
  return out;
}

ViveImuParser::ViveImuParser(ViveImuConfig cfg, ViveImuScale scale, bool head_axes)
    : cfg_(std::move(cfg)), scale_(scale), head_axes_(head_axes) {}

ImuSample ViveImuParser::scale(const ViveRawSample& s) const {
  const double ka = scale_.accel_range_g * kStandardGravity / 32768.0;
  const double kg = deg_to_rad(scale_.gyro_range_deg_s) / 32768.0;
  ImuSample out;
  Vec3 a, g;
  for (int k = 0; k < 3; ++k) {
    a[k] = cfg_.acc_scale[k] * s.accel[k] * ka - cfg_.acc_bias[k];
    g[k] = cfg_.gyro_scale[k] * s.gyro[k] * kg - cfg_.gyro_bias[k];
    out.accel_saturated |= s.accel[k] == 32767 || s.accel[k] == -32768;
    out.gyro_saturated |= s.gyro[k] == 32767 || s.gyro[k] == -32768;
  }
  if (head_axes_) {
    a = {-a.x, -a.y, a.z};
    g = {-g.x, -g.y, g.z};
  }
  out.accel_m_s2 = a;
  out.gyro_rad_s = g;
  return out;
}

std::size_t ViveImuParser::decode(const HidReport& r, std::vector<ImuSample>& out) {
  ++reports_seen_;
  if (r.data.empty() || r.data[0] != kViveImuReportId) {
    if (imu_endpoint_ && r.endpoint == *imu_endpoint_) {
      if (stats_.unexpected_reports++ == 0) stats_.first_unexpected = reports_seen_;
    } else {
      ++stats_.other_reports;
    }
    return 0;
  }
  if (!imu_endpoint_) imu_endpoint_ = r.endpoint;
  const auto slots = decode_vive_imu_report(r.data);
  ++stats_.imu_reports;
  const std::size_t before = out.size();
  const auto emit = [&](const ViveRawSample& s, std::uint8_t d) {
    const std::uint32_t dt = s.ticks - last_tick32_;
    if (started_ && dt >= 0x80000000u) {
      throw ViveError("vive IMU: sample seq " + std::to_string(s.seq) + " has tick " +
                      std::to_string(s.ticks) + ", before the previous sample's " +
                      std::to_string(last_tick32_));
    }
    if (started_) {
      if (s.ticks < last_tick32_) ++stats_.tick_wraps;
      tick_ += dt;
      sequence_ += d;
    } else {
      tick_ = tick0_ = s.ticks;
      host0_ = r.host_time;
    }
    last_tick32_ = s.ticks;
    last_seq_ = s.seq;
    started_ = true;
    ImuSample x = scale(s);
    // ns = ticks · 1e9 / 48e6 = ticks · 125 / 6, rounded.
    const std::int64_t dticks = tick_ - tick0_;
    x.sample_time = host0_ + Duration::ns((dticks * 125 + (dticks >= 0 ? 3 : -3)) / 6);
    if (x.sample_time > r.host_time) {  // lower envelope: never later than its arrival
      const Duration step = x.sample_time - r.host_time;
      host0_ = host0_ - step;
      x.sample_time = r.host_time;
      ++stats_.clock_steps;
      stats_.clock_step_total += step;
    }
    x.arrival_time = r.host_time;
    x.sequence = sequence_;
    out.push_back(x);
    ++stats_.samples;
  };
  if (!started_) {
    // The newest slot is the one the other two precede by 1 and 2.
    int newest = -1;
    for (int i = 0; i < 3 && newest < 0; ++i) {
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const std::uint8_t back = static_cast<std::uint8_t>(slots[i].seq - slots[k].seq);
        ok &= back <= 2;
      }
      if (ok) newest = i;
    }
    if (newest < 0) {
      // Not a consecutive ring: take the latest tick as the newest.
      newest = 0;
      for (int i = 1; i < 3; ++i) {
        if (static_cast<std::int32_t>(slots[i].ticks - slots[newest].ticks) > 0) newest = i;
      }
    }
    stats_.stale += 2;
    emit(slots[newest], 0);
    return out.size() - before;
  }
  // The slots newer than the last sample, oldest first.
  std::array<std::pair<std::uint8_t, int>, 3> fresh{};
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const std::uint8_t d = static_cast<std::uint8_t>(slots[i].seq - last_seq_);
    if (d >= 1 && d < 128) {
      fresh[n++] = {d, i};
    } else {
      ++stats_.repeated;
    }
  }
  for (int i = 1; i < n; ++i) {  // insertion sort of at most three
    for (int k = i; k > 0 && fresh[k].first < fresh[k - 1].first; --k) std::swap(fresh[k], fresh[k - 1]);
  }
  std::uint8_t prev = 0;
  for (int k = 0; k < n; ++k) {
    const std::uint8_t d = fresh[k].first;
    if (d == prev) {  // two slots with one sequence number: the ring is corrupt
      throw ViveError("vive IMU: two ring slots carry sequence number " +
                      std::to_string(slots[fresh[k].second].seq));
    }
    stats_.lost += d - prev - 1;
    emit(slots[fresh[k].second], static_cast<std::uint8_t>(d - prev));
    prev = d;
  }
  return out.size() - before;
}

}  // namespace mtp::tracking
