#include "sim/config/tracker_config.h"

#include <stdexcept>

#include "tracking/imu/fusion_tracker.h"
#include "tracking/ideal_tracker.h"
#include "tracking/traces/pose_history.h"
#include "tracking/traces/trace_tracker.h"

namespace mtp::sim {

TrackerSettings read_tracker_settings(const config::Table& root) {
  using config::Range;
  TrackerSettings s;
  const auto tracker = root.optional_table("tracker");
  if (!tracker) return s;
  const std::string kind = tracker->get_choice("kind", "ideal", {"ideal", "imu_fusion", "trace"});
  if (kind != "imu_fusion")
    for (const char* sub : {"imu", "fusion"})
      if (tracker->has(sub)) tracker->fail(sub, "applies only with kind = \"imu_fusion\"");
  if (kind != "ideal" && tracker->has("rate_hz")) tracker->fail("rate_hz", "applies only with kind = \"ideal\"");
  if (kind == "imu_fusion" && tracker->has("latency_ms"))
    tracker->fail("latency_ms", "with kind = \"imu_fusion\" the latency is [tracker.imu] latency_ms");
  if (kind == "ideal") {
    s.ideal.rate_hz = tracker->get_double("rate_hz", s.ideal.rate_hz, Range{0.0, 1e6, true, false});
    s.ideal.latency = tracker->get_ms("latency_ms", 0.0, Range::closed(0, 1e4));
    return s;
  }
  if (kind == "trace") {
    s.kind = TrackerKind::trace;
    s.trace_latency = tracker->get_ms("latency_ms", 0.0, Range::closed(0, 1e4));
    return s;
  }
  s.kind = TrackerKind::imu_fusion;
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

TrackerFactory make_tracker_factory(const TrackerSettings& s, const config::Table& root,
                                    const tracking::MotionSource& truth, std::uint64_t seed) {
  const auto tracker = root.optional_table("tracker");
  const TimePoint begin = truth.begin() == TimePoint::min() ? TimePoint::origin() : truth.begin();
  switch (s.kind) {
    case TrackerKind::ideal: {
      const tracking::IdealTrackerConfig c = s.ideal;
      return [c](const tracking::MotionSource& t) { return std::make_unique<tracking::IdealTracker>(t, c); };
    }
    case TrackerKind::trace: {
      const auto* history = dynamic_cast<const tracking::PoseHistory*>(&truth);
      if (!history) tracker->fail("kind", "\"trace\" replays a recorded trace's own samples: it needs [motion] kind = \"trace\"");
      const Duration latency = s.trace_latency;
      return [latency](const tracking::MotionSource& t) {
        return std::make_unique<tracking::TraceTracker>(dynamic_cast<const tracking::PoseHistory&>(t), latency, true);
      };
    }
    case TrackerKind::imu_fusion:
      try {
        tracking::FusionTracker check(truth, s.imu, s.fusion, seed, begin);  // the config's errors, now
      } catch (const std::invalid_argument& e) {
        tracker->fail("imu", e.what());
      }
      return [s, seed, begin](const tracking::MotionSource& t) {
        return std::make_unique<tracking::FusionTracker>(t, s.imu, s.fusion, seed, begin);
      };
  }
  return nullptr;
}

nlohmann::json describe_tracker(const TrackerSettings& s) {
  switch (s.kind) {
    case TrackerKind::ideal:
      return {{"kind", "ideal"}, {"rate_hz", s.ideal.rate_hz}, {"latency_ms", s.ideal.latency.millis()}};
    case TrackerKind::trace:
      return {{"kind", "trace"}, {"latency_ms", s.trace_latency.millis()}};
    case TrackerKind::imu_fusion:
      return {{"kind", "imu_fusion"}, {"rate_hz", s.imu.rate_hz}, {"filter", tracking::to_string(s.fusion.filter)}};
  }
  return {};
}

}  // namespace mtp::sim
