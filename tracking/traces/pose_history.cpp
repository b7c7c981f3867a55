#include "tracking/traces/pose_history.h"

#include <algorithm>
#include <stdexcept>

namespace mtp::tracking {

const char* to_string(Interpolation i) {
  return name_of(kInterpolationNames, i).data();
}
const char* to_string(Extrapolation e) {
  return name_of(kExtrapolationNames, e).data();
}

namespace {

// q0 · exp(h · log(q0⁻¹ q1)), robust for tiny angles (the rotation-vector maps are).
Quat slerp_short(const Quat& q0, const Quat& q1, double h) {
  return q0 * quat_from_rotation_vector(h * rotation_vector(glm::conjugate(q0) * q1));
}

}  // namespace

PoseHistory::PoseHistory(const PoseTrace& trace, PoseHistoryOptions options) : opt_(options) {
  if (trace.samples.empty()) throw std::invalid_argument("PoseHistory: empty trace");
  t_.reserve(trace.samples.size());
  q_.reserve(trace.samples.size());
  p_.reserve(trace.samples.size());
  for (const TracePose& s : trace.samples) {
    t_.push_back(s.t.ns_since_origin());
    q_.push_back(s.pose.orientation);
    p_.push_back(s.pose.position);
  }
  std::vector<std::uint8_t> br = trace.break_before;
  br.resize(trace.samples.size(), 0);
  build(std::move(br), trace.format + " trace " + trace.file.filename().string());
}

PoseHistory::PoseHistory(const std::vector<TracePose>& samples, PoseHistoryOptions options) : opt_(options) {
  if (samples.empty()) throw std::invalid_argument("PoseHistory: no samples");
  for (const TracePose& s : samples) {
    if (!t_.empty() && s.t.ns_since_origin() <= t_.back())
      throw std::invalid_argument("PoseHistory: sample times must increase strictly");
    t_.push_back(s.t.ns_since_origin());
    q_.push_back(glm::normalize(s.pose.orientation));
    p_.push_back(s.pose.position);
  }
  build(std::vector<std::uint8_t>(samples.size(), 0), "pose history");
}

void PoseHistory::build(std::vector<std::uint8_t> breaks, std::string what) {
  what_ = std::move(what);
  const std::size_t n = t_.size();
  for (std::size_t i = 1; i < n; ++i)
    if (t_[i] <= t_[i - 1]) throw std::invalid_argument("PoseHistory: sample times must increase strictly");
  for (std::size_t i = 1; i < n; ++i)
    if (glm::dot(q_[i - 1], q_[i]) < 0) q_[i] = -q_[i];
  break_after_.assign(n, 0);
  for (std::size_t i = 1; i < n; ++i) break_after_[i - 1] = breaks[i];
  if (n > 0) break_after_[n - 1] = 1;
  if (opt_.interpolation != Interpolation::squad) return;

  // Per sample: body-frame angular velocity (rad/s) and linear velocity from the three-point difference,
  // one-sided at the ends of unbroken runs.
  std::vector<Vec3> w(n, Vec3(0));
  v_.assign(n, Vec3(0));
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = i > 0 && !break_after_[i - 1];
    const bool has_next = i + 1 < n && !break_after_[i];
    if (!has_prev && !has_next) continue;
    Vec3 wm(0), wp(0), vm(0), vp(0);
    double hm = 0, hp = 0;
    if (has_prev) {
      hm = static_cast<double>(t_[i] - t_[i - 1]) * 1e-9;
      wm = rotation_vector(glm::conjugate(q_[i - 1]) * q_[i]) / hm;
      vm = (p_[i] - p_[i - 1]) / hm;
    }
    if (has_next) {
      hp = static_cast<double>(t_[i + 1] - t_[i]) * 1e-9;
      wp = rotation_vector(glm::conjugate(q_[i]) * q_[i + 1]) / hp;
      vp = (p_[i + 1] - p_[i]) / hp;
    }
    if (has_prev && has_next) {
      w[i] = (hp * wm + hm * wp) / (hm + hp);
      v_[i] = (hp * vm + hm * vp) / (hm + hp);
    } else {
      w[i] = has_prev ? wm : wp;
      v_[i] = has_prev ? vm : vp;
    }
  }
  // Controls per interval: the squad curve's tangent is Δ + 2·log-difference at each end (see the header),
  // so a_i = q_i exp((m_i − Δ)/2) and b_i = q_{i+1} exp((Δ − m_{i+1})/2), in rotation-vector units where
  // m = ω·h is the wanted change over the interval.
  a_.assign(n, Quat(1, 0, 0, 0));
  b_.assign(n, Quat(1, 0, 0, 0));
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (break_after_[i]) continue;
    const double h = static_cast<double>(t_[i + 1] - t_[i]) * 1e-9;
    const Vec3 delta = rotation_vector(glm::conjugate(q_[i]) * q_[i + 1]);
    a_[i] = q_[i] * quat_from_rotation_vector(0.5 * (w[i] * h - delta));
    b_[i] = q_[i + 1] * quat_from_rotation_vector(0.5 * (delta - w[i + 1] * h));
  }
}

