#include "sim/tracker_config.h"

#include <stdexcept>

#include "tracking/fusion_tracker.h"

namespace mtp::sim {

TrackerSettings read_tracker_settings(const config::Table& root) {
  using config::Range;
  TrackerSettings s;
  const auto tracker = root.optional_table("tracker");
  if (!tracker) return s;
  const std::string kind = tracker->get_choice("kind", "ideal", {"ideal", "imu_fusion"});
  if (kind == "ideal") {
    for (const char* sub : {"imu", "fusion"}) {
      if (tracker->has(sub)) tracker->fail(sub, "applies only with kind = \"imu_fusion\"");
    }
    return s;
  }
  s.ideal = false;
  const config::Table imu = tracker->table("imu");
  auto& c = s.imu;
  c.rate_hz = imu.get_double("rate_hz", 1000.0, Range::closed(1.0, 1e5));
  c.gyro_noise_deg_s_rt_hz = imu.get_double("gyro_noise_deg_s_rt_hz", 0.007, Range::non_negative());
  c.accel_noise_m_s2_rt_hz = imu.get_double("accel_noise_m_s2_rt_hz", 0.0016, Range::non_negative());
  c.gyro_bias_deg_s = imu.get_double("gyro_bias_deg_s", 0.0, Range::non_negative());
  c.accel_bias_m_s2 = imu.get_double("accel_bias_m_s2", 0.0, Range::non_negative());
  c.gyro_bias_walk_deg_s_rt_s = imu.get_double("gyro_bias_walk_deg_s_rt_s", 0.0, Range::non_negative());
  c.accel_bias_walk_m_s2_rt_s = imu.get_double("accel_bias_walk_m_s2_rt_s", 0.0, Range::non_negative());
  c.quantize = imu.get_bool("quantize", true);
  c.gyro_full_scale_deg_s = imu.get_double("gyro_full_scale_deg_s", 2000.0, Range::positive());
  c.accel_full_scale_g = imu.get_double("accel_full_scale_g", 16.0, Range::positive());
  c.jitter = imu.get_ms("jitter_ms", 0.0);
  c.drop_probability = imu.get_double("drop_probability", 0.0, Range::half_open(0.0, 1.0));
  c.latency = imu.get_ms("latency_ms", 1.0);

  const config::Table fusion = tracker->table("fusion");
  const std::string filter =
      fusion.get_choice("filter", "complementary", {"complementary", "mahony", "madgwick", "gyro_only"});
  s.fusion.filter = tracking::parse_fusion_filter(filter);
  const bool madgwick = s.fusion.filter == tracking::FusionFilterKind::madgwick;
  s.fusion.gain = fusion.get_double("gain", madgwick ? 0.05 : 0.5, Range::non_negative());
  if (fusion.has("integral_gain") && s.fusion.filter != tracking::FusionFilterKind::mahony) {
    fusion.fail("integral_gain", "applies only with filter = \"mahony\"");
  }
  s.fusion.integral_gain = fusion.get_double("integral_gain", 0.0, Range::non_negative());
  s.fusion.accel_gate_g = fusion.get_double("accel_gate_g", 0.1, Range::positive());
  return s;
}

std::unique_ptr<tracking::MotionSource> read_tracker(const config::Table& root,
                                                     const tracking::MotionSource& truth, std::uint64_t seed,
                                                     TimePoint end) {
  return make_tracker(read_tracker_settings(root), root, truth, seed, end);
}

std::unique_ptr<tracking::MotionSource> make_tracker(const TrackerSettings& s, const config::Table& root,
                                                     const tracking::MotionSource& truth, std::uint64_t seed,
                                                     TimePoint end) {
  if (s.ideal) return nullptr;
  const TimePoint begin = truth.begin() == TimePoint::min() ? TimePoint::origin() : truth.begin();
  const auto tracker = root.optional_table("tracker");
  try {
    return std::make_unique<tracking::FusionTracker>(truth, s.imu, s.fusion, seed, begin, end);
  } catch (const std::invalid_argument& e) {
    tracker->fail("imu", e.what());
  }
}

}  // namespace mtp::sim
