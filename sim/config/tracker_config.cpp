#include "sim/config/tracker_config.h"

#include <stdexcept>

#include "tracking/imu/fusion_tracker.h"
#include "tracking/ideal_tracker.h"
#include "tracking/traces/pose_history.h"
#include "tracking/traces/trace_tracker.h"

namespace mtp::sim {

TrackerSettings read_tracker_settings(const config::Table& root) {
  using config::Range;
  const TrackerSettings d;
  TrackerSettings s;
  const auto tracker = root.optional_table("tracker");
  if (!tracker) return s;
  s.kind = tracker->get_enum(
      "kind", d.kind, kTrackerKindNames,
      "ideal: the truth sampled at rate_hz, without noise; imu_fusion: a simulated IMU and a "
      "fusion filter; trace: a [motion] trace's own samples at their own times");
  if (s.kind != TrackerKind::imu_fusion)
    for (const char* sub : {"imu", "fusion"})
      if (tracker->has(sub)) tracker->fail(sub, "applies only with kind = \"imu_fusion\"");
  if (s.kind != TrackerKind::ideal && tracker->has("rate_hz"))
    tracker->fail("rate_hz", "applies only with kind = \"ideal\"");
  if (s.kind == TrackerKind::imu_fusion && tracker->has("latency_ms"))
    tracker->fail("latency_ms", "with kind = \"imu_fusion\" the latency is [tracker.imu] latency_ms");
  if (s.kind == TrackerKind::ideal) {
    const auto when = tracker->applies_when("kind = \"ideal\"");
    s.ideal.rate_hz =
        tracker->get_double("rate_hz", d.ideal.rate_hz, Range{0.0, 1e6, true, false},
                            "the truth sampled at this rate; the application sees the newest sample");
    s.ideal.latency =
        tracker->get_ms("latency_ms", d.ideal.latency.millis(), Range::closed(0, 1e4), "sample to arrival");
    return s;
  }
  if (s.kind == TrackerKind::trace) {
    const auto when = tracker->applies_when("kind = \"trace\"");
    s.trace_latency =
        tracker->get_ms("latency_ms", d.trace_latency.millis(), Range::closed(0, 1e4), "sample to arrival");
    return s;
  }
  const auto when = tracker->applies_when("kind = \"imu_fusion\"");
  const config::Table imu = tracker->table("imu");
  auto& c = s.imu;
  c.rate_hz = imu.get_double("rate_hz", d.imu.rate_hz, Range::closed(1.0, 1e5), "sample rate");
  c.gyro_noise_deg_s_rt_hz = imu.get_double("gyro_noise_deg_s_rt_hz", d.imu.gyro_noise_deg_s_rt_hz,
                                            Range::non_negative(), "gyro white noise density, deg/s/√Hz");
  c.accel_noise_m_s2_rt_hz = imu.get_double("accel_noise_m_s2_rt_hz", d.imu.accel_noise_m_s2_rt_hz,
                                            Range::non_negative(), "accel white noise density, m/s²/√Hz");
  c.gyro_bias_deg_s = imu.get_double("gyro_bias_deg_s", d.imu.gyro_bias_deg_s, Range::non_negative(),
                                     "σ of each gyro axis's initial bias");
  c.accel_bias_m_s2 = imu.get_double("accel_bias_m_s2", d.imu.accel_bias_m_s2, Range::non_negative(),
                                     "σ of each accel axis's initial bias");
  c.gyro_bias_walk_deg_s_rt_s = imu.get_double("gyro_bias_walk_deg_s_rt_s", d.imu.gyro_bias_walk_deg_s_rt_s,
                                               Range::non_negative(), "gyro bias random walk, deg/s/√s");
  c.accel_bias_walk_m_s2_rt_s = imu.get_double("accel_bias_walk_m_s2_rt_s", d.imu.accel_bias_walk_m_s2_rt_s,
                                               Range::non_negative(), "accel bias random walk, m/s²/√s");
  c.quantize = imu.get_bool("quantize", d.imu.quantize, "round to int16 counts and saturate");
  c.gyro_full_scale_deg_s = imu.get_double("gyro_full_scale_deg_s", d.imu.gyro_full_scale_deg_s,
                                           Range::positive(), "gyro range ± (32768 counts)");
  c.accel_full_scale_g =
      imu.get_double("accel_full_scale_g", d.imu.accel_full_scale_g, Range::positive(), "accel range ±");
  c.jitter = imu.get_ms("jitter_ms", d.imu.jitter.millis(), Range::non_negative(),
                        "σ of the sample timestamps' error");
  c.drop_probability = imu.get_double("drop_probability", d.imu.drop_probability, Range::half_open(0.0, 1.0),
                                      "chance a sample never arrives");
  c.latency = imu.get_ms("latency_ms", d.imu.latency.millis(), Range::non_negative(),
                         "sample to host arrival (USB polling)");

  const config::Table fusion = tracker->table("fusion");
  s.fusion.filter = fusion.get_enum("filter", d.fusion.filter, tracking::kFusionFilterNames,
                                    "the orientation filter (tracking/imu/fusion_filter.h)");
  const bool madgwick = s.fusion.filter == tracking::FusionFilterKind::madgwick;
  {
    const auto when_filter = fusion.applies_when(madgwick ? "kind = \"imu_fusion\", filter = \"madgwick\""
                                                          : "kind = \"imu_fusion\", other filters");
    s.fusion.gain =
        fusion.get_double("gain", madgwick ? d.madgwick_gain : d.fusion.gain, Range::non_negative(),
                          madgwick ? "tilt correction: Madgwick beta, rad/s"
                                   : "tilt correction, 1/s: the complementary filter's rate, Mahony kp");
  }
  if (fusion.has("integral_gain") && s.fusion.filter != tracking::FusionFilterKind::mahony) {
    fusion.fail("integral_gain", "applies only with filter = \"mahony\"");
  }
  s.fusion.integral_gain = fusion.get_double("integral_gain", d.fusion.integral_gain, Range::non_negative(),
                                             "Mahony ki, 1/s² (filter = \"mahony\" only)");
  s.fusion.accel_gate_g = fusion.get_double("accel_gate_g", d.fusion.accel_gate_g, Range::positive(),
                                            "skip the correction when | |a| − 1 g | ≥ this");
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
      return {{"kind", to_string(s.kind)},
              {"rate_hz", s.ideal.rate_hz},
              {"latency_ms", s.ideal.latency.millis()}};
    case TrackerKind::trace:
      return {{"kind", to_string(s.kind)}, {"latency_ms", s.trace_latency.millis()}};
    case TrackerKind::imu_fusion:
      return {{"kind", to_string(s.kind)},
              {"rate_hz", s.imu.rate_hz},
              {"filter", tracking::to_string(s.fusion.filter)}};
  }
  return {};
}

}  // namespace mtp::sim