PoseSample PoseHistory::interpolate(std::size_t i, TimePoint t) const {
  const std::int64_t span = t_[i + 1] - t_[i];
  const double h = static_cast<double>(t.ns_since_origin() - t_[i]) / static_cast<double>(span);
  const double dt = static_cast<double>(span) * 1e-9;
  PoseSample s;
  s.quality = PoseQuality::interpolated;
  s.angular_velocity_rad_s = rotation_vector(q_[i + 1] * glm::conjugate(q_[i])) / dt;
  if (opt_.interpolation == Interpolation::slerp) {
    s.pose.orientation = slerp_short(q_[i], q_[i + 1], h);
    s.pose.position = p_[i] + h * (p_[i + 1] - p_[i]);
    return s;
  }
  const Quat outer = slerp_short(q_[i], q_[i + 1], h);
  const Quat inner = slerp_short(a_[i], b_[i], h);
  s.pose.orientation = glm::normalize(slerp_short(outer, inner, 2.0 * h * (1.0 - h)));
  // Cubic Hermite on position.
  const double h2 = h * h, h3 = h2 * h;
  s.pose.position = (2 * h3 - 3 * h2 + 1) * p_[i] + (h3 - 2 * h2 + h) * dt * v_[i] +
                    (-2 * h3 + 3 * h2) * p_[i + 1] + (h3 - h2) * dt * v_[i + 1];
  return s;
}

PoseSample PoseHistory::pose_at(TimePoint t) const {
  const std::int64_t tn = t.ns_since_origin();
  const std::size_t n = t_.size();
  auto held = [&](std::size_t i) {
    PoseSample s;
    s.pose = Pose{q_[i], p_[i]};
    s.quality = PoseQuality::extrapolated;
    return s;
  };
  if (tn < t_.front()) return held(0);
  if (tn > t_.back()) {
    PoseSample s = held(n - 1);
    if (opt_.extrapolation == Extrapolation::constant_velocity && n >= 2 && !break_after_[n - 2]) {
      const double dt = static_cast<double>(t_[n - 1] - t_[n - 2]) * 1e-9;
      const Vec3 w = rotation_vector(q_[n - 1] * glm::conjugate(q_[n - 2])) / dt;
      const Vec3 v = (p_[n - 1] - p_[n - 2]) / dt;
      const double ahead = std::min(t - end(), opt_.max_extrapolation).seconds();
      s.pose.orientation = quat_from_rotation_vector(w * ahead) * q_[n - 1];
      s.pose.position = p_[n - 1] + v * ahead;
      s.angular_velocity_rad_s = t - end() < opt_.max_extrapolation ? w : Vec3(0);
    }
    return s;
  }
  // The last sample at or before t.
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), tn) - t_.begin()) - 1;
  if (t_[i] == tn) {
    PoseSample s;
    s.pose = Pose{q_[i], p_[i]};
    s.quality = PoseQuality::exact;
    if (i + 1 < n && !break_after_[i])
      s.angular_velocity_rad_s = rotation_vector(q_[i + 1] * glm::conjugate(q_[i])) /
                                 (static_cast<double>(t_[i + 1] - t_[i]) * 1e-9);
    return s;
  }
  if (break_after_[i]) return held(i);
  return interpolate(i, t);
}

std::string PoseHistory::describe() const {
  return what_ + " (" + std::to_string(t_.size()) + " samples, " + to_string(opt_.interpolation) + ")";
}

void shift_time(PoseTrace& trace, Duration by) {
  for (TracePose& s : trace.samples) s.t += by;
}

}  // namespace mtp::tracking
